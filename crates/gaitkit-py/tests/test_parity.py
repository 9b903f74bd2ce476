"""The objects against the CLI: every report's ``to_dict()`` is the CLI's JSON for
the same inputs and settings, every table the CLI's CSV of it.

Where each expected value comes from: the `gaitkit` binary of the same workspace
(conftest.GAITKIT), run on the same files, compared exactly (the same libraries
compute both; the JSON's floats round-trip)."""

import numpy as np
import pandas as pd
import polars as pl
import pyarrow as pa
import pytest

import pygaitkit
from conftest import (
    KINEMATICS,
    LEGS,
    PAIRED_STUDY,
    SAMPLE,
    assert_frame_is_csv,
    cli,
    cli_csv_dir,
    cli_json,
)


@pytest.fixture(scope="module")
def cohort():
    return pygaitkit.Cohort(LEGS, KINEMATICS)


def test_cohort_equals_cli_json_and_csv(tmp_path, cohort):
    assert cohort.to_dict() == cli_json("cohort", *SAMPLE)
    out = cli_csv_dir(tmp_path, "cohort", *SAMPLE)
    tables = cohort.cohort.tables
    assert sorted(tables) == sorted(p.stem for p in out.glob("*.csv"))
    for name, frame in tables.items():
        assert_frame_is_csv(frame, out / f"{name}.csv")
    d = cohort.to_dict()
    assert cohort.removed.height == len(d["removed"]) > 0
    assert cohort.flow["left (legs)"].to_list()[1:] == [s["legs_left"] for s in d["steps"]]


def test_criteria_keywords_equal_cli_flags():
    c = pygaitkit.Cohort(LEGS, KINEMATICS, botox={"months": 3}, pf_at_initial_contact={"enabled": False})
    expected = cli_json("cohort", *SAMPLE, "--botox-months", "3", "--no-pf-criterion")
    assert c.to_dict() == expected
    # and they change the cohort (the test could fail)
    assert expected != cli_json("cohort", *SAMPLE)
    none = pygaitkit.Cohort(LEGS, KINEMATICS, preset="none")
    assert all(s["removed_legs"] == 0 for s in none.to_dict()["steps"])


def test_analyze_equals_cli_json_and_csv(tmp_path, cohort, analyze_json):
    a = cohort.analyze()
    d = a.to_dict()
    assert d == analyze_json
    out = cli_csv_dir(tmp_path, "analyze", *SAMPLE)
    assert sorted(p.stem for p in out.glob("*.csv")) == sorted(a.tables)
    for name, frame in a.tables.items():
        assert_frame_is_csv(frame, out / f"{name}.csv")
    # the named DataFrames are the JSON's records, one row each, the JSON's keys
    for name, key in (("descriptives", "mean"), ("correlations", "rho"), ("comparisons", "p")):
        frame = getattr(a, name)
        assert frame.height == len(d[name]) > 0
        assert frame[key].to_list() == [r[key] for r in d[name]]
        assert list(frame.columns[:3]) == [k for k in d[name][0] if k in frame.columns][:3]
    assert a.removed.height == len(d["cohort"]["removed"])


def test_analysis_settings_as_keyword_arguments_equal_the_cli_flags(cohort):
    a = cohort.analyze(
        x="ankle_plantarflexion",
        y=["knee_flexion", "hip_adduction"],
        window="early=0:20",
        windows="stance,early",
        compare=["knee_flexion@early", "hip_adduction@stance"],
        welch=True,
        spearman_p="t",
        adjust="holm",
        unit="patient",
    )
    want = cli_json(
        "analyze", *SAMPLE, "--x", "ankle_plantarflexion", "--y", "knee_flexion,hip_adduction",
        "--window", "early=0:20", "--windows", "stance,early",
        "--compare", "knee_flexion@early,hip_adduction@stance",
        "--welch", "--spearman-p", "t", "--adjust", "holm", "--unit", "patient",
    )
    d = a.to_dict()
    assert d == want
    assert {(c["parameter"], c["window"]) for c in d["comparisons"]} == {
        ("knee_flexion", "early"),
        ("hip_adduction", "stance"),
    }
    assert all(c["test"] == "welch" for c in d["comparisons"])


def test_paired_study_from_its_data_section_equals_cli():
    c = pygaitkit.Cohort(study=PAIRED_STUDY)
    a = c.analyze()
    assert a.to_dict() == cli_json("analyze", "--study", PAIRED_STUDY)
    assert any(r["design"] == "paired" for r in a.to_dict()["comparisons"])
    same = pygaitkit.Cohort(study=pygaitkit.Study.load(PAIRED_STUDY))
    assert same.analyze().to_dict() == a.to_dict()


def test_params_equals_cli_csv(tmp_path, cohort):
    out = tmp_path / "params.csv"
    cli("params", *SAMPLE, "--window", "early=0:10", "--out", out)
    got = cohort.params(windows=["early=0:10"])
    assert_frame_is_csv(got, out)
    assert "ankle_plantarflexion_early_deg" in got.columns
    assert got.schema["trials"] == pl.UInt64 and got.schema["patient_id"] == pl.String


def test_curves_equal_cli_json_with_numpy_arrays(tmp_path, cohort):
    c = cohort.curves(variables=["hip_flexion", "knee_flexion"], welch=True)
    args = ("curves", *SAMPLE, "--variables", "hip_flexion,knee_flexion", "--welch")
    d = cli_json(*args)
    assert c.to_dict() == d
    out = cli_csv_dir(tmp_path, *args)
    for name, frame in c.tables.items():
        assert_frame_is_csv(frame, out / f"{name}.csv")
    hip = c.variables["hip_flexion"]
    rec = d["variables"][0]
    samples = rec["samples"]
    assert isinstance(hip.mean_a, np.ndarray) and hip.mean_a.shape == (101,)
    np.testing.assert_array_equal(hip.mean_a, [s["mean_a"] for s in samples])
    np.testing.assert_array_equal(hip.sem_b, [s["sem_b"] for s in samples])
    np.testing.assert_array_equal(hip.p, [np.nan if s["p"] is None else s["p"] for s in samples])
    assert hip.significant.dtype == bool
    # SPM{t}, as the CLI's JSON has it
    np.testing.assert_array_equal(hip.spm_t, rec["spm"]["t"])
    assert hip.threshold == rec["spm"]["threshold"] and hip.spm_t.shape == (101,)
    assert hip.clusters == rec["spm"]["clusters"]
    assert c.samples.height == 2 * 101


def test_curves_method_and_figure_equal_the_cli(tmp_path, cohort):
    c = cohort.curves(method="pointwise", variables="knee_flexion")
    d = cli_json("curves", *SAMPLE, "--method", "pointwise", "--variables", "knee_flexion")
    assert c.to_dict() == d
    # the figure is `gaitkit plot curves`' SVG for the same comparison
    s = cohort.curves()
    cli("plot", "curves", *SAMPLE, "--out", tmp_path)
    (svg,) = tmp_path.glob("*.svg")
    assert s.figure == svg.read_text()
    # in the paper's signs, as `--signs paper` draws it
    paper = tmp_path / "paper"
    cli("plot", "curves", *SAMPLE, "--signs", "paper", "--out", paper)
    (svg,) = paper.glob("*.svg")
    p = cohort.curves(signs="paper")
    assert p.figure == svg.read_text() and p.figure != s.figure
    assert p.to_dict() == s.to_dict()
    with pytest.raises(pygaitkit.StudyError) as e:
        cohort.curves(signs="sideways")
    assert e.value.keyword == "signs"


def test_summary_equals_cli_json(cohort):
    s = cohort.summary()
    assert s.to_dict() == cli_json("summary", *SAMPLE)
    assert len(s.tables) > 2


@pytest.mark.parametrize(
    "read",
    [
        lambda p: pl.read_csv(p, infer_schema_length=0),  # every column text, as in the file
        lambda p: pl.read_csv(p),  # types as polars guesses them
        lambda p: pd.read_csv(p),
        lambda p: pa.csv.read_csv(p),
    ],
    ids=["polars-text", "polars", "pandas", "pyarrow"],
)
def test_dataframes_give_what_their_files_give(read, cohort, analyze_json):
    import pyarrow.csv  # noqa: F401  (pa.csv)

    c = pygaitkit.Cohort(read(LEGS), read(KINEMATICS))
    assert c.analyze().to_dict() == analyze_json
    assert c.to_dict() == cohort.to_dict()
    assert c.params().equals(cohort.params())

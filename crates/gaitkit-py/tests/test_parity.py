"""`import pygaitkit` against the CLI: every function gives the CLI's JSON (or its CSV
files) for the same inputs; a DataFrame in memory gives what its file gives; each
error type carries where; the GIL is released and Ctrl-C stops the model.

Where each expected value comes from: the `gaitkit` binary of the same workspace
(conftest.GAITKIT), run on the same files, compared exactly (the same libraries
compute both; the JSON's floats round-trip)."""

import _thread
import csv
import json
import signal
import threading
import time

import numpy as np
import pandas as pd
import polars as pl
import pytest
from polars.testing import assert_frame_equal

import pygaitkit
from conftest import (
    C3D_DIR,
    KINEMATICS,
    LEGS,
    PAIRED_STUDY,
    SAMPLE,
    assert_frame_is_csv,
    cli,
    cli_csv_dir,
    cli_json,
)

FLATFOOT = C3D_DIR / "PiG_Motion-FlatFoot-Full.c3d"


# ----------------------------------------------------------------- the CLI's JSON


def test_cohort_equals_cli_json_and_csv(tmp_path):
    c = pygaitkit.cohort(LEGS, KINEMATICS)
    assert c.to_dict() == cli_json("cohort", *SAMPLE)
    out = cli_csv_dir(tmp_path, "cohort", *SAMPLE)
    for name, frame in c.tables.items():
        assert_frame_is_csv(frame, out / f"{name}.csv")
    assert c.removed.height == len(c.to_dict()["removed"]) > 0
    assert c.flow["legs_left"].to_list() == [s["legs_left"] for s in c.to_dict()["steps"]]


def test_criteria_keywords_equal_cli_flags():
    c = pygaitkit.cohort(
        LEGS, KINEMATICS, botox={"months": 3}, pf_at_initial_contact={"enabled": False}
    )
    expected = cli_json("cohort", *SAMPLE, "--botox-months", "3", "--no-pf-criterion")
    assert c.to_dict() == expected
    # and they change the cohort (the test could fail)
    assert expected != cli_json("cohort", *SAMPLE)
    none = pygaitkit.cohort(LEGS, KINEMATICS, preset="none")
    assert none.to_dict()["steps"] == [] or all(
        s["removed_legs"] == 0 for s in none.to_dict()["steps"]
    )


def test_analyze_equals_cli_json_and_csv(tmp_path, analyze_json):
    a = pygaitkit.analyze(LEGS, KINEMATICS)
    d = a.to_dict()
    assert d == analyze_json
    out = cli_csv_dir(tmp_path, "analyze", *SAMPLE)
    assert sorted(p.stem for p in out.glob("*.csv")) == sorted(a.tables)
    for name, frame in a.tables.items():
        assert_frame_is_csv(frame, out / f"{name}.csv")
    # the named DataFrames are the JSON's records, one row each, the CLI's keys
    for name in ("descriptives", "correlations", "comparisons"):
        frame = getattr(a, name)
        assert frame.height == len(d[name]) > 0
        assert frame.to_dicts()[0]["p" if name != "descriptives" else "mean"] == d[name][0][
            "p" if name != "descriptives" else "mean"
        ]
    assert a.removed.height == len(d["cohort"]["removed"])
    assert a.correlations.to_pandas()["rho"].tolist() == [r["rho"] for r in d["correlations"]]


def test_analysis_settings_as_keyword_arguments_equal_the_cli_flags():
    # The CLI's analyze flags as keyword arguments (applied by the same library function).
    a = pygaitkit.analyze(
        LEGS,
        KINEMATICS,
        x="ankle_plantarflexion",
        y=["knee_flexion", "hip_adduction"],
        window="early=0:20",
        windows=["stance", "early"],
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


def test_a_bad_analysis_setting_names_the_keyword():
    with pytest.raises(pygaitkit.StudyError, match=r"windows='swing': no such window"):
        pygaitkit.analyze(LEGS, KINEMATICS, windows="swing")
    with pytest.raises(pygaitkit.StudyError, match=r"compare='knee_flexion': `knee_flexion` is the mean over a window: write PARAMETER@WINDOW"):
        pygaitkit.analyze(LEGS, KINEMATICS, compare="knee_flexion")
    with pytest.raises(pygaitkit.StudyError, match=r"unit='hips'"):
        pygaitkit.analyze(LEGS, KINEMATICS, unit="hips")


def test_paired_study_equals_cli():
    a = pygaitkit.analyze(study=PAIRED_STUDY)
    assert a.to_dict() == cli_json("analyze", "--study", PAIRED_STUDY)
    assert any(r["design"] == "paired" for r in a.to_dict()["comparisons"])


def test_params_equals_cli_csv(tmp_path):
    out = tmp_path / "params.csv"
    cli("params", *SAMPLE, "--window", "early=0:10", "--out", out)
    expected = pl.read_csv(out, infer_schema_length=None)
    got = pygaitkit.params(LEGS, KINEMATICS, windows=["early=0:10"])
    assert_frame_equal(got, expected)
    assert "ankle_plantarflexion_early_deg" in got.columns
    assert got.to_pandas().shape == expected.shape


def test_curves_equal_cli_json_with_numpy_arrays(tmp_path):
    c = pygaitkit.curves(LEGS, KINEMATICS, variables=["hip_flexion", "knee_flexion"], welch=True)
    d = cli_json("curves", *SAMPLE, "--variables", "hip_flexion,knee_flexion", "--welch")
    assert c.to_dict() == d
    out = cli_csv_dir(tmp_path, "curves", *SAMPLE, "--variables", "hip_flexion,knee_flexion", "--welch")
    for name, frame in c.tables.items():
        assert_frame_is_csv(frame, out / f"{name}.csv")
    hip = c.variables["hip_flexion"]
    samples = d["variables"][0]["samples"]
    assert isinstance(hip.mean_a, np.ndarray) and hip.mean_a.shape == (101,)
    np.testing.assert_array_equal(hip.mean_a, [s["mean_a"] for s in samples])
    np.testing.assert_array_equal(hip.p, [np.nan if s["p"] is None else s["p"] for s in samples])
    assert hip.significant.dtype == bool
    assert "reason" not in hip.arrays  # all null: not an array
    # SPM{t}, as the CLI's JSON has it
    spm = d["variables"][0]["spm"]
    np.testing.assert_array_equal(hip.spm["t"], spm["t"])
    assert hip.spm["threshold"] == spm["threshold"] and hip.spm["t"].shape == (101,)
    assert c.samples.height == 2 * 101


def test_simulate_equals_cli_json():
    sim = pygaitkit.simulate(
        "equinus", "soleus", posture="standing", set={"contact_stiffness_n_per_m": "2e5"}, report=True
    )
    d = cli_json(
        "simulate", "--muscle", "soleus", "--posture", "standing",
        "--set", "contact_stiffness_n_per_m=2e5",
    )
    assert sim.to_dict() == d
    runs = pygaitkit.simulate("equinus", "soleus", posture="standing", set={"contact_stiffness_n_per_m": "2e5"})
    assert isinstance(runs, pl.DataFrame) and runs.height == 1
    assert runs["pelvic_retraction_change_deg"][0] == d["runs"][0]["changes_deg"]["pelvic_retraction"]


def test_simulate_all_equals_cli_json():
    sim = pygaitkit.simulate(report=True)
    d = cli_json("simulate")
    assert sim.to_dict() == d
    assert sim.runs.height == len(d["runs"]) == 24
    assert sim.claims.height == len(d["claims"])


def test_summary_equals_cli_json():
    s = pygaitkit.summary(LEGS, KINEMATICS)
    assert s.to_dict() == cli_json("summary", *SAMPLE)
    assert len(s.tables) > 2


def test_import_c3d_equals_cli_out(tmp_path):
    out = tmp_path / "kin.csv"
    cli("import-c3d", FLATFOOT, "--visit-date", "2024-05-01", "--out", out, "--strict")
    expected = pl.read_csv(out, infer_schema_length=None)
    got = pygaitkit.import_c3d(FLATFOOT, visit_date="2024-05-01")
    assert_frame_equal(got, expected)
    assert got.height > 0


def test_read_c3d_equals_cli_info_and_export(tmp_path):
    c = pygaitkit.read_c3d(FLATFOOT)
    info = json.loads(cli("c3d-info", FLATFOOT, "--format", "json").stdout)[0]
    assert c.to_dict() == info
    assert c.point_rate == 100.0 and c.analog_rate == 1000.0 and "R_GL" in c.analog_labels
    assert c.parameters["POINT"]["RATE"] == 100.0
    h = c.header
    assert c.points.shape == (h["last_frame"] - h["first_frame"] + 1, h["points"], 3)
    # the arrays are the CLI's c3d-export CSVs (float data: as the 32-bit values stored)
    pts, ana = tmp_path / "p.csv", tmp_path / "a.csv"
    cli("c3d-export", FLATFOOT, "--points", pts, "--analogs", ana)
    for path, array in ((pts, c.points.reshape(c.points.shape[0], -1)), (ana, c.analogs)):
        with open(path, newline="") as f:
            rows = list(csv.reader(f))[1:]
        expected = np.array(
            [[np.nan if x == "" else float(x) for x in r[2:]] for r in rows], dtype=np.float32
        )
        assert expected.shape == array.shape
        np.testing.assert_array_equal(expected, array.astype(np.float32))
    assert np.isnan(c.points).any() and np.isfinite(c.points).any()
    import_report = cli_json("import-c3d", FLATFOOT, "--visit-date", "2024-05-01", "--out", tmp_path / "k.csv")
    for side in import_report["files"][0]["sides"]:
        for label in side["labels"]:
            assert label in c.point_labels


# ------------------------------------------------- a DataFrame in memory, its file


@pytest.mark.parametrize("reader", [pl.read_csv, pd.read_csv], ids=["polars", "pandas"])
def test_dataframes_give_what_their_files_give(reader, analyze_json):
    legs, kin = reader(LEGS), reader(KINEMATICS)
    assert pygaitkit.analyze(legs, kin).to_dict() == analyze_json
    assert pygaitkit.cohort(legs, kin).to_dict() == pygaitkit.cohort(LEGS, KINEMATICS).to_dict()
    assert_frame_equal(pygaitkit.params(legs, [kin]), pygaitkit.params(LEGS, KINEMATICS))


# ---------------------------------------------------------------------- errors


def bad_legs(tmp_path):
    text = LEGS.read_text().splitlines()
    header = text[0].split(",")
    col = header.index("side")
    cells = text[3].split(",")
    cells[col] = "X"
    text[3] = ",".join(cells)
    p = tmp_path / "legs.csv"
    p.write_text("\n".join(text) + "\n")
    return p


def test_input_error_names_file_row_column_value(tmp_path):
    p = bad_legs(tmp_path)
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.cohort(p, KINEMATICS)
    err = e.value
    assert (err.file, err.row, err.column, err.value) == (str(p), 4, "side", "X")
    # the CLI says the same
    assert str(err) in cli("cohort", "--legs", p, "--kinematics", KINEMATICS, check=False).stderr
    assert isinstance(err, pygaitkit.GaitkitError)


def test_input_error_from_a_dataframe_names_the_dataframe(tmp_path):
    df = pl.read_csv(bad_legs(tmp_path), infer_schema_length=0)
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.analyze(df, KINEMATICS)
    assert (e.value.file, e.value.row, e.value.column, e.value.value) == (
        "<legs DataFrame>", 4, "side", "X",
    )
    assert "<legs DataFrame>" in str(e.value) and "gaitkit-" not in str(e.value)


def test_missing_file_is_an_input_error():
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.params("/nonexistent/legs.csv", KINEMATICS)
    assert e.value.file == "/nonexistent/legs.csv" and e.value.row is None


def test_c3d_errors_are_input_errors():
    for name in ("Empty.c3d", "badParameterOffset.c3d"):
        path = C3D_DIR / name
        with pytest.raises(pygaitkit.InputError) as e:
            pygaitkit.read_c3d(path)
        assert e.value.file == str(path)
        with pytest.raises(pygaitkit.InputError):
            pygaitkit.import_c3d(path, visit_date="2024-05-01")


def test_study_errors():
    with pytest.raises(pygaitkit.StudyError, match="unknown criterion `botoxx`"):
        pygaitkit.cohort(LEGS, KINEMATICS, botoxx={"months": 3})
    with pytest.raises(pygaitkit.StudyError, match="no key `month`"):
        pygaitkit.cohort(LEGS, KINEMATICS, botox={"month": 3})
    with pytest.raises(pygaitkit.StudyError):
        pygaitkit.params(LEGS, KINEMATICS, windows=["bad=50:10"])
    with pytest.raises(pygaitkit.StudyError):
        pygaitkit.curves(LEGS, KINEMATICS, groups=["hemiplegia", "nobody"])
    with pytest.raises(pygaitkit.StudyError):
        pygaitkit.import_c3d(FLATFOOT, visit_date="May 1st")


def test_model_errors():
    with pytest.raises(pygaitkit.ModelError, match="unknown parameter `nope`"):
        pygaitkit.simulate(set={"nope": 1})
    with pytest.raises(pygaitkit.ModelError):
        pygaitkit.simulate("no_such_set")
    with pytest.raises(pygaitkit.ModelError):
        pygaitkit.simulate(muscle="biceps")


# ------------------------------------------------------------- GIL and Ctrl-C


def test_simulate_releases_the_gil():
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.005)

    t = threading.Thread(target=tick)
    t.start()
    time.sleep(0.05)
    start = time.perf_counter()
    pygaitkit.simulate()
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if start <= x <= end]
    # the second thread kept running throughout: many ticks, no long gap
    assert end - start > 0.5
    assert len(during) > 20
    gaps = np.diff([start, *during, end])
    assert gaps.max() < 0.25 * (end - start)


def test_ctrl_c_stops_simulate():
    # Python's own Ctrl-C handler, whatever the process was started with: a shell starts
    # a background job with SIGINT ignored, and then Python installs none and
    # `interrupt_main` does nothing.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        full = time.perf_counter()
        timer = threading.Timer(0.3, _thread.interrupt_main)
        timer.start()
        with pytest.raises(KeyboardInterrupt) as stopped:
            pygaitkit.simulate()
        elapsed = time.perf_counter() - full
        timer.join()
    finally:
        signal.signal(signal.SIGINT, previous)
    # Stopped inside the simulation (between two of its runs, tens of ms each).
    assert stopped.traceback[-1].name == "simulate", stopped.traceback
    assert elapsed < 1.5

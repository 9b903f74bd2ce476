"""The curves result's designs (Hotelling's T², ANOVA, paired SPM{t}, confidence
bands) as objects and DataFrames: every value equals the CLI's `curves --study
--format json` on the same study (the expected values are the CLI's output)."""

import math

import numpy as np
import pygaitkit
import pytest

from conftest import KINEMATICS, LEGS, ROOT, cli, cli_json

HOTELLING = ROOT / "tests" / "data" / "spm_hotelling" / "sample-hotelling.toml"
PAIRED_HOTELLING = ROOT / "tests" / "data" / "spm_hotelling" / "sample-paired-hotelling.toml"


def same(a, b):
    """Equal numbers (NaN in Python where the JSON has null)."""
    if b is None:
        return a is None or (isinstance(a, float) and math.isnan(a))
    return a == b


@pytest.mark.parametrize("study", [HOTELLING, PAIRED_HOTELLING])
def test_designs_equal_the_cli_json(study):
    want = cli_json("curves", "--study", study)["designs"]
    c = pygaitkit.Cohort(study=study).curves()
    got = c.designs
    assert [d.design for d in got] == [w["design"] for w in want]
    assert any(d.stat == "T2" for d in got)
    for d, w in zip(got, want):
        assert d.info == w
        spm = w["spm"]
        if d.stat == "t":
            continue
        assert d.variables == w["variables"] and d.groups == w["groups"]
        assert d.n == w["n"] and d.df == spm["df"] and d.fwhm == spm["fwhm"]
        assert d.threshold == spm["threshold"] and d.clusters == spm["clusters"]
        assert isinstance(d.z, np.ndarray) and d.z.tolist() == spm["z"]


def test_design_frames_equal_the_cli_json():
    want = cli_json("curves", "--study", HOTELLING)["designs"]
    c = pygaitkit.Cohort(study=HOTELLING).curves()
    table = c.design_table
    assert table["design"].to_list() == [w["design"] for w in want]
    assert table["stat"].to_list() == ["T2", "T2"]
    assert table["threshold"].to_list() == [w["spm"]["threshold"] for w in want]
    assert table["df2"].to_list() == [w["spm"]["df"][1] for w in want]
    clusters = c.design_clusters
    flat = [(i, k) for i, w in enumerate(want) for k in w["spm"]["clusters"]]
    assert clusters.height == len(flat)
    for row, (i, k) in zip(clusters.iter_rows(named=True), flat):
        assert row["index"] == i
        assert (row["start_pct"], row["end_pct"], row["p"]) == (k["start_pct"], k["end_pct"], k["p"])
    samples = c.design_samples
    assert samples.height == 101 * len(want)
    assert samples.filter(samples["index"] == 1)["z"].to_list() == want[1]["spm"]["z"]


def test_confidence_bands_equal_the_cli_json():
    j = cli_json("curves", "--study", HOTELLING)
    c = pygaitkit.Cohort(study=HOTELLING).curves()
    for v in j["variables"]:
        ci = c[v["variable"]].ci
        assert ci["kind"] == "two_sample" and ci["h0reject"] == v["ci"]["h0reject"]
        for key in ("mean_difference", "lower", "upper"):
            assert ci[key].tolist() == v["ci"][key]
    paired = cli_json("curves", "--study", PAIRED_HOTELLING)["designs"]
    got = pygaitkit.Cohort(study=PAIRED_HOTELLING).curves().designs
    for d, w in zip(got, paired):
        if w["design"] != "paired":
            continue
        assert d.ci is not None and d.ci["kind"] == "paired_sample"
        for key in ("lower", "upper"):
            if w["ci"][key] is None:
                assert d.ci[key] is None and d.ci["reason"] == w["ci"]["reason"]
            else:
                assert all(same(a, b) for a, b in zip(d.ci[key].tolist(), w["ci"][key]))


def test_a_curves_result_without_designs_has_none():
    c = pygaitkit.Cohort(LEGS, KINEMATICS).curves()
    assert c.designs == []
    assert c.design_table.height == 0 and c.design_samples.height == 0


# ANCOVA on walking speed: the covariate is each leg's mean over its cycles in the
# per-cycle spatiotemporal table (tests/data/leg_params: the three Plug-in Gait captures
# of tests/data/c3d imported by `gaitkit import-c3d --spatiotemporal-out`). Expected
# values: the CLI's `curves --study … --format json` on the same files.
LEG_PARAMS = ROOT / "tests" / "data" / "leg_params"
ANCOVA_SPEED = LEG_PARAMS / "ancova.toml"


def _study_without_data(tmp_path):
    """ancova.toml without its [data] section: the files are given to the call."""
    text = ANCOVA_SPEED.read_text(encoding="utf-8")
    head, rest = text.split("[data]", 1)
    rest = rest.split("\n\n", 1)[1]
    path = tmp_path / "ancova-nodata.toml"
    path.write_text(head + rest, encoding="utf-8")
    return path


def test_ancova_on_walking_speed_from_the_study_equals_the_cli_json():
    want = cli_json("curves", "--study", ANCOVA_SPEED, "--normality")["designs"]
    got = pygaitkit.Cohort(study=ANCOVA_SPEED).curves(normality=True).designs
    assert [d.info for d in got] == want
    adjusted = [d for d in got if d.info["covariates"] == ["walking_speed"]]
    assert len(adjusted) == 2
    for d in adjusted:
        # The F field of the ANCOVA itself, not a reason that the covariate is missing.
        assert d.reason is None and isinstance(d.z, np.ndarray) and len(d.z) == 101
        assert d.df == [1.0, 3.0]  # 6 legs, 2 groups, 1 covariate
        # Asked, the residuals' normality: too few legs for K² (spm1d's 8), said so.
        assert d.normality is not None and "too few" in d.normality["reason"]


@pytest.mark.parametrize("as_frame", [False, True])
def test_ancova_on_walking_speed_with_the_table_given_equals_the_cli_json(tmp_path, as_frame):
    import polars as pl

    study = _study_without_data(tmp_path)
    files = {name: LEG_PARAMS / f"{name}.csv" for name in ("legs", "kinematics", "spatiotemporal")}
    want = cli_json(
        "curves", "--study", study, "--legs", files["legs"], "--kinematics", files["kinematics"],
        "--spatiotemporal", files["spatiotemporal"],
    )["designs"]
    given = {k: (pl.read_csv(v, infer_schema=False) if as_frame else v) for k, v in files.items()}
    c = pygaitkit.Cohort(given["legs"], [given["kinematics"]], study=study,
                         spatiotemporal=given["spatiotemporal"])
    got = c.curves().designs
    assert [d.info for d in got] == want
    assert got[0].info["covariates"] == ["walking_speed"] and got[0].reason is None


def test_ancova_on_walking_speed_without_the_table_says_why_as_the_cli(tmp_path):
    study = _study_without_data(tmp_path)
    legs, kin = LEG_PARAMS / "legs.csv", LEG_PARAMS / "kinematics.csv"
    want = cli_json("curves", "--study", study, "--legs", legs, "--kinematics", kin)["designs"]
    got = pygaitkit.Cohort(legs, [kin], study=study).curves().designs
    assert [d.info for d in got] == want
    assert got[0].z is None and "needs a spatiotemporal table" in got[0].reason


# Each design's figure: the SVG file `gaitkit plot curves --study … --out DIR` writes
# for it, byte for byte (the one drawing, gait-pages' figures::field for F and T²,
# figures::curves for paired designs).
ANCOVA_AGE = ROOT / "data" / "studies" / "ancova-age.toml"


@pytest.mark.parametrize("study", [HOTELLING, PAIRED_HOTELLING, ANCOVA_AGE])
def test_design_figures_are_the_plot_curves_files(tmp_path, study):
    out = tmp_path / "fig"
    cli("plot", "curves", "--study", study, "--out", out)
    written = {p.stem: p.read_text(encoding="utf-8") for p in out.glob("*.svg")}
    c = pygaitkit.Cohort(study=study).curves()
    figures = c.figures
    assert figures
    # (Booleans compared, not the SVG texts: pytest's diff of two large texts is slow.)
    differ = [name for name, svg in figures.items() if written.get(name) != svg]
    assert differ == [], f"not the CLI's file: {differ} (written: {sorted(written)})"
    # Every design figure the CLI writes is one of the comparison's.
    assert {n for n in written if n.startswith(("spm-field-", "curves-design-"))} <= set(figures)
    for d in c.designs:
        assert d.figure_name is not None, d
        same = d.svg() == written[d.figure_name] == d._repr_svg_()
        assert same, f"{d}: not the CLI's {d.figure_name}.svg"
        if d.stat in ("F", "T2"):
            assert d.figure_name.startswith("spm-field-")
            assert f"SPM{{{'T²' if d.stat == 'T2' else 'F'}}}" in d.svg()
        else:
            assert d.figure_name.startswith("curves-design-")


def test_design_figure_draws_the_residuals_normality_when_asked():
    # ancova-age.toml asks `[analysis] normality = true`: each F panel has its K² field
    # (threshold K²*) beside it, one entry a row; without it, two panels a row.
    asked = pygaitkit.Cohort(study=ANCOVA_AGE).curves().designs
    assert all(d.normality is not None and d.normality["z"] is not None for d in asked)
    svg = asked[0].svg()
    assert "normality of the residuals" in svg and "SPM{K²} K²* = " in svg
    assert svg.count("normality of the residuals") == len(asked)
    plain = pygaitkit.Cohort(study=HOTELLING).curves().designs
    assert all(d.normality is None for d in plain)
    assert "K²" not in plain[0].svg()

"""The curves result's designs (Hotelling's T², ANOVA, paired SPM{t}, confidence
bands) as objects and DataFrames: every value equals the CLI's `curves --study
--format json` on the same study (the expected values are the CLI's output)."""

import math

import numpy as np
import pygaitkit
import pytest

from conftest import KINEMATICS, LEGS, ROOT, cli_json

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

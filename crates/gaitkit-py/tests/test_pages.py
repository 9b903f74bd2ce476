"""`Cohort.patient(...)` against `gaitkit patient`: the page byte for byte for the
same inputs (the same library calls make it), the scores as a typed DataFrame that
holds the page's numbers, the Movement Analysis Profile as an SVG figure; errors
name the keyword.

Where each expected value comes from: the `gaitkit` binary of the same workspace
(conftest.GAITKIT) writing the page for the same files and options."""

import re

import polars as pl
import pytest

import pygaitkit
from conftest import KINEMATICS, LEGS, PAIRED_STUDY, ROOT, cli

GVS = ["pelvis_tilt", "pelvis_obliquity", "pelvis_rotation", "hip_flexion", "hip_adduction",
       "hip_rotation", "knee_flexion", "ankle_dorsiflexion", "foot_progression"]


@pytest.fixture(scope="module")
def cohort():
    return pygaitkit.Cohort(str(LEGS), str(KINEMATICS))


def cli_page(tmp_path, patient, *args):
    out = tmp_path / "patient.html"
    cli("patient", patient, "--legs", LEGS, "--kinematics", KINEMATICS, *args, "--out", out)
    return out.read_text(encoding="utf-8")


def test_patient_page_equals_cli_byte_for_byte(cohort, tmp_path):
    r = cohort.patient("S0001")
    assert isinstance(r, pygaitkit.PatientReport)
    assert r.to_html() == cli_page(tmp_path, "S0001")
    assert "SYNTHETIC" in r.to_html()
    other = cohort.patient("S0002", speed="Fast")
    assert other.to_html() == cli_page(tmp_path, "S0002", "--speed", "Fast")
    assert other.to_html() != cohort.patient("S0002").to_html()


def test_scores_are_the_pages_numbers(cohort):
    r = cohort.patient("S0001")
    s = r.scores
    assert s.schema == {"visit": pl.Utf8, "side": pl.Utf8, "variable": pl.Utf8,
                        "score_deg": pl.Float64}
    legs = s.filter(pl.col("variable") == "gps")["side"].to_list()
    assert legs and set(legs) <= {"L", "R"}
    assert set(s["variable"]) == set(GVS) | {"gps", "overall_gps"}
    # every score is printed in the page's GVS/GPS table, at two decimals
    html = r.to_html()
    table = html[html.index('id="map"'):]
    printed = set(re.findall(r"<td[^>]*>(-?\d+\.\d\d)</td>", table))
    for x in s["score_deg"].drop_nulls():
        assert f"{x:.2f}" in printed, x
    g = r.gps()
    assert set(g) == set(legs) | {"both"} and g["both"] > 0


def test_map_figure_is_svg_for_jupyter(cohort):
    r = cohort.patient("S0001")
    svg = r.map._repr_svg_()
    assert svg.startswith("<svg") and svg.rstrip().endswith("</svg>")
    assert r.figures["map"] is r.map
    assert "<table" in r._repr_html_() and "<svg" in r._repr_html_()


GOLDEN_INPUTS = ROOT / "crates" / "gaitkit" / "tests" / "golden" / "inputs"


def test_patient_page_with_trials_and_spatiotemporal_equals_cli(tmp_path):
    # A real Plug-in Gait capture's import (kinetics, spatiotemporal): the golden case
    # `patient-c3d-full`'s inputs.
    kin, st = GOLDEN_INPUTS / "k_c3d.csv", GOLDEN_INPUTS / "st_c3d.csv"
    # The legs with kinematics (the golden legs table has one without,
    # which a cohort refuses).
    lines = (GOLDEN_INPUTS / "legs_emg.csv").read_text(encoding="utf-8").splitlines()
    legs = tmp_path / "legs.csv"
    legs.write_text("\n".join([lines[0]] + [x for x in lines[1:] if not x.startswith("OTHER,")])
                    + "\n", encoding="utf-8")
    c = pygaitkit.Cohort(str(legs), str(kin), pf_at_initial_contact={"enabled": False})
    r = c.patient("flatFoot", spatiotemporal=st, trials=True, speed="slow")
    out = tmp_path / "p.html"
    cli("patient", "flatFoot", "--legs", legs, "--kinematics", kin, "--spatiotemporal", st,
        "--trials", "--speed", "slow", "--out", out)
    assert r.to_html() == out.read_text(encoding="utf-8")
    assert r.to_html() != c.patient("flatFoot", speed="slow").to_html()


def test_report_equals_cli_byte_for_byte(tmp_path):
    # The paper's study asks for the model: its runs, claims and summary are in the page.
    c = pygaitkit.Cohort(str(LEGS), str(KINEMATICS))
    out = tmp_path / "report.html"
    cli("report", "--legs", LEGS, "--kinematics", KINEMATICS, "--out", out)
    html = c.report()
    assert html == out.read_text(encoding="utf-8")
    assert "<svg" in html and "Model" in html
    # A paired study without the model, the curves drawn in the paper's signs.
    p = pygaitkit.Cohort(study=PAIRED_STUDY)
    out2 = tmp_path / "paired.html"
    cli("report", "--study", PAIRED_STUDY, "--signs", "paper", "--out", out2)
    assert p.report(signs="paper") == out2.read_text(encoding="utf-8")


def test_report_errors():
    c = pygaitkit.Cohort(str(LEGS), str(KINEMATICS))
    for keyword, value in [("alpha", 2.0), ("method", "bayes"), ("side", "X"),
                           ("signs", "upside-down"), ("posture_set", "handstand")]:
        with pytest.raises(pygaitkit.StudyError) as e:
            c.report(**{keyword: value})
        assert e.value.keyword == keyword
    with pytest.raises(TypeError):
        c.report(colour="red")
    p = pygaitkit.Cohort(study=PAIRED_STUDY)
    with pytest.raises(pygaitkit.StudyError) as e:
        p.report(sensitivity=GOLDEN_INPUTS / "sensitivity.json")
    assert e.value.keyword == "sensitivity"


def test_patient_page_errors(cohort, tmp_path):
    with pytest.raises(pygaitkit.StudyError) as e:
        cohort.patient("S0001", visits="1999-01-01")
    assert e.value.keyword == "visits"
    with pytest.raises(pygaitkit.StudyError) as e:
        cohort.patient("S0001", speed="warp")
    assert e.value.keyword == "speed"
    with pytest.raises(pygaitkit.StudyError, match="S9999"):
        cohort.patient("S9999")
    # A cohort made from data frames keeps each trial's curves too: its page overlays
    # them as the files' page does (the same number of trial lines, the same scores).
    frames = pygaitkit.Cohort(pl.read_csv(LEGS), pl.read_csv(KINEMATICS))
    a, b = frames.patient("S0001", trials=True), cohort.patient("S0001", trials=True)
    assert a.scores.equals(b.scores)
    assert a.to_html().count("<polyline") == b.to_html().count("<polyline") > 0


def test_patient_page_from_data_frames(cohort):
    # The same legs and curves as frames: the same scores (the page's numbers), the
    # page naming the frames instead of the files.
    frames = pygaitkit.Cohort(pl.read_csv(LEGS), pl.read_csv(KINEMATICS))
    a, b = frames.patient("S0001"), cohort.patient("S0001")
    assert a.scores.equals(b.scores)
    assert "<svg" in a.to_html() and a.to_html() != b.to_html()

"""Per-trial measures and the GDI in Python equal the CLI's.

Expected values: the `gaitkit` CLI on the same files (`params --measure … --out`,
`analyze … --format json`), which the Rust tests check against NumPy
(tests/reference/measures_reference.py, gdi_reference.py). A measure taken per trial
(`knee_flexion@swing:max`, `@foot_off`, `:argmax`) needs each trial's curves, which
a Cohort keeps whatever it is later asked.
"""

import polars as pl
import pytest

import pygaitkit
from conftest import KINEMATICS, LEGS, ROOT, SAMPLE, assert_frame_is_csv, cli, cli_json

CONTROLS = ROOT / "tests" / "data" / "gdi" / "controls.csv"
BASIS = ROOT / "tests" / "data" / "gdi" / "basis_controls.csv"
MEASURES = "swing:max,swing:argmax,stance:range,foot_off"


@pytest.fixture(scope="module")
def sample():
    return pygaitkit.Cohort(str(LEGS), str(KINEMATICS))


def test_params_measures_equal_cli(tmp_path, sample):
    out = tmp_path / "params.csv"
    cli("params", *SAMPLE, "--measure", MEASURES, "--window", "early_swing=foot_off:swing:0.5",
        "--out", out)
    got = sample.params(windows=["early_swing=foot_off:swing:0.5"], measure=MEASURES)
    assert_frame_is_csv(got, out)
    col = "knee_flexion_swing_max_deg"
    assert col in got.columns and got[col].null_count() == 0, got.columns
    assert got["knee_flexion_swing_argmax_pct"].null_count() == 0
    # A list is the same as the comma-separated string.
    assert got.equals(sample.params(windows="early_swing=foot_off:swing:0.5",
                                    measure=MEASURES.split(",")))


def test_params_measures_from_data_frames_equal_cli(tmp_path):
    frames = pygaitkit.Cohort(pl.read_csv(LEGS, infer_schema_length=0), pl.read_csv(KINEMATICS))
    out = tmp_path / "params.csv"
    cli("params", *SAMPLE, "--measure", "swing:max", "--out", out)
    assert_frame_is_csv(frames.params(measure="swing:max"), out)


def test_analyze_measures_equal_cli(sample):
    compare = "knee_flexion@swing:max,knee_flexion@swing:argmax,knee_flexion@foot_off"
    got = sample.analyze(compare=compare).to_dict()
    want = cli_json("analyze", *SAMPLE, "--compare", compare)
    assert got == want
    values = [r["mean_a"] for r in got["comparisons"]]
    assert values and all(v is not None for v in values), got["comparisons"]
    x = "knee_flexion@swing:max,knee_flexion@swing:argmax"
    assert sample.analyze(x=x, y="pelvic_retraction", groups="diplegia").to_dict() == cli_json(
        "analyze", *SAMPLE, "--x", x, "--y", "pelvic_retraction", "--groups", "diplegia")


def test_a_study_that_measures_per_trial_equals_cli(tmp_path):
    # A study's comparison of per-trial measures (its [data]: the paired sample).
    paired = ROOT / "data" / "sample-paired"
    study = tmp_path / "peaks.toml"
    study.write_text(
        'name = "peaks"\nconditions = ["barefoot", "afo"]\n'
        f'[data]\nlegs = "{paired / "legs.csv"}"\nkinematics = "{paired / "kinematics.csv"}"\n'
        '[[groups]]\nname = "involved legs"\ncolumn = "involved"\nvalues = ["true"]\n'
        'involved_only = true\n[criteria]\npreset = "none"\n'
        '[[comparisons]]\ndesign = "paired"\nby = "condition"\na = "barefoot"\nb = "afo"\n'
        'tests = ["paired_t"]\n'
        'parameters = ["knee_flexion@swing:max", "knee_flexion@foot_off", '
        '"ankle_plantarflexion@stance:argmin"]\n'
    )
    got = pygaitkit.Cohort(study=study).analyze().to_dict()
    assert got == cli_json("analyze", "--study", study)
    rows = got["comparisons"]
    # every measure has its values (per trial: the trials' curves were kept)
    assert len(rows) == 3 and all(r["mean_a"] is not None for r in rows), rows
    assert rows[0]["t"] is not None and rows[0]["measure"] == "max"


def test_gdi_controls_and_basis_equal_cli(tmp_path, sample):
    # On the Cohort (read once) and per call, as --gdi-controls / --gdi-basis.
    with_controls = pygaitkit.Cohort(str(LEGS), str(KINEMATICS), gdi_controls=CONTROLS)
    for args, cohort, kw in [
        (["--gdi-controls", CONTROLS], with_controls, {}),
        (["--gdi-controls", CONTROLS], sample, {"gdi_controls": CONTROLS}),
        (["--gdi-controls", CONTROLS, "--gdi-basis", BASIS], sample,
         {"gdi_controls": CONTROLS, "gdi_basis": BASIS}),
        (["--gdi-controls", CONTROLS, "--gdi-basis", BASIS], with_controls,
         {"gdi_basis": BASIS}),
    ]:
        out = tmp_path / "params.csv"
        cli("params", *SAMPLE, *args, "--out", out)
        got = cohort.params(**kw)
        assert_frame_is_csv(got, out)
        assert got["gdi"].null_count() < got.height
        want = cli_json("analyze", *SAMPLE, *args, "--compare", "gdi", "--x", "gdi",
                        "--y", "gps", "--groups", "diplegia")
        assert cohort.analyze(compare="gdi", x="gdi", y="gps", groups="diplegia",
                              **kw).to_dict() == want
    # The basis file changes the scores (another basis than the fitted one).
    a = with_controls.params()["gdi"]
    b = with_controls.params(gdi_basis=BASIS)["gdi"]
    assert (a - b).abs().max() > 1


def test_gdi_in_a_study_file(tmp_path):
    study = tmp_path / "gdi.toml"
    study.write_text(
        'name = "gdi"\n'
        '[[groups]]\nname = "diplegia"\ncolumn = "diagnosis"\nvalues = ["diplegia"]\n'
        '[indices]\n'
        f'gdi_controls = "{CONTROLS}"\ngdi_basis = "{BASIS}"\n'
    )
    out = tmp_path / "params.csv"
    cli("params", "--study", study, *SAMPLE, "--out", out)
    got = pygaitkit.Cohort(str(LEGS), str(KINEMATICS), study=study).params()
    assert_frame_is_csv(got, out)
    assert got["gdi"].null_count() < got.height
    # the study's basis is used: the flags give the same table
    want = tmp_path / "want.csv"
    cli("params", "--study", study, *SAMPLE, "--gdi-controls", CONTROLS, "--gdi-basis", BASIS,
        "--out", want)
    assert out.read_text() == want.read_text()
    # controls given over the study's keep the study's basis, as --gdi-controls does
    over = pygaitkit.Cohort(str(LEGS), str(KINEMATICS), study=study,
                            gdi_controls=CONTROLS).params()
    assert over.equals(got)


def test_gdi_errors(tmp_path, sample):
    bad = tmp_path / "basis.csv"
    lines = BASIS.read_text().splitlines()
    cells = lines[7].split(",")
    cells[4] = "oops"
    lines[7] = ",".join(cells)
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(pygaitkit.InputError) as e:
        sample.params(gdi_controls=CONTROLS, gdi_basis=bad)
    assert (e.value.file, e.value.row, e.value.column, e.value.value) == (
        str(bad), 8, "feature_3", "oops")
    p = cli("params", *SAMPLE, "--gdi-controls", CONTROLS, "--gdi-basis", bad, "--out", "-",
            check=False)
    assert p.returncode != 0 and "row 8" in p.stderr and "feature_3" in p.stderr, p.stderr
    # A basis alone, without controls to score against.
    with pytest.raises(pygaitkit.StudyError, match="controls"):
        sample.params(gdi_basis=BASIS)
    with pytest.raises(pygaitkit.StudyError, match="controls"):
        pygaitkit.Cohort(str(LEGS), str(KINEMATICS), gdi_basis=BASIS)
    p = cli("params", *SAMPLE, "--gdi-basis", BASIS, "--out", "-", check=False)
    assert p.returncode != 0 and "controls" in p.stderr, p.stderr

"""`pygaitkit.C3d`, `import_c3d` and `merge_emg` against the CLI: a file's arrays are
`gaitkit c3d-export`'s CSVs and its metadata `c3d-info --format json`; the imported
tables are the files `import-c3d` writes; the merged legs table is `legs merge
--out`'s file byte for byte, the account its JSON.

Where each expected value comes from: the `gaitkit` binary of the same workspace on
the repository's Vicon Plug-in Gait captures (tests/data/c3d) and the golden
inputs of `legs merge` (crates/gaitkit/tests/golden/inputs); compared exactly, the
exported CSVs at the 32-bit precision the files store."""

import csv
import json

import numpy as np
import polars as pl
import pytest

import pygaitkit
from conftest import C3D_DIR, ROOT, assert_frame_is_csv, cli, cli_json

FLATFOOT = C3D_DIR / "PiG_Motion-FlatFoot-Full.c3d"
FF3 = C3D_DIR / "PiG_Motion3_FF.c3d"
MANIFEST = ROOT / "tests" / "data" / "leg_params" / "manifest.csv"
GOLDEN_INPUTS = ROOT / "crates" / "gaitkit" / "tests" / "golden" / "inputs"


def test_c3d_equals_cli_info_and_export(tmp_path):
    c = pygaitkit.C3d(FLATFOOT)
    info = json.loads(cli("c3d-info", FLATFOOT, "--format", "json").stdout)[0]
    assert c.to_dict() == info
    assert c.point_rate == 100.0 and c.analog_rate == 1000.0 and "R_GL" in c.analog_labels
    assert c.point_unit == "mm"
    assert c.parameters["POINT"]["RATE"] == 100.0
    h = c.header
    frames = h["last_frame"] - h["first_frame"] + 1
    assert c.points.shape == (frames, h["points"], 3) == (frames, len(c.point_labels), 3)
    assert c.residuals.shape == c.points.shape[:2]
    assert c.analogs.shape == (frames * h["analog_samples_per_frame"], len(c.analog_labels))
    assert len(c.analog_units) == len(c.analog_labels)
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
    # NaN exactly where the residual is negative (the C3D mark of an invalid sample)
    invalid = c.residuals < 0
    assert invalid.any() and (~invalid).any()
    assert (np.isnan(c.points).all(axis=2) == invalid).all()
    assert not np.isnan(c.points[~invalid]).any()
    # the arrays are the caller's to change
    c.points[0, 0, 0] = 1.0


def test_c3d_events_and_labels():
    c = pygaitkit.C3d(FLATFOOT)
    info = c.to_dict()
    assert c.events.schema == {"context": pl.Utf8, "label": pl.Utf8, "time_s": pl.Float64,
                               "frame": pl.Int64}
    assert c.events.to_dicts() == info["events"] and c.events.height > 0
    assert {"Foot Strike", "Foot Off"} <= set(c.events["label"])
    np.testing.assert_array_equal(c.point("LANK"), c.points[:, c.point_labels.index("LANK")])
    np.testing.assert_array_equal(c.analog("R_GL"), c.analogs[:, c.analog_labels.index("R_GL")])
    with pytest.raises(KeyError, match="no point 'XYZ'"):
        c.point("XYZ")
    assert "FlatFoot" in repr(c) and "<table>" in c._repr_html_()


def test_import_c3d_equals_cli_files(tmp_path):
    k, st, emg = tmp_path / "k.csv", tmp_path / "st.csv", tmp_path / "emg.csv"
    report = cli_json(
        "import-c3d", FLATFOOT, FF3, "--visit-date", "2020-01-01", "--strict",
        "--emg-gastrocnemius", "R=R_GL,L=L_GL", "--emg-out", emg,
        "--spatiotemporal-out", st, "--out", k,
    )
    got = pygaitkit.import_c3d(
        [FLATFOOT, FF3], visit_date="2020-01-01", emg_gastrocnemius="R=R_GL,L=L_GL"
    )
    assert_frame_is_csv(got.kinematics, k)
    assert_frame_is_csv(got.spatiotemporal, st)
    assert_frame_is_csv(got.emg, emg)
    assert got.kinematics.height > 0 and got.spatiotemporal.height > 0
    assert got.kinematics.schema["patient_id"] == pl.Utf8
    assert got.rejected.height == 0
    assert [f["sides"] for f in got.files] == [f["sides"] for f in report["files"]]
    assert pygaitkit.import_c3d(FLATFOOT, visit_date="2020-01-01").emg is None


def test_import_c3d_from_a_manifest_equals_cli(tmp_path):
    k, st = tmp_path / "k.csv", tmp_path / "st.csv"
    cli("import-c3d", "--manifest", MANIFEST, "--out", k, "--spatiotemporal-out", st)
    for got in (pygaitkit.import_c3d(MANIFEST), pygaitkit.import_c3d(manifest=MANIFEST)):
        assert_frame_is_csv(got.kinematics, k)
        assert_frame_is_csv(got.spatiotemporal, st)
        assert set(got.kinematics["patient_id"]) == {"C1", "C2", "C3"}


def test_import_c3d_lists_unreadable_files_unless_strict():
    empty = C3D_DIR / "Empty.c3d"
    got = pygaitkit.import_c3d([FLATFOOT, empty], visit_date="2020-01-01", strict=False)
    assert got.rejected["file"].to_list() == [str(empty)]
    assert got.kinematics.height > 0
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.import_c3d([FLATFOOT, empty], visit_date="2020-01-01")
    assert e.value.file == str(empty)


def test_merge_emg_equals_cli_legs_merge(tmp_path):
    legs, emg = GOLDEN_INPUTS / "legs_emg.csv", GOLDEN_INPUTS / "emg.csv"
    out = tmp_path / "merged.csv"
    account = cli_json("legs", "merge", "--legs", legs, "--emg", emg, "--out", out)
    got = pygaitkit.merge_emg(legs, emg)
    assert got.to_csv() == out.read_bytes()
    assert got.to_dict() == account
    assert_frame_is_csv(got.legs, out)
    assert got.account.height == len(account)
    assert got.account["status"].to_list() == [a["status"] for a in account]
    # the merge set something (the test could fail)
    assert any(a["status"] in ("set", "changed") for a in account)


def test_c3d_errors_are_input_errors(tmp_path):
    for name in ("Empty.c3d", "badParameterOffset.c3d"):
        path = C3D_DIR / name
        with pytest.raises(pygaitkit.InputError) as e:
            pygaitkit.C3d(path)
        assert e.value.file == str(path)
        # the CLI says the same (c3d-info lists it as the file's error)
        listed = json.loads(cli("c3d-info", path, "--format", "json", check=False).stdout)
        assert str(e.value) == listed[0]["error"]
    with pytest.raises(pygaitkit.StudyError, match=r"visit_date='May 1st'"):
        pygaitkit.import_c3d(FLATFOOT, visit_date="May 1st")
    assert pygaitkit.StudyError("x").__class__.__mro__[1] is pygaitkit.GaitkitError
    with pytest.raises(pygaitkit.StudyError, match=r"emg_gastrocnemius="):
        pygaitkit.import_c3d(FLATFOOT, visit_date="2020-01-01", emg_gastrocnemius="X=R_GL")
    # a manifest cell that is not a date names file, row and column
    bad = tmp_path / "manifest.csv"
    bad.write_text(f"file,visit_date\n{FLATFOOT},2020-01-01\n{FF3},soon\n")
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.import_c3d(bad)
    assert (e.value.file, e.value.row, e.value.column, e.value.value) == (
        str(bad), 3, "visit_date", "soon",
    )
    # a legs table without its key column
    legs = tmp_path / "legs.csv"
    legs.write_text("patient_id,visit_date\nA,2020-01-01\n")
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.merge_emg(legs, GOLDEN_INPUTS / "emg.csv")
    assert (e.value.file, e.value.row, e.value.column) == (str(legs), 1, "side")


def test_import_c3d_keeps_text_as_text(tmp_path):
    # Text cells that look like numbers (`00123`, `NaN`, `1e5`) or formulas stay the
    # text they are in every table, typed by column name (numbers Float64, frames
    # Int64, mg_terminal_swing Boolean), equal cell for cell to the CLI's files (whose
    # spreadsheet protection, a leading `'`, is undone).
    trial = tmp_path / "1e5.c3d"
    trial.symlink_to(FLATFOOT)
    for patient, condition in [("00123", "NaN"), ("=HYPERLINK(1)", "-1x"), ("007", "1.50")]:
        got = pygaitkit.import_c3d(trial, patient=patient, visit_date="2020-01-01",
                                   condition=condition, emg_gastrocnemius="R=R_GL,L=L_GL")
        for name, frame in [("kinematics", got.kinematics), ("spatiotemporal", got.spatiotemporal),
                            ("emg", got.emg)]:
            assert frame.schema["patient_id"] == pl.Utf8, name
            assert frame.schema["condition"] == pl.Utf8, name
            assert set(frame["patient_id"]) == {patient}, (name, set(frame["patient_id"]))
            assert set(frame["condition"]) == {condition}, name
        assert got.kinematics["trial"][0] == "1e5_L1"
        assert got.kinematics.schema["cycle_pct"] == pl.Float64
        assert got.spatiotemporal.schema["start_frame"] == pl.Int64
        assert got.spatiotemporal["file"][0] == str(trial)
        assert got.emg.schema["mg_terminal_swing"] == pl.Boolean
        k, st, emg = tmp_path / "k.csv", tmp_path / "st.csv", tmp_path / "emg.csv"
        cli("import-c3d", trial, f"--patient={patient}", "--visit-date", "2020-01-01",
            f"--condition={condition}", "--emg-gastrocnemius", "R=R_GL,L=L_GL", "--emg-out", emg,
            "--spatiotemporal-out", st, "--out", k)
        if patient.startswith("="):
            assert k.read_text().splitlines()[1].startswith("'=HYPERLINK(1),")
            # the CLI's cells read back as written
            import csv as _csv

            for path, frame in [(k, got.kinematics), (st, got.spatiotemporal), (emg, got.emg)]:
                rows = list(_csv.reader(open(path, newline="")))
                assert [r[0].lstrip("'") for r in rows[1:]] == frame["patient_id"].to_list()
        else:
            assert_frame_is_csv(got.kinematics, k)
            assert_frame_is_csv(got.spatiotemporal, st)
            assert_frame_is_csv(got.emg, emg)

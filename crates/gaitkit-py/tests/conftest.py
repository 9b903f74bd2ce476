"""Shared helpers: the workspace's files and the CLI binary the tests compare with.

Every expected value in these tests comes from the `gaitkit` CLI run on the same
inputs (its `--format json`, `--csv-dir` or `--out` files): the package must give
the CLI's numbers, exactly.
"""

import csv
import json
import math
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
GAITKIT = Path(os.environ.get("GAITKIT_BIN", TARGET / "release" / "gaitkit"))
LEGS = ROOT / "data" / "sample" / "legs.csv"
KINEMATICS = ROOT / "data" / "sample" / "kinematics.csv"
PAIRED_STUDY = ROOT / "data" / "studies" / "orthosis-paired.toml"
# The repository's own copies of the Vicon test captures.
C3D_DIR = ROOT / "tests" / "data" / "c3d"
SAMPLE = ["--legs", str(LEGS), "--kinematics", str(KINEMATICS)]


def cli(*args, check=True):
    """Runs the CLI; returns the finished process."""
    assert GAITKIT.is_file(), f"build the CLI first: cargo build --release -p gaitkit ({GAITKIT})"
    p = subprocess.run([str(GAITKIT), *map(str, args)], capture_output=True, text=True, cwd=ROOT)
    if check:
        assert p.returncode == 0, p.stderr
    return p


def cli_json(*args):
    return json.loads(cli(*args, "--format", "json").stdout)


def cli_csv_dir(tmp_path, *args):
    out = tmp_path / "csv"
    cli(*args, "--format", "csv", "--csv-dir", out)
    return out


def assert_frame_is_csv(frame, path):
    """A report table as a DataFrame holds the CLI's CSV: the same header, text cells
    equal, numbers equal to the CSV's full-precision text (empty = null)."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    assert frame.columns == rows[0], path
    assert frame.height == len(rows) - 1, path
    for i, (ours, theirs) in enumerate(zip(frame.iter_rows(), rows[1:])):
        for col, a, b in zip(rows[0], ours, theirs):
            where = f"{path.name} row {i + 2} column {col!r}"
            if a is None:
                assert b == "", where
            elif isinstance(a, str):
                assert a == b, where
            elif isinstance(a, bool):
                assert ("true" if a else "false") == b, where
            elif isinstance(a, float) and math.isnan(a):
                assert b.lower() == "nan", where
            else:
                assert a == float(b), where


@pytest.fixture(scope="session")
def analyze_json():
    return cli_json("analyze", *SAMPLE)

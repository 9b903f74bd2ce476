"""The objects' own behaviour: a cohort is read once and holds its data; the study
object; the GIL released and Ctrl-C stopping long calls.

Expected values: the package's own results on the shipped sample (data/sample),
compared with each other (read once = the same results after the files are gone), and
the CLI's JSON where a number is compared."""

import _thread
import shutil
import signal
import threading
import time

import numpy as np
import pytest

import pygaitkit
from conftest import KINEMATICS, LEGS, PAIRED_STUDY, ROOT, SAMPLE, cli_json


def test_a_cohort_holds_its_data_once_read(tmp_path):
    legs, kin = tmp_path / "legs.csv", tmp_path / "kinematics.csv"
    shutil.copy(LEGS, legs)
    shutil.copy(KINEMATICS, kin)
    c = pygaitkit.Cohort(legs, kin)
    before = c.analyze().to_dict()
    legs.unlink()
    kin.unlink()
    # nothing is read again: every analysis runs on what was read
    assert c.analyze().to_dict() == before
    assert c.params().height == c.to_dict()["groups"]["hemiplegia"]["legs"] + c.to_dict()["groups"]["diplegia"]["legs"]
    assert c.curves(variables=["knee_flexion"]).variables["knee_flexion"].mean_a.shape == (101,)
    assert c.summary().to_dict()["rows"]


def test_study_objects():
    s = pygaitkit.Study.brunner2008()
    assert s.name == "brunner2008" and s.path is None
    assert s.groups == ["hemiplegia", "diplegia"]
    assert "stance" in s.windows
    assert s.criteria["botox"]["months"] == 6
    p = pygaitkit.Study.load(PAIRED_STUDY)
    assert p.path == PAIRED_STUDY and p.conditions
    assert "brunner2008" in repr(s)
    # a study as an object and as its path give one cohort
    a = pygaitkit.Cohort(study=p).to_dict()
    assert a == pygaitkit.Cohort(study=PAIRED_STUDY).to_dict()
    with pytest.raises(pygaitkit.StudyError):
        pygaitkit.Study.load(ROOT / "Cargo.toml")


def test_the_cohort_s_study_has_the_criteria_given():
    c = pygaitkit.Cohort(LEGS, KINEMATICS, botox={"months": 3})
    assert c.study.criteria["botox"]["months"] == 3
    assert pygaitkit.Study.brunner2008().criteria["botox"]["months"] == 6


def test_kinematics_as_a_list_of_files_and_patterns(tmp_path):
    text = KINEMATICS.read_text().splitlines(keepends=True)
    header, rows = text[0], text[1:]
    # split the file at a trial boundary (rows of one trial stay together)
    key = lambda line: line.split(",")[:4]  # noqa: E731  (patient, side, visit, trial)
    cut = len(rows) // 2
    while key(rows[cut]) == key(rows[cut - 1]):
        cut += 1
    (tmp_path / "k1.csv").write_text(header + "".join(rows[:cut]))
    (tmp_path / "k2.csv").write_text(header + "".join(rows[cut:]))
    whole = pygaitkit.Cohort(LEGS, KINEMATICS).analyze().to_dict()
    assert pygaitkit.Cohort(LEGS, [tmp_path / "k1.csv", tmp_path / "k2.csv"]).analyze().to_dict() == whole
    assert pygaitkit.Cohort(LEGS, str(tmp_path / "k*.csv")).analyze().to_dict() == whole


# ------------------------------------------------------------- GIL and Ctrl-C


def test_long_calls_release_the_gil():
    c = pygaitkit.Cohort(LEGS, KINEMATICS)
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
    # a call of about a second: 100,000 permutations of the curves' SPM (the most a
    # study may ask, docs/safety.md)
    c.curves(method="spm-perm", permutations=100_000)
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if start <= x <= end]
    # the second thread kept running throughout: many ticks, no long gap
    assert end - start > 0.5
    assert len(during) > 20
    gaps = np.diff([start, *during, end])
    assert gaps.max() < 0.25 * (end - start)


def test_ctrl_c_stops_a_long_call():
    c = pygaitkit.Cohort(LEGS, KINEMATICS)
    # a call of about a second: 100,000 permutations of the curves' SPM (the most a
    # study may ask, docs/safety.md)
    full = time.perf_counter()
    c.curves(method="spm-perm", permutations=100_000)
    full = time.perf_counter() - full
    # Python's own Ctrl-C handler, whatever the process was started with (a shell
    # starts a background job with SIGINT ignored, and then Python installs none).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        start = time.perf_counter()
        timer = threading.Timer(0.1, _thread.interrupt_main)
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            c.curves(method="spm-perm", permutations=100_000)
        elapsed = time.perf_counter() - start
        timer.join()
    finally:
        signal.signal(signal.SIGINT, previous)
    # stopped within the 50 ms the call looks for Ctrl-C, not at the end of the sweep
    assert elapsed < 0.1 + 0.5 < full, (elapsed, full)
    # and the cohort is still whole
    assert c.summary().to_dict() == cli_json("summary", *SAMPLE)

"""`pygaitkit.Model` against the CLI: `simulate` is `gaitkit simulate`'s runs as a
typed DataFrame, `simulation` its JSON, `sensitivity` `gaitkit sensitivity --format
json` (the text byte for byte); bad parameters raise typed errors naming them; the
runs release the GIL and stop on Ctrl-C.

Where each expected value comes from: the `gaitkit` binary of the same workspace
(conftest.GAITKIT), run with the same settings, compared exactly (the same library
computes both; JSON floats round-trip)."""

import _thread
import json
import pickle
import signal
import threading
import time

import numpy as np
import polars as pl
import pytest

import pygaitkit
from conftest import ROOT, cli, cli_json


def test_simulation_equals_cli_json():
    m = pygaitkit.Model(contact_stiffness_n_per_m=2e5)
    got = m.simulation("equinus", "soleus", posture="standing")
    want = cli_json(
        "simulate", "--muscle", "soleus", "--posture", "standing",
        "--set", "contact_stiffness_n_per_m=2e5",
    )
    assert got == want
    # and the override changed something (the test could fail)
    assert got != pygaitkit.Model().simulation("equinus", "soleus", posture="standing")


def test_simulate_is_one_typed_row_per_run():
    sim = pygaitkit.Model().simulation()
    runs = pygaitkit.Model().simulate()
    assert isinstance(runs, pl.DataFrame)
    assert runs.height == len(sim["runs"]) == 24
    assert runs.schema["posture"] == pl.Utf8 and runs.schema["muscle"] == pl.Utf8
    assert runs.schema["recoiled"] == pl.Boolean
    assert runs.schema["steps"] == pl.Int64
    assert runs.schema["pelvic_retraction_change_deg"] == pl.Float64
    for row, r in zip(runs.iter_rows(named=True), sim["runs"]):
        assert (row["posture"], row["muscle"], row["side"]) == (r["posture"], r["muscle"], r["side"])
        assert row["recoiled"] == r["recoiled"] and row["stop_reason"] == r["stop_reason"]
        assert row["recoil_time_s"] == r["recoil_time_s"]
        for angle, change in r["changes_deg"].items():
            assert row[f"{angle}_change_deg"] == change
            assert row[f"{angle}_start_deg"] == r["start_deg"][angle]
            assert row[f"{angle}_end_deg"] == r["end_deg"][angle]
        assert row["steps"] == r["stats"]["steps"]
    assert len(sim["claims"]) == 4
    left = pygaitkit.Model().simulate("perry", "gastrocnemius", posture="all", side="L")
    assert set(left["side"]) == {"L"} and set(left["posture_set"]) == {"perry"}


def test_stick_figures_equal_cli_plot_sticks(tmp_path):
    figs = pygaitkit.Model().sticks()
    cli("plot", "sticks", "--out", tmp_path)
    files = sorted(p.name for p in tmp_path.glob("*.svg"))
    assert files == sorted(f"{name}.svg" for name in figs) and len(files) == 3
    for name, fig in figs.items():
        assert fig._repr_svg_() == (tmp_path / f"{name}.svg").read_text(encoding="utf-8")
    perry = pygaitkit.Model().sticks("perry", side="L")
    assert perry["sticks-soleus"].svg != figs["sticks-soleus"].svg


def test_parameters_in_force_and_pickling():
    m = pygaitkit.Model(muscle_stiffness_n_per_m=12000, knee_stop=False)
    p = m.parameters
    assert p["muscle_stiffness_n_per_m"] == 12000.0 and p["knee_stop"] == "off"
    assert pygaitkit.Model(knee_stop="off").parameters == pygaitkit.Model(knee_stop=False).parameters
    assert pygaitkit.Model().parameters["knee_stop"] == "on"
    assert pygaitkit.Model().parameters["muscle_stiffness_n_per_m"] != 12000.0
    assert m.overrides == {"muscle_stiffness_n_per_m": 12000, "knee_stop": False}
    back = pickle.loads(pickle.dumps(m))
    assert back.parameters == p and repr(back) == repr(m)
    assert repr(m) == "Model(muscle_stiffness_n_per_m=12000, knee_stop=False)"


def test_bad_parameters_name_the_keyword():
    with pytest.raises(TypeError, match=r"Model\(\) got an unexpected keyword argument 'nope'"):
        pygaitkit.Model(nope=1)
    with pytest.raises(pygaitkit.ModelError, match=r"contact_stiffness_n_per_m=abc.*not a number"):
        pygaitkit.Model(contact_stiffness_n_per_m="abc")
    m = pygaitkit.Model()
    with pytest.raises(pygaitkit.ModelError, match=r"posture_set='no_such_set'"):
        m.simulate("no_such_set")
    with pytest.raises(pygaitkit.ModelError, match=r"muscle='biceps'"):
        m.simulate(muscle="biceps")
    with pytest.raises(pygaitkit.ModelError, match=r"posture='lying'"):
        m.simulate(posture="lying")
    with pytest.raises(pygaitkit.StudyError, match=r"design='halton'"):
        m.sensitivity(2, design="halton")
    with pytest.raises(pygaitkit.ModelError, match=r"samples=0"):
        m.sensitivity(0)
    with pytest.raises(pygaitkit.InputError) as e:
        m.sensitivity(2, ranges="/nonexistent/ranges.toml")
    assert e.value.file == "/nonexistent/ranges.toml"
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.Model(postures="/nonexistent/postures.toml")
    assert e.value.file == "/nonexistent/postures.toml"


def test_sensitivity_equals_cli_json_byte_for_byte():
    text = pygaitkit.Model(contact_stiffness_n_per_m=2e5).sensitivity_json(3, seed=7)
    want = cli(
        "sensitivity", "--samples", "3", "--seed", "7", "--set", "contact_stiffness_n_per_m=2e5",
        "--format", "json",
    ).stdout
    assert text == want
    d = json.loads(text)
    assert d["samples"] == 3 and d["seed"] == 7
    assert pygaitkit.Model(contact_stiffness_n_per_m=2e5).sensitivity(3, seed=7) == d


def test_sensitivity_figure_is_the_reports(tmp_path):
    # Two factors of the shipped ranges file: six samples give their partial rank
    # correlations (45 factors would need dozens).
    blocks = (ROOT / "data" / "sensitivity.toml").read_text().split("[[parameter]]")
    ranges = tmp_path / "ranges.toml"
    ranges.write_text("[[parameter]]".join(blocks[:3]))
    text = pygaitkit.Model().sensitivity_json(6, ranges=ranges, posture_set="equinus")
    assert text == cli(
        "sensitivity", "--samples", "6", "--ranges", ranges, "--posture-set", "equinus",
        "--format", "json",
    ).stdout
    path = tmp_path / "sens.json"
    path.write_text(text)
    fig = pygaitkit.sensitivity_figure(text)
    assert fig is not None and fig._repr_svg_().startswith("<svg")
    assert pygaitkit.sensitivity_figure(json.loads(text)).svg == fig.svg
    # the report page with this sensitivity file draws the same figure inline
    out = tmp_path / "report.html"
    cli("report", "--sensitivity", path, "--out", out)
    assert fig.svg.strip() in out.read_text(encoding="utf-8")
    with pytest.raises(pygaitkit.ModelError, match="not a `gaitkit sensitivity"):
        pygaitkit.sensitivity_figure("{}")


def test_sensitivity_in_slices_equals_the_whole_run():
    # threads=1: slices of 8 samples, so 10 samples run as two slices merged by the
    # library; the CLI runs them whole.
    text = pygaitkit.Model().sensitivity_json(10, posture_set="equinus", threads=1)
    want = cli("sensitivity", "--samples", "10", "--posture-set", "equinus", "--format", "json").stdout
    assert text == want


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
    pygaitkit.Model().simulate()
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if start <= x <= end]
    # the second thread kept running throughout: many ticks, no long gap
    assert end - start > 0.5
    assert len(during) > 20
    gaps = np.diff([start, *during, end])
    assert gaps.max() < 0.25 * (end - start)


def _interrupted(after_s, call):
    """Runs `call` with Ctrl-C sent after `after_s`: (the KeyboardInterrupt's info,
    seconds until it was raised)."""
    # Python's own Ctrl-C handler, whatever the process was started with: a shell
    # starts a background job with SIGINT ignored, and then `interrupt_main` does nothing.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        start = time.perf_counter()
        timer = threading.Timer(after_s, _thread.interrupt_main)
        timer.start()
        with pytest.raises(KeyboardInterrupt) as stopped:
            call()
        elapsed = time.perf_counter() - start
        timer.join()
    finally:
        signal.signal(signal.SIGINT, previous)
    return stopped, elapsed


def test_ctrl_c_stops_simulate():
    stopped, elapsed = _interrupted(0.3, lambda: pygaitkit.Model().simulate())
    # Stopped inside the simulation (between two of its runs, tens of ms each).
    assert stopped.traceback[-1].name == "simulate", stopped.traceback
    assert elapsed < 1.5


def test_ctrl_c_stops_sensitivity_between_slices():
    # 64 samples on one thread are 8 slices of 8 samples: the interrupt comes at the
    # end of the first slice, long before the last.
    whole = time.perf_counter()
    pygaitkit.Model().sensitivity_json(8, threads=1)
    one_slice = time.perf_counter() - whole
    stopped, elapsed = _interrupted(0.3, lambda: pygaitkit.Model().sensitivity(64, threads=1))
    assert stopped.traceback[-1].name == "sensitivity_json", stopped.traceback
    assert elapsed < 2.5 * one_slice, (elapsed, one_slice)

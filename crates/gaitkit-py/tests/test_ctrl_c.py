"""Every long call stops within half a second of Ctrl-C.

Each test starts a call that runs for well over a second, sends the process SIGINT
(what Ctrl-C sends) from a timer thread after 1 s, and measures the time from the
signal to the KeyboardInterrupt reaching the caller: at most 0.5 s. The figures are
printed (``pytest -s``) and collected in ``$PYGAITKIT_CTRL_C_JSON`` when set.
"""

import json
import os
import shutil
import signal
import threading
import time
from pathlib import Path

import pytest

import pygaitkit
from conftest import C3D_DIR, KINEMATICS, LEGS

AFTER_S = 1.0
LIMIT_S = 0.5
FIGURES = {}


def _stop_after(call, after_s=AFTER_S):
    """Runs `call`, SIGINT sent after `after_s`: seconds from the signal to the
    KeyboardInterrupt (the call must still be running when the signal comes)."""
    # Python's own Ctrl-C handler, whatever the process was started with (a shell
    # starts a background job with SIGINT ignored).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    sent = []

    def fire():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(after_s, fire)
    try:
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            call()
            # (ended before the signal: the wait below lets it come, and the test fails)
            time.sleep(after_s + 1)
        raised = time.perf_counter()
    finally:
        timer.cancel()
        timer.join()
        signal.signal(signal.SIGINT, previous)
    assert sent, "the call ended before the signal"
    return raised - sent[0]


def _record(name, seconds):
    FIGURES[name] = round(seconds, 3)
    print(f"\nCtrl-C → KeyboardInterrupt, {name}: {seconds * 1000:.0f} ms")
    out = os.environ.get("PYGAITKIT_CTRL_C_JSON")
    if out:
        Path(out).write_text(json.dumps(FIGURES, indent=1) + "\n")
    assert seconds < LIMIT_S, (name, seconds)


@pytest.fixture(scope="module")
def cohort():
    return pygaitkit.Cohort(str(LEGS), str(KINEMATICS))


def test_simulate_one_long_run():
    # One run with steps of at most 1 µs (the bound of max_step_s): ~2 million steps,
    # many seconds, so the stop must come from inside the run (the integrator's poll
    # every 64 steps), not between runs.
    model = pygaitkit.Model(max_step_s=1e-6)
    _record("simulate, one run (max_step_s=1e-6)",
            _stop_after(lambda: model.simulate("equinus", "soleus", posture="mid_stance")))


def test_simulate_default():
    _record("simulate", _stop_after(lambda: [pygaitkit.Model().simulate() for _ in range(50)]))


def test_sensitivity():
    _record("sensitivity(64)", _stop_after(lambda: pygaitkit.Model().sensitivity(64)))


def test_sensitivity_one_slice():
    # 8 samples on one thread: a single slice, run through the library's own run.
    _record("sensitivity(8, threads=1)",
            _stop_after(lambda: pygaitkit.Model().sensitivity_json(8, threads=1)))


def test_analyze_with_permutations(cohort):
    _record("analyze(permutations=10_000_000)",
            _stop_after(lambda: cohort.analyze(permutations=10_000_000, spearman_p="exact")))


def test_curves_permutations(cohort):
    variables = ["hip_flexion", "knee_flexion", "ankle_plantarflexion", "hip_internal_rotation",
                 "pelvic_retraction", "foot_progression"]
    _record("curves(spm-perm, 100,000 permutations, 6 variables)",
            _stop_after(lambda: [cohort.curves(method="spm-perm", permutations=100_000,
                                               variables=variables) for _ in range(20)]))


def test_import_c3d_batch(tmp_path):
    # 400 hard links (other files to the batch: each is imported once) to copies of
    # two Vicon captures: the import reads them one after the other.
    copies = []
    for f in ("PiG_Motion-FlatFoot-Full.c3d", "PiG_Motion3_FF.c3d"):
        copies.append(tmp_path / f"src-{f}")
        shutil.copy(C3D_DIR / f, copies[-1])
    batch = tmp_path / "batch"
    batch.mkdir()
    for i in range(400):
        os.link(copies[i % 2], batch / f"t{i:03d}.c3d")
    _record("import_c3d (400 files)",
            _stop_after(lambda: pygaitkit.import_c3d(batch, visit_date="2020-01-01",
                                                     strict=False)))


def test_import_c3d_folder_walk(tmp_path):
    # A tree of 60 × 60 × 30 folders holding no C3D: the walk alone lasts seconds.
    root = tmp_path / "tree"
    for a in range(60):
        for b in range(60):
            for c in range(30):
                os.makedirs(root / f"a{a}" / f"b{b}" / f"c{c}", exist_ok=True)
    t = time.perf_counter()
    with pytest.raises(pygaitkit.GaitkitError):
        pygaitkit.import_c3d(root, visit_date="2020-01-01")
    whole = time.perf_counter() - t
    print(f"\nthe walk of {60 * 60 * 30} folders: {whole:.2f} s")
    after = min(AFTER_S, whole / 3)
    _record(f"import_c3d folder walk ({60 * 60 * 30} folders, signal after {after:.2f} s)",
            _stop_after(lambda: pygaitkit.import_c3d(root, visit_date="2020-01-01"), after))

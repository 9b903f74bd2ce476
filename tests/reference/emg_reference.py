#!/usr/bin/env python3
"""Reference values for gait-c3d's EMG pipeline, from scipy.signal.

1. Butterworth designs: scipy.signal.butter(N, Wn, btype, fs=fs) coefficients (b, a) for
   the designs in DESIGNS, and scipy.signal.filtfilt(b, a, x) (defaults: padtype='odd',
   padlen=None, i.e. 3*max(len(a), len(b)) samples) of a fixed test signal.
2. The linear envelope of every EMG channel of PiG_Motion-FlatFoot-Full.c3d (read with
   ezc3d, scaled by ANALOG:SCALE/GEN_SCALE/OFFSET as ezc3d does), rate 1000 Hz:
   700 Hz is above Nyquist (500 Hz), so the band-pass becomes butter(2, 10, 'highpass');
   then abs(); then butter(2, 6, 'lowpass'); each applied with filtfilt.
3. For R_GL and L_GL, each gait cycle's envelope normalised to 0..100 % (numpy.interp at
   analog samples start*r + (end-start)*r*p/100, r = analog samples per point frame) and
   the terminal-swing figures of docs/c3d.md: quietest 11-sample window (lowest mean),
   threshold = its mean + 3*SD (ddof=1), terminal-swing mean over 87..100 %.
   Cycles come from tests/reference/c3d/PiG_Motion-FlatFoot-Full.json (run
   c3d_reference.py first).

Output: tests/reference/emg/filters.json and tests/reference/emg/flatfoot_envelopes.json.
Run from the workspace root:  python3 tests/reference/emg_reference.py
"""
import json
import pathlib

import ezc3d
import numpy as np
import scipy
from scipy import signal

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "c3d"
OUT = ROOT / "tests" / "reference" / "emg"

DESIGNS = [
    # (order, band, edges Hz, fs Hz)
    (2, "lowpass", [6.0], 1000.0),
    (2, "highpass", [10.0], 1000.0),
    (2, "bandpass", [10.0, 700.0], 2000.0),
    (4, "lowpass", [6.0], 1000.0),
    (3, "highpass", [20.0], 1200.0),
    (3, "bandpass", [20.0, 450.0], 1000.0),
    (1, "lowpass", [50.0], 1000.0),
]


def test_signal(n=600, fs=1000.0):
    t = np.arange(n) / fs
    return np.sin(2 * np.pi * 3 * t) + 0.5 * np.sin(2 * np.pi * 80 * t) + 0.2 * np.cos(2 * np.pi * 300 * t) + 0.3 * t + 0.1


def filters():
    x = test_signal()
    out = []
    for order, band, edges, fs in DESIGNS:
        wn = edges[0] if len(edges) == 1 else edges
        b, a = signal.butter(order, wn, btype=band, fs=fs)
        out.append({
            "order": order, "band": band, "edges_hz": edges, "fs_hz": fs,
            "b": b.tolist(), "a": a.tolist(),
            "lfilter_zi": signal.lfilter_zi(b, a).tolist(),
            "filtfilt": signal.filtfilt(b, a, x).tolist(),
        })
    return {"scipy": scipy.__version__, "signal": x.tolist(), "designs": out}


def envelope(x, fs):
    nyq = fs / 2
    if 700.0 < nyq:
        b, a = signal.butter(2, [10.0, 700.0], btype="bandpass", fs=fs)
    else:
        b, a = signal.butter(2, 10.0, btype="highpass", fs=fs)
    y = np.abs(signal.filtfilt(b, a, x))
    b, a = signal.butter(2, 6.0, btype="lowpass", fs=fs)
    return signal.filtfilt(b, a, y)


def terminal_swing(env):
    means = [env[s:s + 11].mean() for s in range(len(env) - 11 + 1)]
    s = int(np.argmin(means))
    w = env[s:s + 11]
    thr = w.mean() + 3 * w.std(ddof=1)
    ts = env[87:].mean()
    return {"baseline_start_pct": s, "baseline_mean": float(w.mean()), "baseline_sd": float(w.std(ddof=1)),
            "threshold": float(thr), "terminal_swing_mean": float(ts), "active": bool(ts > thr)}


def flatfoot():
    name = "PiG_Motion-FlatFoot-Full.c3d"
    c3d = ezc3d.c3d(str(DATA / name))
    p = c3d["parameters"]
    fs = float(p["ANALOG"]["RATE"]["value"][0])
    r = int(round(fs / c3d["header"]["points"]["frame_rate"]))
    labels = [s.strip() for s in p["ANALOG"]["LABELS"]["value"]]
    analogs = c3d["data"]["analogs"][0]
    emg = ["R_RF", "R_ST", "R_TA", "R_GL", "R_PE", "L_RF", "L_ST", "L_TA", "L_GL", "L_PE"]
    envs = {ch: envelope(analogs[labels.index(ch)], fs) for ch in emg}
    ref = json.loads((ROOT / "tests" / "reference" / "c3d" / "PiG_Motion-FlatFoot-Full.json").read_text())
    cycles = {}
    for side, ch in (("R", "R_GL"), ("L", "L_GL")):
        cycles[ch] = []
        for c in ref["sides"][side]["cycles"]:
            a, b = c["start"] * r, c["end"] * r
            x = a + (b - a) * np.arange(101) / 100.0
            e = np.interp(x, np.arange(a, b + 1, dtype=float), envs[ch][a:b + 1])
            cycles[ch].append({"start": c["start"], "end": c["end"], "envelope": e.tolist(), **terminal_swing(e)})
    return {
        "scipy": scipy.__version__, "file": name, "rate_hz": fs, "analog_per_frame": r,
        "envelopes": {ch: v.tolist() for ch, v in envs.items()},
        "cycles": cycles,
    }


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "filters.json").write_text(json.dumps(filters()) + "\n")
    (OUT / "flatfoot_envelopes.json").write_text(json.dumps(flatfoot()) + "\n")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Reference values for gait-c3d's reader, from an independent reader (ezc3d 1.7.2).

For every file of tests/data/c3d-corpus/ (and the walking trials of
tests/data/c3d/) this script opens the file with ezc3d and stores in
tests/reference/c3d_corpus/<file name>.json what the Rust test
(crates/gait-c3d/tests/corpus.rs) compares, not the data wholesale:

- "header": point count, analog samples per frame, first/last frame (1-based, as the
  file stores them: ezc3d's 0-based values + 1), point rate, analog rate;
- "parameters": every group and parameter ezc3d holds after reading, with its type
  (-1 char, 1 byte, 2 int, 4 float) and value (strings trailing blanks removed);
- "points": labels (POINT:USED of them, file order), frames, and per point: the
  number of missing samples (ezc3d: NaN where the residual is negative), the sums of
  x, y, z and of |x|+|y|+|z| over the samples present, and every coordinate at
  up to five chosen frames (first, quarter, middle, three quarters, last);
- "analogs": labels, samples per channel, per channel the sum and the sum of absolute
  values over all samples (after ezc3d's (raw - |OFFSET|)*SCALE*GEN_SCALE) and the
  values at up to five chosen samples;
- files ezc3d refuses: {"refused": <its message>}.

Where ezc3d reads fewer points or analog channels than the header's layout holds (it
takes POINT:USED / ANALOG:USED as 0 when a file lacks them, and then decodes the analog
samples as point data), the file length is checked to equal the header's layout exactly
(data start + frames x (points x 4 + analog measurements) words, up to the
padding of the last 512-byte block) and "points" and
"analogs" are instead computed by a plain numpy decoding of that layout ("layout": the
reason); the parameters are still ezc3d's.

Run from the workspace root:  python3 tests/reference/c3d_corpus_reference.py
"""
import json
import math
import pathlib
import sys

import ezc3d
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
CORPUS = ROOT / "tests" / "data" / "c3d-corpus"
LOCAL = ROOT / "tests" / "data" / "c3d"
OUT = ROOT / "tests" / "reference" / "c3d_corpus"


def num(x):
    x = float(x)
    if math.isnan(x):
        return None
    return x


def chosen(n):
    if n == 0:
        return []
    return sorted({0, n // 4, n // 2, (3 * n) // 4, n - 1})


def param_value(p):
    t = int(p["type"])
    v = p["value"]
    if t == -1:
        return [str(s) for s in v]
    arr = np.asarray(v).ravel(order="F")
    if t in (1, 2):
        return [int(x) for x in arr]
    return [num(x) for x in arr]


def layout_decode(path, c):
    """Points and analogs decoded with numpy from the header's layout (Intel floats)."""
    b = path.read_bytes()
    pblock = b[0]
    proc = b[(pblock - 1) * 512 + 3]
    w = lambda i: int(np.frombuffer(b, "<u2", 1, 2 * (i - 1))[0])
    fl = lambda i: float(np.frombuffer(b, "<f4", 1, 2 * (i - 1))[0])
    points, analog, first, last, scale, data, rate = w(2), w(3), w(4), w(5), fl(7), w(9), fl(11)
    frames = last - first + 1
    if proc != 84 or scale >= 0:
        return None
    words = frames * (points * 4 + analog)
    need = (data - 1) * 512 + 4 * words
    if not 0 <= len(b) - need < 512:  # the layout fills the file (up to the last block)
        return None
    a = np.frombuffer(b, "<f4", words, (data - 1) * 512).reshape(frames, points * 4 + analog)
    pts = a[:, : points * 4].reshape(frames, points, 4).astype(np.float64)
    xyz = np.transpose(pts[:, :, :3], (2, 1, 0)).copy()  # 3 x points x frames
    missing = np.transpose(pts[:, :, 3] < 0) | np.transpose(np.signbit(pts[:, :, 3]))
    for k in range(3):
        xyz[k][missing] = np.nan
    spf = max(w(10), 1)
    n_ch = analog // spf
    raw = a[:, points * 4:].reshape(frames * spf, n_ch).astype(np.float64)
    an = c["parameters"].get("ANALOG", {})
    sc = np.asarray(an.get("SCALE", {}).get("value", []), dtype=float).ravel()
    off = np.asarray(an.get("OFFSET", {}).get("value", []), dtype=float).ravel()
    gen = np.asarray(an.get("GEN_SCALE", {}).get("value", [1.0]), dtype=float).ravel()
    sc = np.concatenate([sc, np.ones(max(0, n_ch - len(sc)))])[:n_ch]
    off = np.concatenate([off, np.zeros(max(0, n_ch - len(off)))])[:n_ch]
    analogs = ((raw - np.abs(off)) * sc * (gen[0] if len(gen) else 1.0)).T  # channels x samples
    return xyz, analogs, rate, spf


def one_file(path):
    try:
        c = ezc3d.c3d(str(path))
    except Exception as e:  # ezc3d raises RuntimeError / OSError subclasses
        return {"file": path.name, "refused": str(e)}
    h = c["header"]
    out = {"file": path.name}
    out["header"] = {
        "points": int(h["points"]["size"]),
        "first_frame": int(h["points"]["first_frame"]) + 1,
        "last_frame": int(h["points"]["last_frame"]) + 1,
        "point_rate_hz": float(h["points"]["frame_rate"]),
        "analogs": int(h["analogs"]["size"]),
        "analog_rate_hz": float(h["analogs"]["frame_rate"]),
    }
    params = {}
    for g, group in c["parameters"].items():
        if g == "__METADATA__":
            continue
        pg = {}
        for name, p in group.items():
            if name == "__METADATA__":
                continue
            pg[name] = {"type": int(p["type"]), "value": param_value(p)}
        params[g] = pg
    out["parameters"] = params

    pts = c["data"]["points"]  # 4 x n x frames
    an = c["data"]["analogs"][0]  # channels x samples
    b = path.read_bytes()
    hp = int(np.frombuffer(b, "<u2", 1, 2)[0])
    ha = int(np.frombuffer(b, "<u2", 1, 4)[0])
    if pts.shape[1] != hp or (an.shape[0] == 0 and ha > 0):
        lay = layout_decode(path, c)
        if lay is not None:
            xyz, an, rate, spf = lay
            pts = np.concatenate([xyz, np.zeros((1,) + xyz.shape[1:])])
            out["layout"] = (
                f"ezc3d read {c['data']['points'].shape[1]} points and "
                f"{c['data']['analogs'].shape[1]} analog channels where the header holds {hp} "
                f"points and {ha} analog measurements per frame, and the file length is that "
                "layout (to the last 512-byte block): points and analogs decoded by numpy from the header"
            )
            out["header"]["points"] = hp
            out["header"]["point_rate_hz"] = rate
            out["header"]["analogs"] = an.shape[0]
            out["header"]["analog_rate_hz"] = rate * spf
    n_pts, frames = pts.shape[1], pts.shape[2]
    labels = list(c["parameters"]["POINT"]["LABELS"]["value"])
    if "layout" in out and not labels:
        labels = [None] * n_pts
    k = 2
    while f"LABELS{k}" in c["parameters"]["POINT"]:
        labels += list(c["parameters"]["POINT"][f"LABELS{k}"]["value"])
        k += 1
    frames_at = chosen(frames)
    points = []
    for i in range(n_pts):
        xyz = pts[:3, i, :]
        present = ~np.any(np.isnan(xyz), axis=0)
        v = xyz[:, present]
        points.append({
            "label": labels[i] if i < len(labels) else None,
            "missing": int((~present).sum()),
            "sum": [float(s) for s in v.sum(axis=1)],
            "sum_abs": float(np.abs(v).sum()),
            "at": [[num(xyz[0, f]), num(xyz[1, f]), num(xyz[2, f])] for f in frames_at],
        })
    out["points"] = {"count": n_pts, "frames": frames, "frames_at": frames_at, "points": points}

    n_ch, samples = an.shape[0], an.shape[1]
    alabels = list(c["parameters"]["ANALOG"]["LABELS"]["value"])
    k = 2
    while f"LABELS{k}" in c["parameters"]["ANALOG"]:
        alabels += list(c["parameters"]["ANALOG"][f"LABELS{k}"]["value"])
        k += 1
    samples_at = chosen(samples)
    channels = []
    for i in range(n_ch):
        x = an[i, :]
        channels.append({
            "label": alabels[i] if i < len(alabels) else None,
            "sum": float(np.nansum(x)),
            "sum_abs": float(np.nansum(np.abs(x))),
            "at": [num(x[s]) for s in samples_at],
        })
    out["analogs"] = {"count": n_ch, "samples": samples, "samples_at": samples_at,
                      "channels": channels}
    return out


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    files = sorted(p for p in CORPUS.iterdir() if p.suffix.lower() == ".c3d")
    files += sorted(p for p in LOCAL.iterdir() if p.suffix.lower() == ".c3d")
    index = []
    for path in files:
        r = one_file(path)
        r["generator"] = f"ezc3d {ezc3d.__version__}, numpy {np.__version__}"
        r["folder"] = "corpus" if path.parent == CORPUS else "tests/data/c3d"
        (OUT / (path.name + ".json")).write_text(json.dumps(r, separators=(",", ":"), allow_nan=False) + "\n")
        index.append({"file": path.name, "folder": r["folder"],
                      "ezc3d": "refuses" if "refused" in r else "reads"})
        print(path.name, "refused: " + r["refused"] if "refused" in r else "read", file=sys.stderr)
    (OUT / "index.json").write_text(json.dumps(index, indent=1) + "\n")


if __name__ == "__main__":
    main()

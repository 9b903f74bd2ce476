#!/usr/bin/env python3
"""Shrinks a C3D file into a small fuzz seed that is still a valid capture.

Keeps the header and the parameter section as they are and only the first N frames of the
data section (N = the frame just after the K-th gait event, so that the seed still holds
whole gait cycles), rewriting the header's last frame and POINT:FRAMES to match. Intel
files only (the seeds' writers). Usage: shrink_c3d.py IN OUT [K]
"""
import struct
import sys


def records(b, pstart):
    """(group id, name, value offset, type, dims) of every parameter record."""
    pos = pstart + 4
    groups = {}
    out = []
    while pos + 2 <= len(b):
        nl = struct.unpack_from("b", b, pos)[0]
        if nl == 0:
            break
        gid = struct.unpack_from("b", b, pos + 1)[0]
        n = abs(nl)
        name = b[pos + 2 : pos + 2 + n].decode("latin-1").strip().upper()
        off_pos = pos + 2 + n
        nxt = struct.unpack_from("<H", b, off_pos)[0]
        body = off_pos + 2
        if gid < 0:
            groups[-gid] = name
        else:
            kind = struct.unpack_from("b", b, body)[0]
            nd = b[body + 1]
            dims = list(b[body + 2 : body + 2 + nd])
            out.append((gid, name, body + 2 + nd, kind, dims))
        if nxt == 0:
            break
        pos = off_pos + nxt
    return {(groups.get(g, "?"), n): (o, k, d) for g, n, o, k, d in out}


def value(b, rec):
    o, k, d = rec
    count = 1
    for x in d:
        count *= x
    if k == 2:
        return list(struct.unpack_from(f"<{count}h", b, o))
    if k == 4:
        return list(struct.unpack_from(f"<{count}f", b, o))
    return None


def main():
    src, dst = sys.argv[1], sys.argv[2]
    keep_events = int(sys.argv[3]) if len(sys.argv) > 3 else 6
    b = bytearray(open(src, "rb").read())
    pstart = (b[0] - 1) * 512
    assert b[pstart + 3] == 84, "Intel files only"
    first, last = struct.unpack_from("<HH", b, 6)
    data_block = struct.unpack_from("<H", b, 16)[0]
    rate = struct.unpack_from("<f", b, 20)[0]
    recs = records(b, pstart)
    frames = last - first + 1
    data_start = (data_block - 1) * 512
    frame_bytes = (len(b) - data_start) // frames
    times = sorted(value(b, recs[("EVENT", "TIMES")])[1::2]) if ("EVENT", "TIMES") in recs else []
    if len(times) >= keep_events:
        n = int(round(times[keep_events - 1] * rate)) + 2 - first + 5
    else:
        n = 40
    n = max(1, min(frames, n))
    struct.pack_into("<H", b, 8, first + n - 1)
    if ("POINT", "FRAMES") in recs:
        o, k, _ = recs[("POINT", "FRAMES")]
        if k == 2:
            struct.pack_into("<H", b, o, n)
        elif k == 4:
            struct.pack_into("<f", b, o, float(n))
    out = bytes(b[: data_start + n * frame_bytes])
    open(dst, "wb").write(out)
    print(f"{src}: {frames} frames -> {n} ({len(out)} bytes)")


main()

"""The peer of `gaitkit analyze` on speed: Python polars' `read_csv` of the kinematics
alone (no analysis at all), timed in-process, several runs in one process.

Usage: python3 benches/read_polars.py DIR [--runs 5]
(DIR holds kinematics.csv, e.g. from `gaitkit synth --out DIR --seed 11 --scale 45`).
Prints each run's wall time, the median and the frame's shape.
"""
import argparse
import pathlib
import statistics
import time

import polars as pl


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir", type=pathlib.Path)
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    path = args.dir / "kinematics.csv"
    times = []
    for _ in range(args.runs):
        t0 = time.perf_counter()
        df = pl.read_csv(path)
        times.append(time.perf_counter() - t0)
    print("runs_s", " ".join(f"{t:.3f}" for t in times))
    print(f"median_s {statistics.median(times):.3f}  shape {df.shape}  threads {pl.thread_pool_size()}")


if __name__ == "__main__":
    main()

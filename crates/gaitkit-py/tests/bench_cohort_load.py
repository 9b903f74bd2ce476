"""The cost of Cohort(...) on the 10,080-leg synthetic cohort (docs/python.md): from
paths against from polars DataFrames (read beforehand; that read is timed apart).

    gaitkit synth --scale 45 --out DIR && python bench_cohort_load.py DIR
"""
import sys, time, resource
import polars as pl
import pygaitkit

d = sys.argv[1]
legs, kin = f"{d}/legs.csv", f"{d}/kinematics.csv"

def best(f, n=3):
    ts = []
    for _ in range(n):
        t = time.perf_counter(); r = f(); ts.append(time.perf_counter() - t)
        del r
    return min(ts), ts

t, ts = best(lambda: pygaitkit.Cohort(legs, kin))
print(f"Cohort(paths): best {t:.2f} s of {[round(x,2) for x in ts]}")
t0 = time.perf_counter(); L = pl.read_csv(legs, infer_schema_length=0); K = pl.read_csv(kin); tr = time.perf_counter() - t0
print(f"polars read_csv of both: {tr:.2f} s; kinematics {K.height} rows x {K.width} columns, {K.estimated_size()/1e6:.0f} MB")
t, ts = best(lambda: pygaitkit.Cohort(L, K))
print(f"Cohort(polars DataFrames): best {t:.2f} s of {[round(x,2) for x in ts]}")
c = pygaitkit.Cohort(L, K)
print(repr(c))
print(c.to_dict() == pygaitkit.Cohort(legs, kin).to_dict())
print("max RSS", resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6, "GB")

"""`Model.sensitivity(..., client=...)` on a dask cluster: the design's rows run as
slices on two worker processes and are merged by the library's merge; the report is
the local run's byte for byte, and the CLI's. dask stays optional: importing
pygaitkit does not import it.

Where each expected value comes from: the same study run locally (one process), and
the `gaitkit` binary (`sensitivity --format json`); compared as text, exactly.

PYGAITKIT_CLUSTER_SAMPLES sets the study's samples (default 8; the timings of
docs/python.md were taken with 64: `pytest -s tests/test_cluster.py` prints them)."""

import json
import os
import subprocess
import sys
import time

import pytest

import pygaitkit
from conftest import cli

distributed = pytest.importorskip("distributed")

SAMPLES = int(os.environ.get("PYGAITKIT_CLUSTER_SAMPLES", "8"))


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as c:
        yield c


def test_cluster_run_equals_local_run_and_cli(client):
    model = pygaitkit.Model(contact_stiffness_n_per_m=2e5)
    start = time.perf_counter()
    local = model.sensitivity_json(SAMPLES, seed=3)
    local_s = time.perf_counter() - start
    start = time.perf_counter()
    on_cluster = model.sensitivity_json(SAMPLES, seed=3, client=client)
    cluster_s = time.perf_counter() - start
    print(
        f"\n{SAMPLES} samples: local {local_s:.1f} s, LocalCluster(n_workers=2, "
        f"processes=True) {cluster_s:.1f} s"
    )
    assert on_cluster == local
    want = cli(
        "sensitivity", "--samples", SAMPLES, "--seed", "3",
        "--set", "contact_stiffness_n_per_m=2e5", "--format", "json",
    ).stdout
    assert local == want
    # The dict is the same report, whatever the number of slices.
    assert model.sensitivity(SAMPLES, seed=3, client=client, shards=3) == json.loads(local)


def test_more_shards_than_rows_and_uneven_shards(client):
    model = pygaitkit.Model()
    local = model.sensitivity_json(3, posture_set="perry")
    assert model.sensitivity_json(3, posture_set="perry", client=client, shards=10) == local
    assert model.sensitivity_json(3, posture_set="perry", client=client, shards=2) == local


def test_a_failing_slice_raises_its_error(client):
    # A file the study cannot read is the same InputError as on one machine.
    with pytest.raises(pygaitkit.InputError):
        pygaitkit.Model().sensitivity(2, ranges="/nonexistent/ranges.toml", client=client)


def test_slices_that_do_not_belong_together_are_refused():
    from pygaitkit import _native
    from pygaitkit.cluster import run_slice

    args = ([], None, 3, 1, "lhs", "perry", None, 1)
    first, third = run_slice(*args, "1/3"), run_slice(*args, "3/3")
    with pytest.raises(pygaitkit.ModelError, match=r"missing slices: 2/3"):
        _native.sensitivity_merge([first, third])
    with pytest.raises(pygaitkit.ModelError, match=r"both shard 1/3"):
        _native.sensitivity_merge([first, first, third])
    other = run_slice([], None, 3, 2, "lhs", "perry", None, 1, "2/3")
    with pytest.raises(pygaitkit.ModelError, match=r"slices of different studies"):
        _native.sensitivity_merge([first, other, third])
    with pytest.raises(pygaitkit.ModelError, match=r"<slice 1>: not a sensitivity slice"):
        _native.sensitivity_merge(["{}"])
    # A slice changed after it was written no longer matches its digest.
    edited = first.replace('"shards":3', '"shards":3,"note":1', 1)
    assert edited != first
    with pytest.raises(pygaitkit.ModelError, match=r"<slice 1>: refused: its content does not match its digest"):
        _native.sensitivity_merge([edited, run_slice(*args, "2/3"), third])


def test_importing_the_package_does_not_import_dask():
    code = (
        "import sys, pygaitkit; m = pygaitkit.Model(); "
        "bad = [n for n in ('dask', 'distributed') if n in sys.modules]; "
        "assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True)

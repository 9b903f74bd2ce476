"""The model's sensitivity study on a dask cluster.

:func:`sensitivity_on` splits a study's design rows into M slices, runs slice K on a
worker exactly as ``gaitkit sensitivity --shard K/M`` does (each slice returns the
slice file's text), and merges the M slices with the library's merge (``gaitkit
sensitivity merge``): the report is, byte for byte, the one the study gives on one
machine. ``Model.sensitivity(..., client=client)`` calls it.

dask is optional (``pip install pygaitkit[dask]``): this module imports nothing from
it; it only calls the client it is given (``submit``, ``gather``, ``cancel``,
``nthreads``). The workers need pygaitkit installed, and the files the study names
(ranges, postures) under the same path.
"""

from __future__ import annotations

import uuid
from typing import Any, List, Optional, Sequence, Tuple

from . import _native

__all__ = ["sensitivity_on", "run_slice"]


def _worker_threads() -> Optional[int]:
    """The threads of the dask worker this runs on (None outside a worker)."""
    try:
        from distributed import get_worker

        w = get_worker()
    except (ImportError, ValueError):
        return None
    state = getattr(w, "state", None)
    n = getattr(state, "nthreads", None) or getattr(w, "nthreads", None)
    return int(n) if n else None


def run_slice(
    overrides: Sequence[Tuple[str, str]],
    postures: Optional[str],
    samples: int,
    seed: int,
    design: str,
    posture_set: Optional[str],
    ranges: Optional[str],
    threads: Optional[int],
    shard: str,
) -> str:
    """Slice ``shard`` (``"K/M"``) of the study: the slice file's text, as ``gaitkit
    sensitivity --shard K/M`` writes it. On a dask worker, ``threads=None`` runs on
    the worker's threads."""
    if threads is None:
        threads = _worker_threads()
    model = _native.Model(list(overrides), postures)
    return model.sensitivity_shard(samples, seed, design, posture_set, ranges, threads, shard)


def _workers(client: Any) -> int:
    try:
        return max(1, len(client.nthreads()))
    except Exception:  # a client that cannot say: one slice per sample would be wasteful
        return 1


def sensitivity_on(
    client: Any,
    model: Any,
    samples: int,
    *,
    seed: int = 1,
    design: str = "lhs",
    posture_set: Optional[str] = None,
    ranges: Optional[str] = None,
    threads: Optional[int] = None,
    shards: Optional[int] = None,
) -> str:
    """The study of ``model`` (a :class:`pygaitkit.Model`) run on ``client``'s
    workers in ``shards`` slices (default: one per worker, at most one per design
    row): ``gaitkit sensitivity --format json``'s text."""
    rows = model._native.sensitivity_rows(samples, design, posture_set, ranges)
    if shards is None:
        shards = _workers(client)
    if isinstance(shards, bool) or not isinstance(shards, int) or shards < 1:
        raise TypeError(f"shards must be a whole number ≥ 1, not {shards!r}")
    m = max(1, min(shards, rows))
    overrides = model._native.overrides_text
    pairs = [tuple(o.split("=", 1)) for o in overrides]
    run = uuid.uuid4().hex
    futures: List[Any] = [
        client.submit(
            run_slice, pairs, model._postures, samples, seed, design, posture_set,
            ranges, threads, f"{k}/{m}",
            key=f"pygaitkit-sensitivity-{run}-{k}of{m}",
            pure=False,
        )
        for k in range(1, m + 1)
    ]
    try:
        slices = client.gather(futures)
    except BaseException:
        # Ctrl-C or a failed slice: the other slices are not wanted any more.
        client.cancel(futures)
        raise
    return _native.sensitivity_merge(list(slices))

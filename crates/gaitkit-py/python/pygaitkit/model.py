"""The triceps-surae model (Brunner et al. 2008): :class:`Model`.

``Model(**parameters)`` holds parameter overrides (the names of ``gaitkit simulate
--set``, docs/model.md), checked when the model is made: an unknown name is a
``TypeError`` naming it, a value the parameter refuses a :class:`ModelError`.

- :meth:`Model.simulate` runs it from the postures of a set, as ``gaitkit simulate``:
  a polars DataFrame, one row per run.
- :meth:`Model.sensitivity` is ``gaitkit sensitivity --format json`` as a dict (and
  :meth:`Model.sensitivity_json` its exact text); with ``client=`` a
  ``dask.distributed.Client``, the samples run as slices on the cluster's workers and
  are merged by the library's merge, giving the same report byte for byte
  (:mod:`pygaitkit.cluster`).

Runs release the GIL; Ctrl-C stops a simulation between two runs and a local
sensitivity study between two of its slices.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Optional, Tuple, Union

import polars as pl

from . import _native

__all__ = ["Model", "sensitivity_figure"]

PathLike = Union[str, "os.PathLike[str]"]


def _text(value: Any) -> str:
    """A parameter value as ``--set`` takes it: floats as their shortest round-trip
    text; booleans as on/off (the model's switches are its joint stops,
    ``knee_stop=False`` is ``--set knee_stop=off``)."""
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, float):
        return repr(value)
    return str(value)


class Model:
    """The model with ``parameters`` overriding the defaults (``Model()`` is the
    paper's model); ``postures`` a posture file (TOML, the form of
    data/postures.toml) instead of the shipped one."""

    def __init__(self, *, postures: Optional[PathLike] = None, **parameters: Any):
        self._overrides: Dict[str, Any] = dict(parameters)
        self._postures: Optional[str] = None if postures is None else os.fspath(postures)
        self._native = _native.Model(
            [(name, _text(v)) for name, v in parameters.items()], self._postures
        )

    # A model travels to a cluster's workers as its overrides.
    def __reduce__(self) -> Tuple[Any, ...]:
        return (_restore, (self._overrides, self._postures))

    @property
    def overrides(self) -> Dict[str, Any]:
        """The parameters given (name → value), in the order given."""
        return dict(self._overrides)

    @property
    def parameters(self) -> Dict[str, Any]:
        """Every parameter in force (name → value), as ``gaitkit simulate --format
        json``'s ``parameters``."""
        return self._native.parameters()

    def simulate(
        self,
        posture_set: str = "equinus",
        muscle: str = "all",
        *,
        posture: str = "all",
        side: str = "R",
    ) -> pl.DataFrame:
        """Runs the model from each posture of ``posture_set`` (``equinus``, ``perry``
        or a set of the posture file) with ``muscle`` (``soleus``, ``gastrocnemius``,
        ``both`` or ``all``): one row per run, muscle then posture, with the posture
        set, posture, muscle, side, whether it recoiled, the stop reason, the recoil
        time (s), each of the nine angles' start, end and change (deg, the paper's
        signs) and the integration's steps and deepest contact (mm)."""
        columns, _ = self._native.simulate(posture_set, muscle, posture, side)
        return pl.DataFrame(columns)

    def simulation(
        self,
        posture_set: str = "equinus",
        muscle: str = "all",
        *,
        posture: str = "all",
        side: str = "R",
    ) -> Dict[str, Any]:
        """The whole simulation as ``gaitkit simulate --format json`` gives it: the
        runs, the paper's four claims (when every muscle condition ran), the posture
        file and every parameter."""
        _, report = self._native.simulate(posture_set, muscle, posture, side)
        return report

    def sticks(self, posture_set: str = "equinus", *, side: str = "R") -> Dict[str, Any]:
        """The stick figures before and after contraction (the paper's Figs. 1 and 2,
        ``gaitkit plot sticks``): every posture of ``posture_set`` with each muscle
        condition, one :class:`pygaitkit.Figure` (SVG, shown inline in Jupyter) per
        condition, by name (``sticks-soleus``, ``sticks-gastrocnemius``,
        ``sticks-both``)."""
        from .pages import Figure

        return {name: Figure(name, svg) for name, svg in self._native.sticks(posture_set, side)}

    def sensitivity_json(
        self,
        samples: int = 200,
        *,
        seed: int = 1,
        design: str = "lhs",
        posture_set: Optional[str] = None,
        ranges: Optional[PathLike] = None,
        threads: Optional[int] = None,
        client: Any = None,
        shards: Optional[int] = None,
    ) -> str:
        """``gaitkit sensitivity --format json``'s text for the same settings, byte
        for byte (see :meth:`sensitivity`)."""
        if isinstance(samples, bool) or not isinstance(samples, int) or samples < 0:
            raise TypeError(f"samples must be a whole number ≥ 1, not {samples!r}")
        r = None if ranges is None else os.fspath(ranges)
        if client is None:
            return self._native.sensitivity(samples, seed, design, posture_set, r, threads)
        from .cluster import sensitivity_on

        return sensitivity_on(
            client, self, samples, seed=seed, design=design, posture_set=posture_set,
            ranges=r, threads=threads, shards=shards,
        )

    def sensitivity(
        self,
        samples: int = 200,
        *,
        seed: int = 1,
        design: str = "lhs",
        posture_set: Optional[str] = None,
        ranges: Optional[PathLike] = None,
        threads: Optional[int] = None,
        client: Any = None,
        shards: Optional[int] = None,
    ) -> Dict[str, Any]:
        """How sure is the model: ``gaitkit sensitivity --format json`` for these
        settings, as a dict (bands of every prediction, the claims' and directions'
        shares, the drivers of each headline output; docs/sensitivity.md).

        ``samples`` base samples N (Saltelli's ``design="sobol"`` runs N·(k + 2)),
        ``seed`` of the design and bootstrap, ``posture_set`` fixes the posture set
        (drops the ranges' ``ankle_set`` factor), ``ranges`` a ranges file (the form of
        data/sensitivity.toml), ``threads`` per machine (default: every core; on a
        cluster, each worker's threads).

        ``client``: a ``dask.distributed.Client``. The design's rows are split into
        ``shards`` slices (default: one per worker), each run on a worker as
        ``gaitkit sensitivity --shard K/M`` does, and merged here by the library's
        merge: the report is the local run's, byte for byte. Files given (ranges,
        postures) must be readable on the workers under the same path."""
        return json.loads(
            self.sensitivity_json(
                samples, seed=seed, design=design, posture_set=posture_set,
                ranges=ranges, threads=threads, client=client, shards=shards,
            )
        )

    def __repr__(self) -> str:
        args: List[str] = [f"{k}={v!r}" for k, v in self._overrides.items()]
        if self._postures is not None:
            args.append(f"postures={self._postures!r}")
        return f"Model({', '.join(args)})"


def sensitivity_figure(report: Union[str, Dict[str, Any]]) -> Optional[Any]:
    """The figure of a sensitivity report's drivers, as ``gaitkit report
    --sensitivity`` draws it (partial rank correlations for ``design="lhs"``, Sobol
    total-order indices for ``"sobol"``): a :class:`pygaitkit.Figure` (SVG), None
    when the report has no such indices. ``report``: :meth:`Model.sensitivity`'s dict
    or :meth:`Model.sensitivity_json`'s text (or a file's, ``gaitkit sensitivity
    --format json``)."""
    from .pages import Figure

    text = report if isinstance(report, str) else json.dumps(report)
    svg = _native.sensitivity_figure(text)
    return None if svg is None else Figure("sensitivity-indices", svg)


def _restore(overrides: Dict[str, Any], postures: Optional[str]) -> Model:
    return Model(postures=postures, **overrides)

"""The comparison of two groups over the gait cycle (``gaitkit curves``).

:class:`Curves` holds one :class:`Curve` per variable: every per-sample number of
the report as a NumPy array over the cycle (``pct`` 0–100, each group's ``mean_a``,
``sd_a``, ``sem_a``, ``n_a``, …, the pointwise ``t``, ``df``, ``p``, ``significant``
— whatever the report has), and the SPM{t}: ``t`` over the cycle, its critical
``threshold`` and the supra-threshold ``clusters``. ``figure`` is the SVG of
``gaitkit plot curves`` (shown inline in Jupyter).
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional

import numpy as np
import polars as pl

from .analysis import Report

__all__ = ["Curves", "Curve"]


class Curve:
    """One variable over the cycle: ``variable``, ``unit``, ``arrays`` (key →
    NumPy array: floats with NaN where missing, booleans for flags), each also an
    attribute (``curve.mean_a``); ``spm`` (the SPM{t} record, its number lists as
    arrays; None when not computed), ``t``/``threshold``/``clusters`` from it;
    ``info`` (the rest of the record: n per group, reason, stretches, …)."""

    def __init__(self, info: Dict[str, Any], numbers: List[Any], flags: List[Any]):
        self.variable: str = info["variable"]
        self.unit: str = info["unit"]
        self.info: Dict[str, Any] = {k: v for k, v in info.items() if k != "samples"}
        self.arrays: Dict[str, np.ndarray] = {}
        for key, values in numbers:
            if all(v is None for v in values):
                continue  # a key that is never given (e.g. no reason) is no array
            self.arrays[key] = np.array([np.nan if v is None else v for v in values], dtype=np.float64)
        for key, values in flags:
            self.arrays[key] = np.array(values, dtype=bool)
        spm = info.get("spm")
        self.spm: Optional[Dict[str, Any]] = None
        if isinstance(spm, dict):
            self.spm = {
                k: np.array([np.nan if y is None else y for y in v], dtype=np.float64)
                if isinstance(v, list) and v and all(y is None or isinstance(y, (int, float)) for y in v)
                else v
                for k, v in spm.items()
            }

    @property
    def spm_t(self) -> Optional[np.ndarray]:
        """The SPM{t} over the cycle (None when not computed)."""
        return None if self.spm is None else self.spm.get("t")

    @property
    def threshold(self) -> Optional[float]:
        """The SPM{t}'s critical threshold at the level asked (None when not computed)."""
        return None if self.spm is None else self.spm.get("threshold")

    @property
    def clusters(self) -> List[Dict[str, Any]]:
        """The SPM{t}'s supra-threshold clusters (start, end in % of cycle, p, …)."""
        return [] if self.spm is None else list(self.spm.get("clusters") or [])

    def __getattr__(self, name: str) -> np.ndarray:
        try:
            return self.__dict__["arrays"][name]
        except KeyError:
            raise AttributeError(
                f"{name!r}: curve {self.__dict__.get('variable')} has no such array "
                f"(it has {', '.join(self.__dict__.get('arrays', {}))})"
            ) from None

    def __repr__(self) -> str:
        return f"<pygaitkit.Curve {self.variable} ({self.unit}): {', '.join(self.arrays)}>"


class Curves(Report):
    """The comparison over the cycle (see the module's docs): ``variables`` (name →
    :class:`Curve`; also ``curves["hip_flexion"]``), ``samples`` (one row per
    variable and % of cycle), ``toe_off``, ``figure`` (SVG text), and the CLI's
    tables (``curve_<variable>``, ``stretches``, ``spm_clusters``, ``toe_off``)."""

    def __init__(self, native: Any):
        super().__init__(native)
        self._variables: Optional[Dict[str, Curve]] = None

    @property
    def variables(self) -> Dict[str, Curve]:
        if self._variables is None:
            records = {v["variable"]: v for v in self._native.get("variables")}
            out = {}
            for name in self._native.variables():
                numbers, flags = self._native.samples(name)
                out[name] = Curve(records[name], numbers, flags)
            self._variables = out
        return dict(self._variables)

    def __getitem__(self, variable: str) -> Curve:
        return self.variables[variable]

    @property
    def samples(self) -> pl.DataFrame:
        """Every variable's per-sample numbers in one long table: ``variable``,
        ``unit``, then one column per array (one row per variable and % of cycle);
        the CLI's own per-variable tables are ``tables["curve_<variable>"]``."""
        frames = [
            pl.DataFrame({"variable": c.variable, "unit": c.unit, **c.arrays}).with_columns(
                pl.col("variable").cast(pl.String)
            )
            for c in self.variables.values()
        ]
        return pl.concat(frames, how="diagonal_relaxed") if frames else pl.DataFrame()

    @property
    def toe_off(self) -> pl.DataFrame:
        """Each group's mean toe-off (% of cycle)."""
        return self._table("toe_off")

    @property
    def figure(self) -> str:
        """The figure as SVG text (``gaitkit plot curves``' drawing)."""
        return self._native.svg()

    def _repr_svg_(self) -> str:
        return self.figure

    def _repr_html_(self) -> str:
        return self.figure

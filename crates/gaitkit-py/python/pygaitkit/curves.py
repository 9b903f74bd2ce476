"""The comparison of two groups over the gait cycle (``gaitkit curves``).

:class:`Curves` holds one :class:`Curve` per variable: every per-sample number of
the report as a NumPy array over the cycle (``pct`` 0–100, each group's ``mean_a``,
``sd_a``, ``sem_a``, ``n_a``, …, the pointwise ``t``, ``df``, ``p``, ``significant``
— whatever the report has), and the SPM{t}: ``t`` over the cycle, its critical
``threshold`` and the supra-threshold ``clusters``. ``figure`` is the SVG of
``gaitkit plot curves`` (shown inline in Jupyter).

A study's designs over the cycle (the curves JSON's ``designs`` list) are
:class:`Design` objects in ``curves.designs``: the paired SPM{t} designs and every
design tested by an F or T² field (``anova1``, ``anova1rm``, the two-way ANOVAs,
ANCOVA, ``hotelling1``, ``hotelling_paired``, ``hotelling2``), each with its
statistic over the cycle as a NumPy array (``z``; ``t`` for a paired design), its
``threshold``, ``df``, ``fwhm`` and ``clusters``. ``curves.design_table`` has one
row per design, ``curves.design_clusters`` one row per cluster, and
``curves.design_samples`` the statistic at every % of the cycle, as DataFrames.
The confidence band of a t comparison's mean difference (``ci = true`` in the
study) is ``curve.ci`` / ``design.ci`` (its limits as arrays).

Each design's figure is ``design.svg()`` (shown inline in Jupyter): the SVG file
``gaitkit plot curves`` writes for it, ``design.figure_name`` its stem —
``spm-field-K`` for an F or T² design (one panel per variable, each with
its residuals' K² field beside it when the normality was asked), ``curves-design-K``
for a paired design. ``curves.figures`` has every figure of the comparison by stem.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional

import numpy as np
import polars as pl

from .analysis import Report

__all__ = ["Curves", "Curve", "Design"]



def _arrays(record: Optional[Dict[str, Any]]) -> Optional[Dict[str, Any]]:
    """A record with its lists of numbers (None where missing) as float arrays."""
    if not isinstance(record, dict):
        return None
    return {
        k: np.array([np.nan if y is None else y for y in v], dtype=np.float64)
        if isinstance(v, list) and v and all(y is None or isinstance(y, (int, float)) for y in v)
        and not isinstance(v[0], bool)
        else v
        for k, v in record.items()
    }


class Design:
    """One entry of the curves JSON's ``designs`` list: ``design`` (``paired``,
    ``left_right``, ``anova1``, ``anova1rm``, ``anova2``, ``anova2onerm``,
    ``anova2rm``, ``hotelling1``, ``hotelling_paired``, ``hotelling2``), ``stat``
    (``t``, ``F`` or ``T2``), ``variables`` (the curves tested: one, or several
    together for T²), ``groups``, ``conditions``, ``effect``, ``n``; ``z`` the
    statistic at every % of the cycle (NumPy, None when not computable),
    ``threshold``, ``df`` (``[df1, df2]``), ``fwhm``, ``resels``, ``alpha``,
    ``inference``, ``permutations``, ``clusters`` (list of dicts), ``reason`` and
    ``warning``; ``spm`` the whole field record (number lists as arrays); ``ci``
    the band of a paired design's mean difference (None unless asked);
    ``normality`` the residuals' K² record (number lists as arrays; None unless
    asked); ``figure_name`` and ``svg()`` its figure; ``info`` the whole entry as
    the JSON has it."""

    def __init__(self, info: Dict[str, Any], figure_name: Optional[str] = None, figure: Optional[str] = None):
        self.info: Dict[str, Any] = info
        self.figure_name: Optional[str] = figure_name
        """The stem of the file ``gaitkit plot curves`` draws this design in
        (``spm-field-K``, ``curves-design-K``); None when it draws none."""
        self._figure = figure
        self.design: str = info["design"]
        spm = info.get("spm") or {}
        self.spm: Dict[str, Any] = _arrays(spm) or {}
        field = "z" in spm
        self.stat: str = spm.get("stat", "F") if field else "t"
        self.variables: List[str] = list(info["variables"]) if "variables" in info else [info["variable"]]
        if "groups" in info:
            self.groups: List[str] = list(info["groups"])
        else:
            self.groups = [info["group"]]
        if "conditions" in info:
            self.conditions: List[str] = list(info["conditions"])
        else:
            self.conditions = [c for c in (info.get("condition_a"), info.get("condition_b")) if c is not None]
        self.effect: Optional[str] = info.get("effect")
        self.n: int = info["n"] if "n" in info else info["n_pairs"]
        self.z: Optional[np.ndarray] = self.spm.get("z" if field else "t")
        if self.z is not None and not isinstance(self.z, np.ndarray):
            self.z = None
        self.threshold: Optional[float] = spm.get("threshold")
        df = spm.get("df")
        self.df: Optional[List[float]] = None if df is None else (list(df) if isinstance(df, list) else [1.0, df])
        self.fwhm: Optional[float] = spm.get("fwhm")
        self.resels: Optional[List[float]] = spm.get("resels")
        self.alpha: float = spm.get("alpha")
        self.inference: str = spm.get("inference")
        self.permutations: Optional[int] = spm.get("permutations")
        self.clusters: List[Dict[str, Any]] = list(spm.get("clusters") or [])
        self.reason: Optional[str] = spm.get("reason")
        self.warning: Optional[Dict[str, Any]] = spm.get("warning")
        self.ci: Optional[Dict[str, Any]] = _arrays(info.get("ci"))
        normality = info.get("normality", spm.get("normality"))
        self.normality: Optional[Dict[str, Any]] = _arrays(normality)

    def svg(self) -> Optional[str]:
        """The design's figure as SVG text: the file ``gaitkit plot curves`` writes
        as ``<figure_name>.svg`` (an F or T² design's entries, one per variable,
        are its panels and share it); None when it has none."""
        return self._figure

    def _repr_svg_(self) -> Optional[str]:
        return self._figure

    def __repr__(self) -> str:
        what = " + ".join(self.variables)
        return f"<pygaitkit.Design {self.design} SPM{{{self.stat}}} {what} ({', '.join(self.groups)}; n = {self.n})>"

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
        self.ci: Optional[Dict[str, Any]] = _arrays(info.get("ci"))
        """The band of the mean difference a − b (``ci = true`` in the study):
        ``mean_difference``, ``lower``, ``upper`` as arrays, ``threshold``,
        ``h0reject``; None when not asked."""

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
        self._designs: Optional[List[Design]] = None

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
    def designs(self) -> List[Design]:
        """The study's designs over the cycle, in the JSON's order (empty without)."""
        if self._designs is None:
            # The figures copied once: an ANOVA's entries share one.
            figures = self.figures
            out = []
            for i, d in enumerate(self._native.get("designs") or []):
                name = self._native.design_figure(i)
                out.append(Design(d, name, figures.get(name)))
            self._designs = out
        return list(self._designs)

    @property
    def figures(self) -> Dict[str, str]:
        """Every figure ``gaitkit plot curves`` writes for this comparison, stem →
        SVG text, in its order: ``curves`` (the groups' curves), ``curves-design-K``
        (each paired design), ``spm-field-K`` (each F or T² design)."""
        return {name: self._native.figure(name) for name in self._native.figure_names()}

    @property
    def design_table(self) -> pl.DataFrame:
        """One row per design: ``design``, ``stat``, ``effect``, ``variables``,
        ``groups``, ``conditions`` (joined with ``+`` / ``,``), ``n``, ``df1``, ``df2``,
        ``fwhm``, ``threshold``, ``alpha``, ``inference``, ``permutations``,
        ``clusters`` (how many), ``reason``, ``warning`` (its reason)."""
        rows = [
            {
                "design": d.design,
                "stat": d.stat,
                "effect": d.effect,
                "variables": " + ".join(d.variables),
                "groups": ", ".join(d.groups),
                "conditions": ", ".join(d.conditions),
                "n": d.n,
                "df1": None if d.df is None else float(d.df[0]),
                "df2": None if d.df is None else float(d.df[1]),
                "fwhm": d.fwhm,
                "threshold": d.threshold,
                "alpha": d.alpha,
                "inference": d.inference,
                "permutations": d.permutations,
                "clusters": len(d.clusters),
                "reason": d.reason,
                "warning": None if d.warning is None else d.warning.get("reason"),
            }
            for d in self.designs
        ]
        return pl.DataFrame(rows, schema=_DESIGN_SCHEMA)

    @property
    def design_clusters(self) -> pl.DataFrame:
        """One row per supra-threshold cluster of every design: ``index`` (the design's
        position in ``designs``), ``design``, ``stat``, ``variables``, ``groups``,
        ``start_pct``, ``end_pct``, ``extent_pct``, ``p``."""
        rows = [
            {
                "index": i,
                "design": d.design,
                "stat": d.stat,
                "variables": " + ".join(d.variables),
                "groups": ", ".join(d.groups),
                "start_pct": float(c["start_pct"]),
                "end_pct": float(c["end_pct"]),
                "extent_pct": float(c["extent_pct"]),
                "p": float(c["p"]),
            }
            for i, d in enumerate(self.designs)
            for c in d.clusters
        ]
        return pl.DataFrame(rows, schema=_CLUSTER_SCHEMA)

    @property
    def design_samples(self) -> pl.DataFrame:
        """The statistic of every design at every % of the cycle (long): ``index``,
        ``design``, ``stat``, ``variables``, ``groups``, ``pct``, ``z``, ``threshold``
        (designs without a field are left out; see ``design_table``'s reason)."""
        frames = []
        for i, d in enumerate(self.designs):
            if d.z is None:
                continue
            q = len(d.z)
            frames.append(
                pl.DataFrame(
                    {
                        "index": [i] * q,
                        "design": [d.design] * q,
                        "stat": [d.stat] * q,
                        "variables": [" + ".join(d.variables)] * q,
                        "groups": [", ".join(d.groups)] * q,
                        "pct": np.linspace(0.0, 100.0, q),
                        "z": d.z,
                        "threshold": [d.threshold] * q,
                    },
                    schema=_SAMPLE_SCHEMA,
                )
            )
        return pl.concat(frames) if frames else pl.DataFrame(schema=_SAMPLE_SCHEMA)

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


_DESIGN_SCHEMA = {
    "design": pl.String,
    "stat": pl.String,
    "effect": pl.String,
    "variables": pl.String,
    "groups": pl.String,
    "conditions": pl.String,
    "n": pl.Int64,
    "df1": pl.Float64,
    "df2": pl.Float64,
    "fwhm": pl.Float64,
    "threshold": pl.Float64,
    "alpha": pl.Float64,
    "inference": pl.String,
    "permutations": pl.Int64,
    "clusters": pl.Int64,
    "reason": pl.String,
    "warning": pl.String,
}
_CLUSTER_SCHEMA = {
    "index": pl.Int64,
    "design": pl.String,
    "stat": pl.String,
    "variables": pl.String,
    "groups": pl.String,
    "start_pct": pl.Float64,
    "end_pct": pl.Float64,
    "extent_pct": pl.Float64,
    "p": pl.Float64,
}
_SAMPLE_SCHEMA = {
    "index": pl.Int64,
    "design": pl.String,
    "stat": pl.String,
    "variables": pl.String,
    "groups": pl.String,
    "pct": pl.Float64,
    "z": pl.Float64,
    "threshold": pl.Float64,
}

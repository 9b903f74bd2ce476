"""The pages of the CLI from Python: :class:`PatientReport` (``Cohort.patient``),
and :class:`Figure`, an SVG figure that Jupyter shows inline.

``Cohort.patient(patient_id, ...)`` makes the library calls ``gaitkit patient``
makes, so :meth:`PatientReport.to_html` is its page byte for byte for the same
inputs. The page reads the legs table and kinematics from their files (it chooses
the patient's visits and trials there), so it needs a Cohort made from paths.
"""

from __future__ import annotations

import os
from typing import Any, Dict, Iterable, List, Optional, Union

import polars as pl

from . import _native

__all__ = ["PatientReport", "Figure"]

PathLike = Union[str, "os.PathLike[str]"]


class Figure:
    """A figure as SVG text (``svg``); shown inline in Jupyter (``_repr_svg_``),
    written with :meth:`save`."""

    def __init__(self, name: str, svg: str):
        self.name = name
        self.svg = svg

    def _repr_svg_(self) -> str:
        return self.svg

    def save(self, path: PathLike) -> None:
        """Writes the SVG file."""
        _native.write_text(os.fspath(path), self.svg)

    def __str__(self) -> str:
        return self.svg

    def __repr__(self) -> str:
        return f"<pygaitkit.Figure {self.name}: SVG, {len(self.svg)} characters>"


class PatientReport:
    """One patient against the norm (``gaitkit patient``): ``scores`` (one row per
    visit, side and score: each Gait Variable Score, each leg's GPS, the overall GPS;
    deg), ``map`` (the Movement Analysis Profile as a :class:`Figure`), ``figures``
    (every figure by name) and :meth:`to_html`, the CLI's page."""

    def __init__(self, patient: str, html: str, scores: Dict[str, List[Any]], map_svg: str):
        self.patient = patient
        self._html = html
        self.scores: pl.DataFrame = pl.DataFrame(
            scores,
            schema={"visit": pl.Utf8, "side": pl.Utf8, "variable": pl.Utf8, "score_deg": pl.Float64},
        )
        self.map = Figure("map", map_svg)
        self.figures: Dict[str, Figure] = {"map": self.map}

    def to_html(self) -> str:
        """The print-ready page, byte for byte what ``gaitkit patient`` writes for the
        same inputs."""
        return self._html

    def save(self, path: PathLike) -> None:
        """Writes the page (``gaitkit patient --out``)."""
        _native.write_text(os.fspath(path), self._html)

    def gps(self, visit: Optional[str] = None) -> Dict[str, Optional[float]]:
        """The GPS of each leg and the overall GPS (deg) of ``visit`` (default: the
        last): ``{"L": …, "R": …, "both": …}``."""
        visits = self.scores["visit"].unique(maintain_order=True).to_list()
        v = visits[-1] if visit is None else visit
        if v not in visits:
            raise KeyError(f"no visit {v!r} (visits: {', '.join(visits)})")
        rows = self.scores.filter(
            (pl.col("visit") == v) & pl.col("variable").is_in(["gps", "overall_gps"])
        )
        return {r["side"]: r["score_deg"] for r in rows.iter_rows(named=True)}

    def _repr_html_(self) -> str:
        return (
            f"<p><b>Patient {self.patient}</b>: Gait Variable Scores and Gait Profile "
            f"Scores (deg)</p>{self.scores._repr_html_()}{self.map.svg}"
        )

    def __repr__(self) -> str:
        visits = self.scores["visit"].unique(maintain_order=True).to_list()
        return f"<pygaitkit.PatientReport {self.patient}: visits {', '.join(visits)}>"


def _strings(v: Union[None, str, Iterable[str]]) -> List[str]:
    if v is None:
        return []
    if isinstance(v, str):
        return [v]
    return [str(x) for x in v]


def _patient(
    native_cohort: Any,
    patient_id: str,
    *,
    visits: Union[None, str, Iterable[str]] = None,
    conditions: Union[None, str, Iterable[str]] = None,
    normative: Optional[PathLike] = None,
    speed: Optional[str] = None,
    spatiotemporal: Optional[PathLike] = None,
    trials: bool = False,
    gdi_controls: Optional[PathLike] = None,
    gdi_basis: Optional[PathLike] = None,
) -> PatientReport:
    """``gaitkit patient PATIENT_ID --legs … --kinematics …`` on the cohort's files:
    ``visits`` (dates, ``--visit``), ``conditions`` (``--condition``), ``normative``
    (a normative table file, ``--normative``), ``speed`` (``--speed``),
    ``spatiotemporal`` (the per-cycle spatiotemporal table, ``--spatiotemporal``),
    ``trials`` (overlay each trial, ``--trials``), ``gdi_controls`` (typically
    developing controls: each leg's GDI, ``--gdi-controls``) and ``gdi_basis`` (a
    lab's basis file, ``--gdi-basis``)."""
    html, scores, map_svg = _native.patient_page(
        native_cohort,
        str(patient_id),
        _strings(visits),
        _strings(conditions),
        None if normative is None else os.fspath(normative),
        speed,
        None if spatiotemporal is None else os.fspath(spatiotemporal),
        bool(trials),
        None if gdi_controls is None else os.fspath(gdi_controls),
        None if gdi_basis is None else os.fspath(gdi_basis),
    )
    return PatientReport(str(patient_id), html, scores, map_svg)


def _report(
    native_cohort: Any,
    *,
    alpha: float = 0.05,
    method: str = "spm",
    posture_set: str = "equinus",
    side: str = "R",
    sensitivity: Optional[PathLike] = None,
    normative: Optional[PathLike] = None,
    speed: Optional[str] = None,
    signs: str = "pig",
) -> str:
    """``gaitkit report`` on the cohort: ``alpha`` and ``method`` of the curves
    (``--alpha``, ``--method``), the model's ``posture_set`` and ``side`` when the
    study asks for the model (``--posture-set``, ``--side``), a ``sensitivity``
    report beside the summary (``--sensitivity``), the normal band of
    ``normative`` at ``speed`` (``--normative``, ``--speed``), the curves drawn in
    ``signs`` (``"pig"`` or ``"paper"``, ``--signs``). The page is the one the CLI
    writes for the same inputs."""
    return _native.report_page(
        native_cohort,
        float(alpha),
        str(method),
        str(posture_set),
        str(side),
        None if sensitivity is None else os.fspath(sensitivity),
        None if normative is None else os.fspath(normative),
        speed,
        str(signs),
    )

"""The cohort: a study's data read, filtered and grouped once.

``Cohort(legs, kinematics, *, study=None, spatiotemporal=None, **criteria)`` reads
the legs table and the kinematics — paths (kinematics also glob patterns or a list),
polars or pandas DataFrames, or pyarrow tables, taken through the Arrow C data
interface without a temporary file — applies the study's criteria (default: the
paper's study) with ``criteria`` on top (``gdi_controls`` and ``gdi_basis``: the
GDI's typically developing controls and a lab's basis file, as ``--gdi-controls``
and ``--gdi-basis``), each a section of a criteria file::

    Cohort("legs.csv", "kinematics.csv", botox={"months": 3},
           pf_at_initial_contact={"enabled": False})

and holds the result. Every method runs on what was read, nothing is read again:
``flow``, ``removed``, ``params()``, ``analyze()``, ``curves()``, ``summary()``,
``patient()``, ``report()``. Without ``legs`` and ``kinematics`` the study's
``[data]`` section names them.
"""

from __future__ import annotations

import os
from typing import Any, Iterable, Mapping, Optional, Union

import polars as pl

from . import _frames, _native
from .analysis import Analysis, CohortFlow, Summary
from .curves import Curves

__all__ = ["Cohort"]

#: The analysis settings that take lists (a comma-separated string is split).
_ANALYZE_LISTS = ("x", "y", "windows", "window", "groups", "compare")
_CURVES_LISTS = ("variables", "groups")


def _path(p: Any) -> Optional[str]:
    return None if p is None else os.fspath(p)


def _sets(set: Optional[Mapping[str, Any]]) -> list:
    def text(v: Any) -> str:
        return ("true" if v else "false") if isinstance(v, bool) else str(v)

    return [(str(k), text(v)) for k, v in (set or {}).items()]


class Cohort:
    """A study's cohort (see the module's docs)."""

    def __init__(
        self,
        legs: Any = None,
        kinematics: Any = None,
        *,
        study: Any = None,
        spatiotemporal: Any = None,
        gdi_controls: Any = None,
        gdi_basis: Any = None,
        **criteria: Any,
    ):
        if study is not None and not isinstance(study, _native.Study):
            study = os.fspath(study)
        self._native = _native.Cohort(
            _frames.table_input(legs, "<legs DataFrame>"),
            _frames.tables_input(kinematics),
            study=study,
            spatiotemporal=_frames.table_input(spatiotemporal, "<spatiotemporal DataFrame>"),
            criteria=criteria or None,
            gdi_controls=_path(gdi_controls),
            gdi_basis=_path(gdi_basis),
        )
        self._flow: Optional[CohortFlow] = None

    # ---------------------------------------------------------------- the cohort

    @property
    def study(self) -> _native.Study:
        """The study the cohort was formed with, the criteria given applied."""
        return self._native.study

    @property
    def cohort(self) -> CohortFlow:
        """The cohort report (``gaitkit cohort``): ``.to_dict()`` is its JSON."""
        if self._flow is None:
            self._flow = CohortFlow(self._native.flow())
        return self._flow

    @property
    def flow(self) -> pl.DataFrame:
        """Legs left after each criterion (the CLI's ``cohort_flow`` table)."""
        return self.cohort.flow

    @property
    def groups(self) -> pl.DataFrame:
        """Patients and legs included per group."""
        return self.cohort.groups

    @property
    def removed(self) -> pl.DataFrame:
        """One row per removed leg: its key, legs-table row, criterion and reason."""
        return self.cohort.removed

    def to_dict(self) -> dict:
        """``gaitkit cohort --format json`` for the same inputs."""
        return self.cohort.to_dict()

    # -------------------------------------------------------------- the analyses

    def params(
        self,
        windows: Union[str, Iterable[str]] = (),
        *,
        measure: Union[str, Iterable[str]] = (),
        gdi_controls: Any = None,
        gdi_basis: Any = None,
    ) -> pl.DataFrame:
        """The per-leg parameters of the included legs, one row per leg, as
        ``gaitkit params`` writes them (typed: keys text, ``trials`` a count, values
        Float64); ``windows`` adds windows ``"NAME=START:END"`` (% of cycle),
        ``measure`` measures ``"WINDOW:MEASURE"`` (``--measure``: ``"swing:max"``,
        ``"swing:argmax"``, ``"foot_off"``, …; comma-separated or a list);
        ``gdi_controls`` / ``gdi_basis`` score the ``gdi`` column against other
        controls (and a lab's basis file) than the cohort's."""
        w = [windows] if isinstance(windows, str) else [str(x) for x in windows]
        m = _frames.listed({"measure": measure}, ("measure",))["measure"]
        m = [m] if isinstance(m, str) else [str(x) for x in m]
        return _frames.frame(
            self._native.params(w, m, _path(gdi_controls), _path(gdi_basis))
        )

    def analyze(self, **settings: Any) -> Analysis:
        """Descriptives, the study's correlations and comparisons (``gaitkit
        analyze``). The settings are the CLI's flags as keywords, applied over the
        study's by the same library function: ``x``, ``y``, ``windows``, ``window``
        (extra windows ``"NAME=START:END"``), ``groups``, ``compare``
        (``"PARAM@WINDOW"``), ``welch``, ``spearman_p`` (``"auto"``, ``"t"``,
        ``"exact"``), ``permutations``, ``seed``, ``adjust`` (``"none"``, ``"holm"``,
        ``"bh"``), ``unit`` (``"leg"``, ``"patient"``); lists as sequences or
        comma-separated strings; ``gdi_controls`` / ``gdi_basis`` score ``gdi``
        against other controls (and a lab's basis file) than the cohort's."""
        return Analysis(self._native.analyze(**_frames.listed(settings, _ANALYZE_LISTS)))

    def curves(self, method: str = "spm", **settings: Any) -> Curves:
        """The comparison of two groups over the gait cycle (``gaitkit curves``):
        ``method`` ``"spm"`` (random field theory), ``"spm-perm"`` (permutations) or
        ``"pointwise"``; settings ``variables``, ``groups``, ``condition``, ``alpha``,
        ``welch``, ``unit``, ``one_tailed``, ``regress_on``, ``permutations``,
        ``seed``; ``signs`` (``"pig"``, the default, or ``"paper"``) orients the
        figure as ``--signs`` does."""
        s = _frames.listed(settings, _CURVES_LISTS)
        return Curves(self._native.curves(method=method, **s))

    def summary(
        self,
        posture_set: str = "equinus",
        *,
        set: Optional[Mapping[str, Any]] = None,
        postures: Any = None,
    ) -> Summary:
        """The model beside the clinic (``gaitkit summary``): the model swept from
        ``posture_set`` with parameters ``set={name: value}`` (and a posture file
        ``postures``), on every core; Ctrl-C stops it between sweeps."""
        return Summary(
            self._native.summary(
                posture_set, _sets(set), None if postures is None else os.fspath(postures)
            )
        )

    def patient(self, patient_id: str, **options: Any) -> Any:
        """The single-patient page of ``patient_id`` (``gaitkit patient``), as a
        :class:`pygaitkit.PatientReport`."""
        from .pages import _patient

        return _patient(self._native, patient_id, **options)

    def report(self, **options: Any) -> str:
        """The study's report (``gaitkit report``): one self-contained HTML page."""
        from .pages import _report

        return _report(self._native, **options)

    # ----------------------------------------------------------------- display

    def __repr__(self) -> str:
        return repr(self._native).replace("<pygaitkit.Cohort", "<pygaitkit.Cohort", 1)

    def _repr_html_(self) -> str:
        c = self.cohort
        titles = c.titles
        return (
            f"<p>{_frames.html.escape(repr(self))}</p>"
            + _frames.html_table(c.flow, titles["cohort_flow"])
            + _frames.html_table(c.groups, titles["cohort_groups"])
        )

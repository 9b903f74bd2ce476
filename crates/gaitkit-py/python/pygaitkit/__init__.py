"""pygaitkit: clinical gait analysis from Python, DataFrames in and out.

The functions call gaitkit's Rust libraries directly (no CLI process): the same
study, criteria, statistics and model as the ``gaitkit`` command line, with the
same numbers. ``legs`` and ``kinematics`` are CSV paths or polars/pandas
DataFrames (``kinematics`` also a list of paths, glob patterns or DataFrames);
results are polars DataFrames (``.to_pandas()`` works with pyarrow installed) and
report objects whose ``.to_dict()`` equals the CLI's ``--format json``.

Criteria are keyword arguments, each a section of a criteria file
(docs/criteria.md) over the study's criteria::

    pygaitkit.cohort("legs.csv", "kinematics.csv", botox={"months": 3},
                   pf_at_initial_contact={"enabled": False})

``preset="none"`` (or ``"brunner2008"``) starts from that preset instead.

Errors raise :class:`InputError` (a file or DataFrame that cannot be used, with
``.file``, ``.row``, ``.column``, ``.value``), :class:`StudyError` (a setting that is
not valid) or :class:`ModelError` (the model); all derive from
:class:`GaitkitError`. Long work releases the GIL; Ctrl-C stops it (between model
runs for the simulations).
"""

from __future__ import annotations

import io
import json
import os
import tempfile
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Union

import numpy as np
import polars as pl

from . import _native
from ._native import GaitkitError, InputError, ModelError, StudyError

__all__ = [
    "GaitkitError",
    "InputError",
    "StudyError",
    "ModelError",
    "Report",
    "Cohort",
    "Analysis",
    "Curves",
    "Curve",
    "Simulation",
    "Summary",
    "C3D",
    "cohort",
    "params",
    "analyze",
    "curves",
    "simulate",
    "summary",
    "read_c3d",
    "import_c3d",
]

PathLike = Union[str, "os.PathLike[str]"]


# --------------------------------------------------------------------------- inputs


def _is_frame(x: Any) -> bool:
    if isinstance(x, pl.DataFrame):
        return True
    t = type(x)
    return t.__name__ == "DataFrame" and t.__module__.split(".")[0] == "pandas"


def _write_frame(df: Any, path: str) -> None:
    """A DataFrame as the CSV file it could have come from."""
    if isinstance(df, pl.DataFrame):
        df.write_csv(path)
    else:  # pandas: no index, missing = empty, booleans as true/false
        out = df.copy()
        for c in out.columns:
            if out[c].dtype == bool:
                out[c] = out[c].map({True: "true", False: "false"})
        out.to_csv(path, index=False, na_rep="", float_format=None)


class _Inputs:
    """Paths for the libraries: DataFrames written to a temporary directory, and the
    temporary names replaced by ``<legs DataFrame>`` / ``<kinematics DataFrame N>`` in
    errors."""

    def __init__(self, legs: Any, kinematics: Any):
        self._dir: Optional[tempfile.TemporaryDirectory] = None
        self.labels: Dict[str, str] = {}
        self.legs = None if legs is None else self._path(legs, "legs", "legs.csv")
        if kinematics is None:
            items: List[Any] = []
        elif isinstance(kinematics, (str, os.PathLike)) or _is_frame(kinematics):
            items = [kinematics]
        else:
            items = list(kinematics)
        many = len(items) > 1
        self.kinematics = [
            self._path(k, f"kinematics{' ' + str(i) if many else ''}", f"kinematics_{i}.csv")
            for i, k in enumerate(items)
        ]

    def _path(self, x: Any, what: str, name: str) -> str:
        if _is_frame(x):
            if self._dir is None:
                self._dir = tempfile.TemporaryDirectory(prefix="gaitkit-")
            p = os.path.join(self._dir.name, name)
            _write_frame(x, p)
            self.labels[p] = f"<{what} DataFrame>"
            return p
        return os.fspath(x)

    def __enter__(self) -> "_Inputs":
        return self

    def __exit__(self, kind: Any, err: Any, tb: Any) -> None:
        try:
            if isinstance(err, InputError) and self.labels:
                msg = str(err)
                for p, label in self.labels.items():
                    msg = msg.replace(p, label)
                    if getattr(err, "file", None) == p:
                        err.file = label
                err.args = (msg,)
        finally:
            if self._dir is not None:
                self._dir.cleanup()


def _study(study: Optional[PathLike]) -> Optional[str]:
    return None if study is None else os.fspath(study)


def _criteria(criteria: Mapping[str, Any]) -> Optional[str]:
    return json.dumps(dict(criteria)) if criteria else None


def _sets(set: Optional[Mapping[str, Any]]) -> List[tuple]:
    def text(v: Any) -> str:
        return ("true" if v else "false") if isinstance(v, bool) else str(v)

    return [(str(k), text(v)) for k, v in (set or {}).items()]


# -------------------------------------------------------------------------- results


def _cell(c: Any) -> Any:
    return c["value"] if isinstance(c, dict) else c


def _table_frame(t: Mapping[str, Any]) -> pl.DataFrame:
    """One report table (header with units) as a DataFrame: text columns as strings,
    numbers as Float64 (counts Int64), missing as null."""
    cols: Dict[str, pl.Series] = {}
    for j, name in enumerate(t["header"]):
        values = [_cell(r[j]) for r in t["rows"]]
        present = [v for v in values if v is not None]
        if present and all(isinstance(v, str) for v in present):
            dtype: Any = pl.Utf8
        elif all(isinstance(v, int) and not isinstance(v, bool) for v in present) and all(
            not isinstance(r[j], dict) for r in t["rows"]
        ):
            dtype = pl.Int64
        elif all(isinstance(v, (int, float)) for v in present):
            dtype = pl.Float64
            values = [None if v is None else float(v) for v in values]
        else:
            dtype = pl.Utf8
            values = [None if v is None else str(v) for v in values]
        cols[name] = pl.Series(name, values, dtype=dtype)
    return pl.DataFrame(list(cols.values())) if cols else pl.DataFrame()


def _records(rows: Sequence[Mapping[str, Any]]) -> pl.DataFrame:
    """JSON records (one per row, the CLI's keys) as a DataFrame."""
    if not rows:
        return pl.DataFrame()
    return pl.DataFrame(list(rows), infer_schema_length=None)


class Report:
    """A report: ``.to_dict()`` is the CLI's ``--format json``; ``.tables`` the
    sections of its text/CSV output (``--csv-dir`` file stems) as DataFrames, units in
    the headers; ``.titles`` their titles."""

    def __init__(self, raw: str):
        d = json.loads(raw)
        self._report: Dict[str, Any] = d["report"]
        self.tables: Dict[str, pl.DataFrame] = {t["name"]: _table_frame(t) for t in d["tables"]}
        self.titles: Dict[str, str] = {t["name"]: t["title"] for t in d["tables"]}

    def to_dict(self) -> Dict[str, Any]:
        """The CLI's JSON for the same inputs (a fresh copy)."""
        return json.loads(json.dumps(self._report))

    def __repr__(self) -> str:
        return f"<pygaitkit.{type(self).__name__}: tables {', '.join(self.tables)}>"


class Cohort(Report):
    """The cohort flow: ``flow`` (legs left after each criterion), ``groups``,
    ``removed`` (one row per removed leg, with its reason)."""

    @property
    def flow(self) -> pl.DataFrame:
        return _records(self._report["steps"])

    @property
    def groups(self) -> pl.DataFrame:
        g = self._report["groups"]
        return _records([{"group": k, **v} for k, v in g.items()])

    @property
    def removed(self) -> pl.DataFrame:
        return _records(self._report["removed"])


class Analysis(Report):
    """Descriptives, correlations and comparisons (one row per record of the CLI's
    JSON, full precision; ``unit`` says each row's unit), ``removed`` legs and the
    cohort (``cohort``)."""

    @property
    def cohort(self) -> Cohort:
        c = Cohort.__new__(Cohort)
        c._report = self._report["cohort"]
        c.tables = {k: v for k, v in self.tables.items() if k.startswith("cohort_")}
        c.titles = {k: v for k, v in self.titles.items() if k.startswith("cohort_")}
        return c

    @property
    def descriptives(self) -> pl.DataFrame:
        return _records(self._report["descriptives"])

    @property
    def correlations(self) -> pl.DataFrame:
        return _records(self._report["correlations"])

    @property
    def comparisons(self) -> pl.DataFrame:
        return _records(self._report["comparisons"])

    @property
    def removed(self) -> pl.DataFrame:
        return _records(self._report["cohort"]["removed"])

    @property
    def skipped(self) -> pl.DataFrame:
        return _records(self._report["skipped"])


class Curve:
    """One variable over the gait cycle: every per-sample number of the report as a
    NumPy array (``pct``, ``mean_a``, ``sem_a``, ``mean_b``, ``sem_b``, ``t``, ``df``,
    ``p``, ``significant``, ``n_a``, ``n_b``, and any statistic the library adds),
    NaN where missing; ``spm``: the SPM{t} record (``t`` over the cycle, ``threshold``,
    ``clusters``, …) with its number lists as arrays, None when not computed."""

    def __init__(self, v: Mapping[str, Any]):
        self.variable: str = v["variable"]
        self.unit: str = v["unit"]
        self.info: Dict[str, Any] = {k: x for k, x in v.items() if k != "samples"}
        samples = v["samples"]
        self.arrays: Dict[str, np.ndarray] = {}
        keys = list(samples[0]) if samples else []
        for k in keys:
            vals = [s.get(k) for s in samples]
            present = [x for x in vals if x is not None]
            if present and all(isinstance(x, bool) for x in present):
                self.arrays[k] = np.array([bool(x) for x in vals])
            elif present and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in present):
                self.arrays[k] = np.array([np.nan if x is None else x for x in vals], dtype=float)
        # SPM{t} (when the report has it): its lists of numbers as arrays.
        spm = v.get("spm")
        self.spm: Optional[Dict[str, Any]] = None
        if isinstance(spm, dict):
            self.spm = {
                k: np.array(x, dtype=float)
                if isinstance(x, list) and all(isinstance(y, (int, float)) for y in x)
                else x
                for k, x in spm.items()
            }

    def __getattr__(self, name: str) -> np.ndarray:
        try:
            return self.__dict__["arrays"][name]
        except KeyError:
            raise AttributeError(name) from None

    def __repr__(self) -> str:
        return f"<pygaitkit.Curve {self.variable} ({self.unit}): {', '.join(self.arrays)}>"


class Curves(Report):
    """The pointwise comparison of two groups over the cycle: ``variables`` (name →
    :class:`Curve` of NumPy arrays), ``samples`` (one row per variable and % of cycle),
    ``toe_off``."""

    @property
    def variables(self) -> Dict[str, Curve]:
        return {v["variable"]: Curve(v) for v in self._report["variables"]}

    @property
    def samples(self) -> pl.DataFrame:
        rows = [
            {"variable": v["variable"], "unit": v["unit"], **s}
            for v in self._report["variables"]
            for s in v["samples"]
        ]
        return _records(rows)

    @property
    def toe_off(self) -> pl.DataFrame:
        return _records(self._report["toe_off"])


def _runs_frame(runs: Sequence[Mapping[str, Any]]) -> pl.DataFrame:
    rows = []
    for r in runs:
        row = {k: v for k, v in r.items() if not isinstance(v, (dict, list))}
        for key, suffix in (("start_deg", "start_deg"), ("end_deg", "end_deg"), ("changes_deg", "change_deg")):
            for name, x in (r.get(key) or {}).items():
                row[f"{name}_{suffix}"] = x
        rows.append(row)
    return _records(rows)


class Simulation(Report):
    """Model runs: ``runs`` (one row per run: posture, muscle, side, whether it
    recoiled, and each angle's start, end and change in deg), ``claims``,
    ``parameters`` (every parameter in force)."""

    @property
    def runs(self) -> pl.DataFrame:
        return _runs_frame(self._report["runs"])

    @property
    def claims(self) -> Optional[pl.DataFrame]:
        c = self._report.get("claims")
        return None if c is None else _records(c)

    @property
    def parameters(self) -> Dict[str, Any]:
        return dict(self._report["parameters"])


class Summary(Report):
    """The model beside the clinic, as ``gaitkit summary``; its sections in
    ``tables``."""


class C3D:
    """An opened C3D file. ``to_dict()`` is ``gaitkit c3d-info --format json``'s entry
    for it (processor, rates, labels, events, every parameter, warnings);
    ``parameters`` (group → name → value), ``header`` (every header field),
    ``point_labels``, ``points`` (frames × points × 3, NaN where missing),
    ``point_rate`` (Hz), ``analog_labels``, ``analogs`` (samples × channels, scaled),
    ``analog_rate`` (Hz), ``events``."""

    def __init__(self, raw: tuple):
        info, header, points, frames, n, analogs, samples, channels = raw
        self._info: Dict[str, Any] = json.loads(info)
        self.path: str = self._info["file"]
        self.header: Dict[str, Any] = json.loads(header)
        self.parameters: Dict[str, Dict[str, Any]] = self._info["parameters"]
        self.point_rate: float = self._info["point_rate_hz"]
        self.first_frame: int = self._info["first_frame"]
        self.point_labels: List[str] = list(self._info["points"])
        self.points: np.ndarray = np.frombuffer(points, dtype=np.float64).reshape(frames, n, 3).copy()
        self.analog_rate: float = self._info["analog_rate_hz"]
        self.analog_labels: List[str] = list(self._info["analogs"])
        self.analogs: np.ndarray = np.frombuffer(analogs, dtype=np.float64).reshape(samples, channels).copy()
        self.events: List[Dict[str, Any]] = list(self._info["events"])
        self.warnings: List[str] = list(self._info["warnings"])

    def to_dict(self) -> Dict[str, Any]:
        """The CLI's ``c3d-info --format json`` entry for this file (a fresh copy)."""
        return json.loads(json.dumps(self._info))

    def point(self, label: str) -> np.ndarray:
        """The samples of one point (frames × 3)."""
        return self.points[:, self.point_labels.index(label), :]

    def analog(self, label: str) -> np.ndarray:
        """One analog channel."""
        return self.analogs[:, self.analog_labels.index(label)]

    def __repr__(self) -> str:
        return (
            f"<pygaitkit.C3D {os.path.basename(self.path)}: {self.points.shape[0]} frames at "
            f"{self.point_rate:g} Hz, {len(self.point_labels)} points, "
            f"{len(self.analog_labels)} analog channels at {self.analog_rate:g} Hz>"
        )


# ------------------------------------------------------------------------ functions

Table = Any  # a path, a polars or a pandas DataFrame


def cohort(legs: Any = None, kinematics: Any = None, study: Optional[PathLike] = None, **criteria: Any) -> Cohort:
    """Apply the study's criteria (default: the paper's study, brunner2008) with
    ``criteria`` on top: the cohort flow, as ``gaitkit cohort``."""
    with _Inputs(legs, kinematics) as i:
        return Cohort(_native.cohort(_study(study), i.legs, i.kinematics, _criteria(criteria)))


def params(
    legs: Any = None,
    kinematics: Any = None,
    study: Optional[PathLike] = None,
    *,
    windows: Iterable[str] = (),
    **criteria: Any,
) -> pl.DataFrame:
    """The per-leg parameters of the included legs, one row per leg, as ``gaitkit
    params`` writes them; ``windows`` adds windows ``"NAME=START:END"`` (% of cycle)."""
    with _Inputs(legs, kinematics) as i:
        raw = _native.params(_study(study), i.legs, i.kinematics, _criteria(criteria), list(windows))
    return pl.read_csv(io.BytesIO(raw), infer_schema_length=None)


def _list(v: Union[None, str, Iterable[str]]) -> List[str]:
    if v is None:
        return []
    if isinstance(v, str):
        return [x for x in v.split(",")]
    return [str(x) for x in v]


def analyze(
    legs: Any = None,
    kinematics: Any = None,
    study: Optional[PathLike] = None,
    *,
    x: Union[None, str, Sequence[str]] = None,
    y: Union[None, str, Sequence[str]] = None,
    windows: Union[None, str, Sequence[str]] = None,
    window: Union[None, str, Sequence[str]] = None,
    groups: Union[None, str, Sequence[str]] = None,
    compare: Union[None, str, Sequence[str]] = None,
    welch: bool = False,
    spearman_p: Optional[str] = None,
    permutations: Optional[int] = None,
    seed: Optional[int] = None,
    adjust: Optional[str] = None,
    unit: Optional[str] = None,
    **criteria: Any,
) -> Analysis:
    """Descriptives, the study's correlations and comparisons, as ``gaitkit
    analyze``.

    The analysis settings are the CLI's flags as keyword arguments, applied over the
    study's by the same library function: ``x``, ``y`` (parameters of the
    correlations), ``windows`` (their windows), ``window`` (extra windows
    ``"NAME=START:END"``), ``groups`` (one or two), ``compare`` (``"PARAM@WINDOW"``
    comparisons replacing the study's), ``welch``, ``spearman_p`` (``"auto"``, ``"t"``,
    ``"exact"``), ``permutations`` and ``seed`` (of an exact p), ``adjust`` (``"none"``,
    ``"holm"``, ``"bh"``), ``unit`` (``"leg"``, ``"patient"``). Lists may be given as
    sequences or comma-separated strings. Other keyword arguments are criteria
    sections."""
    options: Dict[str, Any] = {
        "x": _list(x),
        "y": _list(y),
        "windows": _list(windows),
        "window": _list(window),
        "groups": _list(groups),
        "compare": _list(compare),
        "welch": bool(welch),
        "spearman_p": spearman_p,
        "permutations": permutations,
        "seed": seed,
        "adjust": adjust,
        "unit": unit,
    }
    with _Inputs(legs, kinematics) as i:
        return Analysis(
            _native.analyze(_study(study), i.legs, i.kinematics, _criteria(criteria), json.dumps(options))
        )


def curves(
    legs: Any = None,
    kinematics: Any = None,
    study: Optional[PathLike] = None,
    *,
    variables: Optional[Sequence[str]] = None,
    groups: Optional[Sequence[str]] = None,
    condition: Optional[str] = None,
    alpha: float = 0.05,
    welch: bool = False,
    unit: str = "leg",
    **criteria: Any,
) -> Curves:
    """The pointwise comparison of two groups over the gait cycle (the paper's Fig. 3),
    as ``gaitkit curves``: each group's mean and SEM, the t-test at each % of the
    cycle, as NumPy arrays per variable."""
    options = {
        "variables": list(variables or []),
        "groups": list(groups or []),
        "condition": condition,
        "alpha": alpha,
        "welch": welch,
        "unit": unit,
    }
    with _Inputs(legs, kinematics) as i:
        return Curves(
            _native.curves(_study(study), i.legs, i.kinematics, _criteria(criteria), json.dumps(options))
        )


def simulate(
    posture_set: str = "equinus",
    muscle: str = "all",
    *,
    posture: str = "all",
    side: str = "R",
    set: Optional[Mapping[str, Any]] = None,
    postures: Optional[PathLike] = None,
    report: bool = False,
) -> Any:
    """Run the triceps-surae model (Brunner et al. 2008) from each posture of
    ``posture_set`` with ``muscle`` (soleus, gastrocnemius, both or all), parameters
    overridden by ``set={name: value}``: a DataFrame of the runs, or with
    ``report=True`` the :class:`Simulation` (``.to_dict()`` = ``gaitkit simulate
    --format json``). Ctrl-C stops it between runs."""
    raw = _native.simulate(
        posture_set,
        muscle,
        posture,
        side,
        _sets(set),
        None if postures is None else os.fspath(postures),
    )
    sim = Simulation(raw)
    return sim if report else sim.runs


def summary(
    legs: Any = None,
    kinematics: Any = None,
    study: Optional[PathLike] = None,
    *,
    posture_set: str = "equinus",
    set: Optional[Mapping[str, Any]] = None,
    postures: Optional[PathLike] = None,
    **criteria: Any,
) -> Summary:
    """The model beside the clinic, as ``gaitkit summary``."""
    with _Inputs(legs, kinematics) as i:
        raw = _native.summary(
            _study(study),
            i.legs,
            i.kinematics,
            _criteria(criteria),
            posture_set,
            _sets(set),
            None if postures is None else os.fspath(postures),
        )
    return Summary(raw)


def read_c3d(path: PathLike) -> C3D:
    """Open a C3D file: header, parameters, points and analogs as NumPy arrays."""
    return C3D(_native.read_c3d(os.fspath(path)))


def import_c3d(
    inputs: Union[PathLike, Sequence[PathLike]],
    *,
    patient: Optional[str] = None,
    visit_date: Optional[str] = None,
) -> pl.DataFrame:
    """Plug-in Gait C3D files (or directories searched for ``*.c3d``) → gaitkit's
    kinematics table, as ``gaitkit import-c3d --strict --out`` writes it; a file that
    cannot be read raises :class:`InputError`."""
    items = [inputs] if isinstance(inputs, (str, os.PathLike)) else list(inputs)
    raw = _native.import_c3d([os.fspath(p) for p in items], patient, visit_date)
    return pl.read_csv(io.BytesIO(raw), infer_schema_length=None)

# Model, C3D and pages (pygaitkit.model, .c3d, .pages): exported below.
from .model import Model  # noqa: E402
from .c3d import C3d, C3dImport, EmgMerge, import_c3d, merge_emg  # noqa: E402

__all__ += ["Model", "C3d", "C3dImport", "EmgMerge", "import_c3d", "merge_emg"]

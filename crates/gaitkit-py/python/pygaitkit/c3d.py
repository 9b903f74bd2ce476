"""C3D files: :class:`C3d` (one file's samples as NumPy arrays), :func:`import_c3d`
(gaitkit's tables from Plug-in Gait trials, as ``gaitkit import-c3d``) and
:func:`merge_emg` (the EMG fragment into a legs table, as ``gaitkit legs merge``).

The arrays follow ezc3d's conventions where it has one, with frames first as NumPy
users index them: ``points`` is frames × points × 3 (in ``point_unit``, mm for
Vicon's files; NaN where the sample is invalid, i.e. its residual is negative),
``residuals`` frames × points as stored (−1 marks an invalid sample), ``analogs``
samples × channels, scaled (ANALOG:SCALE, GEN_SCALE, OFFSET applied).
"""

from __future__ import annotations

import html
import json
import os
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np
import polars as pl

from . import _native

__all__ = ["C3d", "C3dImport", "EmgMerge", "import_c3d", "merge_emg"]

PathLike = Union[str, "os.PathLike[str]"]

# The tables' key columns: identifiers, read as text whatever they look like
# (a patient id "0012" stays "0012").


def _array(raw: bytes, *shape: int) -> np.ndarray:
    # A writable array of its own (np.frombuffer alone would be a read-only view).
    return np.frombuffer(raw, dtype=np.float64).reshape(shape).copy()


class C3d:
    """An opened C3D file.

    ``points`` (frames × points × 3, NaN where invalid), ``point_labels``,
    ``point_rate`` (Hz), ``point_unit``, ``residuals`` (frames × points),
    ``first_frame``; ``analogs`` (samples × channels), ``analog_labels``,
    ``analog_units``, ``analog_rate`` (Hz); ``events`` (a DataFrame: context, label,
    time_s, frame); ``parameters`` (group → parameter → value, as ``gaitkit c3d-info
    --format json`` gives them); ``header`` (every header field); ``warnings``.
    ``to_dict()`` is ``c3d-info``'s JSON entry for the file."""

    def __init__(self, path: PathLike):
        (text, header, points, residuals, frames, n, analogs, samples, channels, units) = (
            _native.read_c3d(os.fspath(path))
        )
        # c3d-info's JSON text: its 32-bit parameters as the decimals the CLI prints.
        info = json.loads(text)
        self._info: Dict[str, Any] = info
        self.path: str = info["file"]
        self.header: Dict[str, Any] = header
        self.parameters: Dict[str, Dict[str, Any]] = info["parameters"]
        self.point_rate: float = info["point_rate_hz"]
        self.first_frame: int = info["first_frame"]
        self.point_labels: List[str] = list(info["points"])
        self.point_unit: Optional[str] = self.parameters.get("POINT", {}).get("UNITS")
        self.points: np.ndarray = _array(points, frames, n, 3)
        self.residuals: np.ndarray = _array(residuals, frames, n)
        self.analog_rate: float = info["analog_rate_hz"]
        self.analog_labels: List[str] = list(info["analogs"])
        self.analog_units: List[str] = list(units)
        self.analogs: np.ndarray = _array(analogs, samples, channels)
        self.events: pl.DataFrame = pl.DataFrame(
            info["events"],
            schema={"context": pl.Utf8, "label": pl.Utf8, "time_s": pl.Float64, "frame": pl.Int64},
        )
        self.warnings: List[str] = list(info["warnings"])

    def to_dict(self) -> Dict[str, Any]:
        """The CLI's ``c3d-info --format json`` entry for this file."""
        return dict(self._info)

    def point(self, label: str) -> np.ndarray:
        """One point's samples (frames × 3)."""
        return self.points[:, self._index(self.point_labels, label, "point"), :]

    def analog(self, label: str) -> np.ndarray:
        """One analog channel's samples."""
        return self.analogs[:, self._index(self.analog_labels, label, "analog channel")]

    @staticmethod
    def _index(labels: List[str], label: str, what: str) -> int:
        try:
            return labels.index(label)
        except ValueError:
            raise KeyError(f"no {what} {label!r} in the file") from None

    def __repr__(self) -> str:
        return (
            f"<pygaitkit.C3d {os.path.basename(self.path)}: {self.points.shape[0]} frames at "
            f"{self.point_rate:g} Hz, {len(self.point_labels)} points, "
            f"{len(self.analog_labels)} analog channels at {self.analog_rate:g} Hz, "
            f"{self.events.height} events>"
        )

    def _repr_html_(self) -> str:
        rows = [
            ("file", self.path),
            ("frames", f"{self.points.shape[0]} from frame {self.first_frame}, {self.point_rate:g} Hz"),
            ("points", f"{len(self.point_labels)} ({self.point_unit or 'unit not given'})"),
            ("analog channels", f"{len(self.analog_labels)}, {self.analog_rate:g} Hz"),
            ("events", str(self.events.height)),
            ("parameter groups", ", ".join(self.parameters)),
        ]
        body = "".join(
            f"<tr><th style='text-align:left'>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>"
            for k, v in rows
        )
        return f"<table>{body}</table>"


class C3dImport:
    """What :func:`import_c3d` read: ``kinematics`` (gaitkit's kinematics table, one
    row per cycle and % of cycle), ``spatiotemporal`` (one row per cycle),
    ``emg`` (the legs-table fragment, with ``emg_gastrocnemius``; else None),
    ``rejected`` (files not read, with ``strict=False``: file, error) and ``files``
    (what ``import-c3d --format json`` reports of each file read)."""

    def __init__(self, raw: Dict[str, Any]):
        # Typed by the library from the columns' names: text stays text.
        self.kinematics: pl.DataFrame = pl.DataFrame(raw["kinematics_table"])
        self.spatiotemporal: pl.DataFrame = pl.DataFrame(raw["spatiotemporal_table"])
        self.emg: Optional[pl.DataFrame] = (
            None if raw["emg_table"] is None else pl.DataFrame(raw["emg_table"])
        )
        self._emg_raw: Optional[bytes] = raw["emg"]
        self.rejected: pl.DataFrame = pl.DataFrame(
            raw["rejected"], schema={"file": pl.Utf8, "error": pl.Utf8}, orient="row"
        )
        self.files: List[Dict[str, Any]] = raw["files"]

    def __repr__(self) -> str:
        return (
            f"<pygaitkit.C3dImport: {len(self.files)} files, {self.kinematics.height} kinematics "
            f"rows, {self.spatiotemporal.height} cycles, {self.rejected.height} rejected>"
        )


def import_c3d(
    files_or_manifest: Union[None, PathLike, Sequence[PathLike]] = None,
    *,
    manifest: Optional[PathLike] = None,
    patient: Optional[str] = None,
    visit_date: Optional[str] = None,
    condition: Optional[str] = None,
    emg_gastrocnemius: Optional[str] = None,
    subject: Optional[str] = None,
    model: Optional[str] = None,
    strict: bool = True,
) -> C3dImport:
    """Plug-in Gait C3D files into gaitkit's tables, as ``gaitkit import-c3d`` with
    the same flags: ``files_or_manifest`` C3D files, folders searched for ``*.c3d``,
    or one manifest CSV (``file`` column, optional ``patient_id``, ``visit_date``,
    ``condition``; docs/c3d.md), also given as ``manifest=``. ``patient``,
    ``visit_date`` (YYYY-MM-DD), ``condition`` apply to every file a manifest row
    does not override; ``emg_gastrocnemius`` (``"R=R_GL,L=L_GL"``) adds the EMG
    fragment; ``subject`` and ``model`` choose among several outputs of a file.
    With ``strict`` (the default) the first file that cannot be read raises
    :class:`InputError`; ``strict=False`` lists it in ``rejected`` and goes on."""
    if files_or_manifest is None:
        items: List[PathLike] = []
    elif isinstance(files_or_manifest, (str, os.PathLike)):
        items = [files_or_manifest]
    else:
        items = list(files_or_manifest)
    paths = [os.fspath(p) for p in items]
    if manifest is None and len(paths) == 1 and paths[0].lower().endswith(".csv"):
        manifest, paths = paths[0], []
    raw = _native.import_c3d(
        paths,
        None if manifest is None else os.fspath(manifest),
        patient,
        visit_date,
        condition,
        emg_gastrocnemius,
        subject,
        model,
        bool(strict),
    )
    return C3dImport(raw)


class EmgMerge:
    """The merged legs table (``legs``, as ``gaitkit legs merge --out`` writes it) and
    what the merge did to each leg (``account``: row, patient_id, side, visit_date,
    [condition,] status, before, after, detail; ``to_dict()`` is the CLI's JSON)."""

    def __init__(self, legs: bytes, account: List[Dict[str, Any]], table: Any):
        self._csv = legs
        self._account = account
        # Typed by the library from the columns' names (a lab's own column, or a
        # yes/no column holding other words, stays text as written).
        self.legs: pl.DataFrame = pl.DataFrame(table)
        schema: Dict[str, Any] = {"row": pl.Int64, "patient_id": pl.Utf8, "side": pl.Utf8,
                                  "visit_date": pl.Utf8}
        if any("condition" in a for a in account):
            schema["condition"] = pl.Utf8
        schema.update({"status": pl.Utf8, "before": pl.Utf8, "after": pl.Utf8, "detail": pl.Utf8})
        self.account: pl.DataFrame = pl.DataFrame(account, schema=schema)

    def to_csv(self) -> bytes:
        """The merged legs table's CSV, byte for byte the CLI's ``--out`` file."""
        return self._csv

    def to_dict(self) -> List[Dict[str, Any]]:
        """``gaitkit legs merge --format json``'s account."""
        return [dict(a) for a in self._account]

    def __repr__(self) -> str:
        counts = self.account.group_by("status").len().sort("status").iter_rows()
        return f"<pygaitkit.EmgMerge: {self.legs.height} legs; " + ", ".join(
            f"{s} {n}" for s, n in counts
        ) + ">"


def merge_emg(legs: PathLike, emg: PathLike) -> EmgMerge:
    """Sets each leg's ``mg_terminal_swing`` from the EMG fragment ``emg`` (``gaitkit
    import-c3d --emg-out``'s file), every other column of the legs table kept as
    written: ``gaitkit legs merge``, without writing a file."""
    raw, account, table = _native.merge_emg(os.fspath(legs), os.fspath(emg))
    return EmgMerge(raw, account, table)

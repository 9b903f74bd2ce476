"""Type stubs of the Python package `pygaitkit` (see __init__.py for the docs)."""

import os
from typing import Any, Dict, Iterable, List, Literal, Mapping, Optional, Sequence, Union

import numpy as np
import polars as pl

from ._native import Study as Study

PathLike = Union[str, os.PathLike[str]]
#: A path, or a polars/pandas DataFrame or pyarrow table of the file's columns (any
#: object with ``__arrow_c_stream__`` or ``__arrow_c_array__``).
Table = Any
#: Kinematics: one table, or a list of paths, glob patterns or tables.
Tables = Union[Table, Sequence[Table]]

class GaitkitError(Exception):
    """Base class of every gaitkit error."""

class InputError(GaitkitError):
    """A file or DataFrame that cannot be used, and where."""

    file: Optional[str]
    """The file (or ``<legs DataFrame>``, ``<kinematics DataFrame>``…)."""
    row: Optional[int]
    """A file's row as a spreadsheet numbers it (header = 1); a DataFrame's row index (from 0)."""
    column: Optional[str]
    value: Optional[str]

class StudyError(GaitkitError):
    """A study, criteria, window or analysis setting that is not valid."""

    keyword: Optional[str]
    """The keyword argument the error is about (None when none)."""

class ModelError(GaitkitError):
    """A model parameter, posture or simulation that fails."""

class Report:
    def to_dict(self) -> Dict[str, Any]: ...
    @property
    def tables(self) -> Dict[str, pl.DataFrame]: ...
    @property
    def titles(self) -> Dict[str, str]: ...
    def _repr_html_(self) -> str: ...

class CohortFlow(Report):
    @property
    def flow(self) -> pl.DataFrame: ...
    @property
    def groups(self) -> pl.DataFrame: ...
    @property
    def removed(self) -> pl.DataFrame: ...

class Analysis(Report):
    @property
    def descriptives(self) -> pl.DataFrame: ...
    @property
    def correlations(self) -> pl.DataFrame: ...
    @property
    def comparisons(self) -> pl.DataFrame: ...
    @property
    def removed(self) -> pl.DataFrame: ...
    @property
    def skipped(self) -> pl.DataFrame: ...

class Summary(Report):
    @property
    def rows(self) -> pl.DataFrame: ...

class Curve:
    variable: str
    unit: str
    info: Dict[str, Any]
    arrays: Dict[str, np.ndarray]
    spm: Optional[Dict[str, Any]]
    ci: Optional[Dict[str, Any]]
    @property
    def spm_t(self) -> Optional[np.ndarray]: ...
    @property
    def threshold(self) -> Optional[float]: ...
    @property
    def clusters(self) -> List[Dict[str, Any]]: ...
    pct: np.ndarray
    n_a: np.ndarray
    mean_a: np.ndarray
    sem_a: np.ndarray
    n_b: np.ndarray
    mean_b: np.ndarray
    sem_b: np.ndarray
    t: np.ndarray
    df: np.ndarray
    p: np.ndarray
    significant: np.ndarray
    def __getattr__(self, name: str) -> np.ndarray: ...

class Design:
    info: Dict[str, Any]
    design: str
    stat: str
    variables: List[str]
    groups: List[str]
    conditions: List[str]
    effect: Optional[str]
    n: int
    z: Optional[np.ndarray]
    threshold: Optional[float]
    df: Optional[List[float]]
    fwhm: Optional[float]
    resels: Optional[List[float]]
    alpha: float
    inference: str
    permutations: Optional[int]
    clusters: List[Dict[str, Any]]
    reason: Optional[str]
    warning: Optional[Dict[str, Any]]
    spm: Dict[str, Any]
    ci: Optional[Dict[str, Any]]
    normality: Optional[Dict[str, Any]]
    figure_name: Optional[str]
    def __init__(
        self, info: Dict[str, Any], figure_name: Optional[str] = None, figure: Optional[str] = None
    ) -> None: ...
    def svg(self) -> Optional[str]: ...
    def _repr_svg_(self) -> Optional[str]: ...

class Curves(Report):
    @property
    def variables(self) -> Dict[str, Curve]: ...
    @property
    def designs(self) -> List[Design]: ...
    @property
    def design_table(self) -> pl.DataFrame: ...
    @property
    def design_clusters(self) -> pl.DataFrame: ...
    @property
    def design_samples(self) -> pl.DataFrame: ...
    def __getitem__(self, variable: str) -> Curve: ...
    @property
    def samples(self) -> pl.DataFrame: ...
    @property
    def toe_off(self) -> pl.DataFrame: ...
    @property
    def figure(self) -> str: ...
    @property
    def figures(self) -> Dict[str, str]: ...
    def _repr_svg_(self) -> str: ...

class Cohort:
    def __init__(
        self,
        legs: Optional[Table] = None,
        kinematics: Optional[Tables] = None,
        *,
        study: Union[None, Study, PathLike] = None,
        spatiotemporal: Optional[Table] = None,
        gdi_controls: Optional[PathLike] = None,
        gdi_basis: Optional[PathLike] = None,
        **criteria: Any,
    ) -> None: ...
    @property
    def study(self) -> Study: ...
    @property
    def cohort(self) -> CohortFlow: ...
    @property
    def flow(self) -> pl.DataFrame: ...
    @property
    def groups(self) -> pl.DataFrame: ...
    @property
    def removed(self) -> pl.DataFrame: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def params(
        self,
        windows: Union[str, Iterable[str]] = (),
        *,
        measure: Union[str, Iterable[str]] = (),
        gdi_controls: Optional[PathLike] = None,
        gdi_basis: Optional[PathLike] = None,
    ) -> pl.DataFrame: ...
    def analyze(
        self,
        *,
        gdi_controls: Optional[PathLike] = None,
        gdi_basis: Optional[PathLike] = None,
        x: Union[None, str, Sequence[str]] = None,
        y: Union[None, str, Sequence[str]] = None,
        windows: Union[None, str, Sequence[str]] = None,
        window: Union[None, str, Sequence[str]] = None,
        groups: Union[None, str, Sequence[str]] = None,
        compare: Union[None, str, Sequence[str]] = None,
        welch: bool = False,
        spearman_p: Optional[Literal["auto", "t", "exact"]] = None,
        permutations: Optional[int] = None,
        seed: Optional[int] = None,
        adjust: Optional[Literal["none", "holm", "bh"]] = None,
        unit: Optional[Literal["leg", "patient"]] = None,
    ) -> Analysis: ...
    def curves(
        self,
        method: Literal["spm", "spm-perm", "pointwise"] = "spm",
        *,
        variables: Union[None, str, Sequence[str]] = None,
        groups: Union[None, str, Sequence[str]] = None,
        condition: Optional[str] = None,
        alpha: float = 0.05,
        welch: bool = False,
        unit: Literal["leg", "patient"] = "leg",
        one_tailed: bool = False,
        regress_on: Optional[str] = None,
        permutations: int = ...,
        seed: int = ...,
    ) -> Curves: ...
    def summary(
        self,
        posture_set: str = "equinus",
        *,
        set: Optional[Mapping[str, Any]] = None,
        postures: Optional[PathLike] = None,
    ) -> Summary: ...
    def patient(self, patient_id: str, **options: Any) -> Any: ...
    def report(self, **options: Any) -> str: ...
    def _repr_html_(self) -> str: ...

# Model, C3D and pages (pygaitkit.model, .c3d, .pages): exported below.
from .model import Model as Model, sensitivity_figure as sensitivity_figure
from .c3d import C3d as C3d, C3dImport as C3dImport, EmgMerge as EmgMerge
from .c3d import import_c3d as import_c3d, merge_emg as merge_emg
from .pages import Figure as Figure, PatientReport as PatientReport

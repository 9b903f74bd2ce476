"""Type stubs of the Python package `pygaitkit` (see __init__.py for the docs)."""

import os
from typing import Any, Dict, Iterable, List, Literal, Mapping, Optional, Sequence, Union, overload

import numpy as np
import pandas
import polars as pl

PathLike = Union[str, os.PathLike[str]]
#: A CSV path, or a polars or pandas DataFrame of the file's columns.
Table = Union[PathLike, pl.DataFrame, pandas.DataFrame]
#: Kinematics: one table, or a list of paths, glob patterns or DataFrames.
Tables = Union[Table, Sequence[Table]]
Muscle = Literal["soleus", "gastrocnemius", "both", "all"]

class GaitkitError(Exception):
    """Base class of every gaitkit error."""

class InputError(GaitkitError):
    """A file or DataFrame that cannot be used, and where."""

    file: Optional[str]
    """The file (or ``<legs DataFrame>``, ``<kinematics DataFrame>``)."""
    row: Optional[int]
    """The row as a spreadsheet numbers it: header = 1, first data row = 2."""
    column: Optional[str]
    value: Optional[str]

class StudyError(GaitkitError):
    """A study, criteria, window or analysis setting that is not valid."""

class ModelError(GaitkitError):
    """A model parameter, posture or simulation that fails."""

class Report:
    tables: Dict[str, pl.DataFrame]
    titles: Dict[str, str]
    def to_dict(self) -> Dict[str, Any]: ...

class Cohort(Report):
    @property
    def flow(self) -> pl.DataFrame: ...
    @property
    def groups(self) -> pl.DataFrame: ...
    @property
    def removed(self) -> pl.DataFrame: ...

class Analysis(Report):
    @property
    def cohort(self) -> Cohort: ...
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

class Curve:
    variable: str
    unit: str
    info: Dict[str, Any]
    arrays: Dict[str, np.ndarray]
    spm: Optional[Dict[str, Any]]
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

class Curves(Report):
    @property
    def variables(self) -> Dict[str, Curve]: ...
    @property
    def samples(self) -> pl.DataFrame: ...
    @property
    def toe_off(self) -> pl.DataFrame: ...

class Simulation(Report):
    @property
    def runs(self) -> pl.DataFrame: ...
    @property
    def claims(self) -> Optional[pl.DataFrame]: ...
    @property
    def parameters(self) -> Dict[str, Any]: ...

class Summary(Report): ...

class C3D:
    path: str
    header: Dict[str, Any]
    parameters: Dict[str, Dict[str, Any]]
    point_rate: float
    first_frame: int
    point_labels: List[str]
    points: np.ndarray
    """frames × points × 3, NaN where missing."""
    analog_rate: float
    analog_labels: List[str]
    analogs: np.ndarray
    """samples × channels, scaled."""
    events: List[Dict[str, Any]]
    warnings: List[str]
    def to_dict(self) -> Dict[str, Any]: ...
    def point(self, label: str) -> np.ndarray: ...
    def analog(self, label: str) -> np.ndarray: ...

def cohort(
    legs: Optional[Table] = None,
    kinematics: Optional[Tables] = None,
    study: Optional[PathLike] = None,
    **criteria: Any,
) -> Cohort: ...
def params(
    legs: Optional[Table] = None,
    kinematics: Optional[Tables] = None,
    study: Optional[PathLike] = None,
    *,
    windows: Iterable[str] = (),
    **criteria: Any,
) -> pl.DataFrame: ...
def analyze(
    legs: Optional[Table] = None,
    kinematics: Optional[Tables] = None,
    study: Optional[PathLike] = None,
    *,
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
    **criteria: Any,
) -> Analysis: ...
def curves(
    legs: Optional[Table] = None,
    kinematics: Optional[Tables] = None,
    study: Optional[PathLike] = None,
    *,
    variables: Optional[Sequence[str]] = None,
    groups: Optional[Sequence[str]] = None,
    condition: Optional[str] = None,
    alpha: float = 0.05,
    welch: bool = False,
    unit: Literal["leg", "patient"] = "leg",
    **criteria: Any,
) -> Curves: ...
@overload
def simulate(
    posture_set: str = "equinus",
    muscle: Muscle = "all",
    *,
    posture: str = "all",
    side: Literal["R", "L"] = "R",
    set: Optional[Mapping[str, Any]] = None,
    postures: Optional[PathLike] = None,
    report: Literal[False] = False,
) -> pl.DataFrame: ...
@overload
def simulate(
    posture_set: str = "equinus",
    muscle: Muscle = "all",
    *,
    posture: str = "all",
    side: Literal["R", "L"] = "R",
    set: Optional[Mapping[str, Any]] = None,
    postures: Optional[PathLike] = None,
    report: Literal[True],
) -> Simulation: ...
def summary(
    legs: Optional[Table] = None,
    kinematics: Optional[Tables] = None,
    study: Optional[PathLike] = None,
    *,
    posture_set: str = "equinus",
    set: Optional[Mapping[str, Any]] = None,
    postures: Optional[PathLike] = None,
    **criteria: Any,
) -> Summary: ...
def read_c3d(path: PathLike) -> C3D: ...
def import_c3d(
    inputs: Union[PathLike, Sequence[PathLike]],
    *,
    patient: Optional[str] = None,
    visit_date: Optional[str] = None,
) -> pl.DataFrame: ...

"""The native half of `pygaitkit` (Rust, PyO3): the library types behind the Python
objects. Use the classes of `pygaitkit`, not these."""

import os
from typing import Any, Dict, List, Optional, Tuple, Union

PathLike = Union[str, os.PathLike[str]]

class GaitkitError(Exception): ...

class InputError(GaitkitError):
    file: Optional[str]
    row: Optional[int]
    column: Optional[str]
    value: Optional[str]

class StudyError(GaitkitError):
    keyword: Optional[str]

class ModelError(GaitkitError): ...

class Study:
    @staticmethod
    def load(path: PathLike) -> "Study": ...
    @staticmethod
    def brunner2008() -> "Study": ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> Optional[str]: ...
    @property
    def path(self) -> Optional[os.PathLike[str]]: ...
    @property
    def groups(self) -> List[str]: ...
    @property
    def conditions(self) -> List[str]: ...
    @property
    def windows(self) -> List[str]: ...
    @property
    def criteria(self) -> Dict[str, Any]: ...

class ArrowTable:
    """A report table exported through the Arrow PyCapsule interface."""
    def __arrow_c_stream__(self, requested_schema: Any = None) -> Any: ...
    @property
    def num_rows(self) -> int: ...

class Report:
    @property
    def kind(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def get(self, key: str) -> Any: ...
    def table_names(self) -> List[str]: ...
    def title(self, name: str) -> Optional[str]: ...
    def arrow(self, name: str) -> Optional[ArrowTable]: ...
    def variables(self) -> List[str]: ...
    def samples(
        self, variable: str
    ) -> Optional[Tuple[List[Tuple[str, List[Optional[float]]]], List[Tuple[str, List[bool]]]]]: ...
    def svg(self) -> Optional[str]: ...

class Cohort:
    def __init__(
        self,
        legs: Any,
        kinematics: List[Any],
        study: Union[None, Study, PathLike] = None,
        spatiotemporal: Any = None,
        criteria: Optional[Dict[str, Any]] = None,
        gdi_controls: Optional[str] = None,
        gdi_basis: Optional[str] = None,
    ) -> None: ...
    @property
    def study(self) -> Study: ...
    @property
    def data(self) -> Dict[str, Any]: ...
    @property
    def counts(self) -> Tuple[int, int]: ...
    @property
    def shipped_sample(self) -> bool: ...
    def flow(self) -> Report: ...
    def params(
        self,
        windows: List[str] = ...,
        measure: List[str] = ...,
        gdi_controls: Optional[str] = None,
        gdi_basis: Optional[str] = None,
    ) -> ArrowTable: ...
    def analyze(
        self,
        gdi_controls: Optional[str] = None,
        gdi_basis: Optional[str] = None,
        **settings: Any,
    ) -> Report: ...
    def curves(self, **settings: Any) -> Report: ...
    def summary(
        self, posture_set: str = "equinus", set: List[Tuple[str, str]] = ..., postures: Optional[PathLike] = None
    ) -> Report: ...

# Model, C3D and pages (src/model.rs, c3d.rs, pages.rs).

class Model:
    def __init__(self, set: List[Tuple[str, str]], postures: Optional[str] = None) -> None: ...
    @property
    def overrides_text(self) -> List[str]: ...
    def parameters(self) -> Dict[str, Any]: ...
    def simulate(
        self, posture_set: str, muscle: str, posture: str, side: str
    ) -> Tuple[Dict[str, List[Any]], Dict[str, Any]]: ...
    def sticks(self, posture_set: str, side: str) -> List[Tuple[str, str]]: ...
    def sensitivity_rows(
        self, samples: int, design: str, posture_set: Optional[str], ranges: Optional[str]
    ) -> int: ...
    def sensitivity(
        self, samples: int, seed: int, design: str, posture_set: Optional[str],
        ranges: Optional[str], threads: Optional[int],
    ) -> str: ...
    def sensitivity_shard(
        self, samples: int, seed: int, design: str, posture_set: Optional[str],
        ranges: Optional[str], threads: Optional[int], shard: str,
    ) -> str: ...

def sensitivity_merge(slices: List[str]) -> str: ...
def sensitivity_figure(report: str) -> Optional[str]: ...
def read_c3d(
    path: str,
) -> Tuple[str, Dict[str, Any], bytes, bytes, int, int, bytes, int, int, List[str]]: ...
def import_c3d(
    inputs: List[str],
    manifest: Optional[str],
    patient: Optional[str],
    visit_date: Optional[str],
    condition: Optional[str],
    emg_gastrocnemius: Optional[str],
    subject: Optional[str],
    model: Optional[str],
    strict: bool,
) -> Dict[str, Any]: ...
def merge_emg(legs: str, emg: str) -> Tuple[bytes, List[Dict[str, Any]], ArrowTable]: ...
def patient_page(
    cohort: Cohort,
    patient: str,
    visits: List[str],
    conditions: List[str],
    normative: Optional[str],
    speed: Optional[str],
    spatiotemporal: Optional[str],
    trials: bool,
    gdi_controls: Optional[str] = None,
    gdi_basis: Optional[str] = None,
) -> Tuple[str, Dict[str, List[Any]], str]: ...
def report_page(
    cohort: Cohort,
    alpha: float,
    method: str,
    posture_set: str,
    side: str,
    sensitivity: Optional[str],
    normative: Optional[str],
    speed: Optional[str],
    signs: str,
) -> str: ...

def write_text(path: str, text: str) -> None: ...

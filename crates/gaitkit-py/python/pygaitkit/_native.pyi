"""The native half of `pygaitkit` (Rust): JSON texts and CSV bytes that __init__.py
turns into reports and DataFrames. Use the functions of `pygaitkit`, not these."""

from typing import Any, Dict, List, Optional, Tuple

class GaitkitError(Exception): ...
class InputError(GaitkitError):
    file: Optional[str]
    row: Optional[int]
    column: Optional[str]
    value: Optional[str]
class StudyError(GaitkitError): ...
class ModelError(GaitkitError): ...

def cohort(study: Optional[str], legs: Optional[str], kinematics: List[str], criteria: Optional[str]) -> str: ...
def params(
    study: Optional[str], legs: Optional[str], kinematics: List[str], criteria: Optional[str], windows: List[str]
) -> bytes: ...
def analyze(
    study: Optional[str], legs: Optional[str], kinematics: List[str], criteria: Optional[str], options: str
) -> str: ...
def curves(
    study: Optional[str], legs: Optional[str], kinematics: List[str], criteria: Optional[str], options: str
) -> str: ...
def summary(
    study: Optional[str],
    legs: Optional[str],
    kinematics: List[str],
    criteria: Optional[str],
    posture_set: str,
    set: List[Tuple[str, str]],
    postures: Optional[str],
) -> str: ...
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
def merge_emg(legs: str, emg: str) -> Tuple[bytes, List[Dict[str, Any]]]: ...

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
def simulate(
    posture_set: str, muscle: str, posture: str, side: str, set: List[Tuple[str, str]], postures: Optional[str]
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
def read_c3d(path: str) -> Tuple[str, str, bytes, int, int, bytes, int, int]: ...
def import_c3d(inputs: List[str], patient: Optional[str], visit_date: Optional[str]) -> bytes: ...

"""pygaitkit: clinical gait analysis from Python, DataFrames in and out.

The objects hold gaitkit's Rust library types (no CLI process): the same study,
criteria, statistics, figures and model as the ``gaitkit`` command line, with the
same numbers.

- :class:`Study`: ``Study.load(path)``, ``Study.brunner2008()``.
- :class:`Cohort`: ``Cohort(legs, kinematics, *, study=None, spatiotemporal=None,
  **criteria)``: the data read once, from paths, polars or pandas DataFrames or
  pyarrow tables (through the Arrow C data interface: no temporary files); then
  ``.flow``, ``.removed``, ``.params()``, ``.analyze(**settings) -> Analysis``,
  ``.curves(method="spm", **settings) -> Curves``, ``.summary() -> Summary``,
  ``.patient(patient_id) -> PatientReport``, ``.report() -> str`` (HTML).
- :class:`Analysis`: ``.descriptives``, ``.correlations``, ``.comparisons``
  (polars DataFrames, typed columns, units in the headers), ``.to_dict()`` (the
  CLI's ``--format json``).
- :class:`Curves`: per variable NumPy arrays (means, SDs, t, SPM threshold,
  clusters) and the figure as SVG.

Tables show as HTML in Jupyter, figures as SVG. Errors raise :class:`InputError`
(``.file``, ``.row``, ``.column``, ``.value``), :class:`StudyError` (``.keyword``)
or :class:`ModelError`, all :class:`GaitkitError`; an unknown keyword argument is a
``TypeError`` naming it. Long calls release the GIL and stop on Ctrl-C.
"""

from __future__ import annotations

from .analysis import Analysis, CohortFlow, Report, Summary
from .cohort import Cohort
from .curves import Curve, Curves, Design
from .errors import GaitkitError, InputError, ModelError, StudyError
from .study import Study

__all__ = [
    "GaitkitError",
    "InputError",
    "StudyError",
    "ModelError",
    "Study",
    "Cohort",
    "CohortFlow",
    "Report",
    "Analysis",
    "Curves",
    "Curve",
    "Design",
    "Summary",
]

# Model, C3D and pages (pygaitkit.model, .c3d, .pages): exported below.
from .model import Model, sensitivity_figure  # noqa: E402
from .c3d import C3d, C3dImport, EmgMerge, import_c3d, merge_emg  # noqa: E402

__all__ += ["Model", "sensitivity_figure", "C3d", "C3dImport", "EmgMerge", "import_c3d", "merge_emg"]
from .pages import Figure, PatientReport  # noqa: E402

__all__ += ["PatientReport", "Figure"]

"""The exceptions every pygaitkit call raises (defined by the native half).

- :class:`GaitkitError`: the base of them all.
- :class:`InputError`: a file or DataFrame that cannot be used. ``.file`` names it
  (a DataFrame as ``<legs DataFrame>``, ``<kinematics DataFrame>``,
  ``<kinematics DataFrame 1>`` …), ``.row``, ``.column`` and ``.value`` say where
  (None when not known). A file's ``.row`` is the row as a spreadsheet numbers it
  (the header is row 1); a DataFrame's is its own row index, from 0.
- :class:`StudyError`: a study, criteria, window or analysis setting that is not
  valid; ``.keyword`` names the keyword argument it is about (None when none).
- :class:`ModelError`: a model parameter, posture or simulation that fails.

A keyword argument that a call does not take raises ``TypeError`` naming it, as
Python's own functions do.
"""

from ._native import GaitkitError, InputError, ModelError, StudyError

__all__ = ["GaitkitError", "InputError", "StudyError", "ModelError"]

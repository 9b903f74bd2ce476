"""A study: its groups, criteria, conditions, windows and analyses (docs/study.md).

``Study.load(path)`` reads a study file (TOML); ``Study.brunner2008()`` is the
paper's. ``.name``, ``.description``, ``.path``, ``.groups``, ``.conditions``,
``.windows`` and ``.criteria`` (the sections of a criteria file, as dicts) describe
it. Give it to :class:`pygaitkit.Cohort` (``study=``), which applies its criteria.
"""

from ._native import Study

__all__ = ["Study"]

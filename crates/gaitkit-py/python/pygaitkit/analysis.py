"""Reports: what a :class:`pygaitkit.Cohort` computes.

Every report has ``.to_dict()`` (the CLI's ``--format json`` for the same inputs),
``.tables`` (the sections of the CLI's text and CSV output, by the names of its
``--csv-dir`` files, as polars DataFrames with typed columns and units in the
headers), ``.titles``, and an HTML view in Jupyter. :class:`Analysis` adds the
descriptives, correlations and comparisons as DataFrames.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional

import polars as pl

from . import _frames

__all__ = ["Report", "Analysis", "Summary", "CohortFlow", "records"]


class Report:
    """A computed report (see the module's docs)."""

    def __init__(self, native: Any):
        self._native = native
        self._tables: Optional[Dict[str, pl.DataFrame]] = None

    def to_dict(self) -> Dict[str, Any]:
        """The CLI's JSON for the same inputs (``gaitkit … --format json``), as
        dicts and lists (a fresh copy on each call)."""
        return self._native.to_dict()

    @property
    def tables(self) -> Dict[str, pl.DataFrame]:
        """Every table of the report by name (the CLI's ``--csv-dir`` file stems),
        in the CLI's order: text stays text (a patient id ``00001`` too), counts are
        UInt64, numbers and p values Float64 at full precision, missing null."""
        if self._tables is None:
            self._tables = {n: self._table(n) for n in self._native.table_names()}
        return dict(self._tables)

    @property
    def titles(self) -> Dict[str, str]:
        """Each table's title, as the CLI's text output heads it."""
        return {n: self._native.title(n) for n in self._native.table_names()}

    def _table(self, name: str) -> pl.DataFrame:
        arrow = self._native.arrow(name)
        if arrow is None:
            raise KeyError(f"this report has no table {name!r} (it has {', '.join(self._native.table_names())})")
        return _frames.frame(arrow)

    def _tables_named(self, prefix: str) -> List[str]:
        return [n for n in self._native.table_names() if n.startswith(prefix)]

    def _repr_html_(self) -> str:
        titles = self.titles
        return "".join(_frames.html_table(df, titles[n]) for n, df in self.tables.items())

    def __repr__(self) -> str:
        return f"<pygaitkit.{type(self).__name__}: tables {', '.join(self._native.table_names())}>"


def records(rows: List[Dict[str, Any]]) -> pl.DataFrame:
    """JSON records (the CLI's, one per row) as a DataFrame: the records' keys as
    columns, in their order, each typed by its Rust field (text String, counts
    Int64, numbers Float64, missing null); nested lists and records (``left_out``…)
    are left to ``to_dict()``."""
    if not rows:
        return pl.DataFrame()
    keys = [k for k, v in rows[0].items() if not isinstance(v, (list, dict))]
    keys = [k for k in keys if not any(isinstance(r.get(k), (list, dict)) for r in rows)]
    return pl.DataFrame([{k: r.get(k) for k in keys} for r in rows], infer_schema_length=None)


class CohortFlow(Report):
    """The cohort flow (``gaitkit cohort``): ``flow`` (legs left after each
    criterion), ``groups`` (patients and legs per group), ``removed`` (one row per
    removed leg, its criterion and reason)."""

    @property
    def flow(self) -> pl.DataFrame:
        return self._table("cohort_flow")

    @property
    def groups(self) -> pl.DataFrame:
        return self._table("cohort_groups")

    @property
    def removed(self) -> pl.DataFrame:
        return self._table("cohort_removed")


class Analysis(Report):
    """Descriptives, correlations and comparisons (``gaitkit analyze``): each a
    DataFrame of the CLI's JSON records, one row per record, the JSON's keys as
    columns (``unit`` names each row's unit), full precision, typed by the Rust
    fields. The CLI's text/CSV tables (units in the headers) are in ``tables``."""

    @property
    def descriptives(self) -> pl.DataFrame:
        """One row per group, parameter and window: n, mean, sd, sem, unit."""
        return records(self._native.get("descriptives"))

    @property
    def correlations(self) -> pl.DataFrame:
        """One row per correlation: rho, its CI, p and p adjusted, n."""
        return records(self._native.get("correlations"))

    @property
    def comparisons(self) -> pl.DataFrame:
        """One row per comparison (unpaired, paired, left–right): means, difference
        and its CI, the test's statistic, df, p, effect size."""
        return records(self._native.get("comparisons"))

    @property
    def skipped(self) -> pl.DataFrame:
        """Analyses the data could not give, and why."""
        return records(self._native.get("skipped") or [])

    @property
    def removed(self) -> pl.DataFrame:
        """The legs the criteria removed, and why."""
        return self._table("cohort_removed")


class Summary(Report):
    """The model beside the clinic (``gaitkit summary``): per proximal variable, the
    model's change, the clinic's correlation and a verdict in words; its sections in
    ``tables``."""

    @property
    def rows(self) -> pl.DataFrame:
        """The verdict table (the first of the summary's tables)."""
        return self._table(self._native.table_names()[0])

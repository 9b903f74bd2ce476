"""Tables across the boundary: DataFrames in as Arrow, report tables out as polars.

Inputs go to the native half through the Arrow PyCapsule interface: a polars
DataFrame or a pyarrow table exports its own buffers (no copy); a pandas DataFrame
goes through pyarrow first (``pyarrow.Table.from_pandas``, without its index). Paths
go as they are. Outputs come back as Arrow tables whose column types the Rust side
chose from the report's cells (text, counts, numbers), imported by polars without a
copy.
"""

from __future__ import annotations

import html
import os
from typing import Any, Iterable, List, Sequence

import polars as pl

from . import _native


def is_pandas(x: Any) -> bool:
    t = type(x)
    return t.__name__ == "DataFrame" and t.__module__.split(".")[0] == "pandas"


def _check_pandas(x: Any, what: str) -> None:
    """A pandas frame gaitkit cannot read, as gaitkit's InputError naming the column:
    a column name given twice (pyarrow would refuse it with its own error), or a
    column name that is not text."""
    from ._native import InputError

    seen = set()
    for i, c in enumerate(x.columns):
        if not isinstance(c, str):
            raise _input_error(
                InputError, what, c, f"{what}, column {i + 1} `{c!r}`: column names must be text"
            )
        if c in seen:
            raise _input_error(
                InputError,
                what,
                c,
                f"{what}, column `{c}`: the column name is given twice; each column once",
            )
        seen.add(c)


def _input_error(cls: Any, what: str, column: Any, message: str) -> Exception:
    e = cls(message)
    e.file, e.row, e.value = what, None, None
    e.column = None if column is None else str(column)
    return e


def table_input(x: Any, what: str = "<DataFrame>") -> Any:
    """A legs/kinematics/spatiotemporal table as the native half takes it: a path
    (``str`` or ``os.PathLike``), or an object exporting Arrow."""
    if x is None or isinstance(x, (str, os.PathLike)):
        return x
    if is_pandas(x):
        _check_pandas(x, what)
        try:
            import pyarrow as pa
        except ImportError as e:  # pragma: no cover - pandas without pyarrow
            raise ImportError(
                "a pandas DataFrame is read through pyarrow: pip install 'pygaitkit[pandas]'"
            ) from e
        try:
            return pa.Table.from_pandas(x, preserve_index=False)
        except (pa.ArrowInvalid, pa.ArrowTypeError, pa.ArrowNotImplementedError) as e:
            raise _pandas_column_error(x, what, pa, e) from None
    if _is_polars(x):
        from ._native import InputError

        for name, dtype in x.schema.items():
            if dtype == pl.Object:
                raise _input_error(
                    InputError,
                    what,
                    name,
                    f"{what}, column `{name}`: a column of Python objects (dtype Object) "
                    "cannot be read; give text, numbers, booleans or dates",
                )
    return x


def _is_polars(x: Any) -> bool:
    return isinstance(x, pl.DataFrame)


def _pandas_column_error(x: Any, what: str, pa: Any, error: Exception) -> Exception:
    """pyarrow's refusal of a pandas frame as gaitkit's InputError naming the first
    column it cannot convert (mixed Python objects, say) and its dtype."""
    from ._native import InputError

    for name in x.columns:
        try:
            pa.array(x[name], from_pandas=True)
        except (pa.ArrowInvalid, pa.ArrowTypeError, pa.ArrowNotImplementedError) as e:
            return _input_error(
                InputError,
                what,
                name,
                f"{what}, column `{name}` (dtype {x[name].dtype}): the column cannot be read "
                f"as one type ({e}); give text, numbers, booleans or dates",
            )
    return _input_error(InputError, what, None, f"{what}: {error}")


def tables_input(x: Any) -> List[Any]:
    """Kinematics: one table, or a list of paths, glob patterns or DataFrames."""
    if x is None:
        return []
    if isinstance(x, (str, os.PathLike)) or is_pandas(x) or hasattr(x, "__arrow_c_stream__") or hasattr(
        x, "__arrow_c_array__"
    ):
        return [table_input(x, "<kinematics DataFrame>")]
    return [table_input(k, f"<kinematics DataFrame {i + 1}>") for i, k in enumerate(x)]


def frame(arrow: Any) -> pl.DataFrame:
    """A native Arrow table as a polars DataFrame (its buffers, not a copy)."""
    return pl.DataFrame(arrow)


def html_table(df: pl.DataFrame, title: str = "", max_rows: int = 60) -> str:
    """A DataFrame as an HTML table for Jupyter (``_repr_html_``): the title as its
    caption, numbers right-aligned at full precision, missing as empty cells; long
    tables cut after ``max_rows`` rows, saying how many there are."""
    head = "".join(f"<th>{html.escape(c)}</th>" for c in df.columns)
    numeric = [dt.is_numeric() for dt in df.dtypes]
    body = []
    for row in df.head(max_rows).iter_rows():
        cells = []
        for v, num in zip(row, numeric):
            text = "" if v is None else html.escape(str(v))
            style = ' style="text-align:right"' if num else ""
            cells.append(f"<td{style}>{text}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    more = ""
    if df.height > max_rows:
        more = f"<p>{max_rows} of {df.height} rows shown.</p>"
    caption = f"<caption>{html.escape(title)}</caption>" if title else ""
    return (
        f'<table class="pygaitkit">{caption}<thead><tr>{head}</tr></thead>'
        f"<tbody>{''.join(body)}</tbody></table>{more}"
    )


def listed(settings: dict, keys: Sequence[str]) -> dict:
    """List settings given as one comma-separated string (as the CLI's flags take
    them: ``y="knee_flexion,hip_adduction"``) split into the list."""
    out = dict(settings)
    for k in keys:
        v = out.get(k)
        if isinstance(v, str):
            out[k] = [x for x in v.split(",")]
        elif v is not None and not isinstance(v, list) and isinstance(v, Iterable):
            out[k] = [str(x) for x in v]
    return out

"""Tables across the Arrow C data interface: what comes in (polars, pyarrow tables
and batches, pandas, any object with the PyCapsule protocol, typed columns) gives
what the file gives; what goes out is typed and imports into polars and pyarrow.

Expected values: the same cohort read from the shipped sample's files (the readers
are the same; a DataFrame is its file's columns), and the CLI's CSV where a table is
compared."""

import os

import pandas as pd
import polars as pl
import pyarrow as pa
import pyarrow.csv  # noqa: F401  (pa.csv)
import pytest

import pygaitkit
from conftest import KINEMATICS, LEGS


@pytest.fixture(scope="module")
def from_files():
    return pygaitkit.Cohort(LEGS, KINEMATICS)


class OnlyCapsules:
    """Nothing but the Arrow PyCapsule protocol: no polars, pandas or pyarrow type
    the package could know."""

    def __init__(self, table):
        self._t = table

    def __arrow_c_stream__(self, requested_schema=None):
        return self._t.__arrow_c_stream__(requested_schema)


def test_any_arrow_pycapsule_exporter_is_read(from_files):
    legs = pa.csv.read_csv(LEGS)
    kin = pa.csv.read_csv(KINEMATICS)
    c = pygaitkit.Cohort(OnlyCapsules(legs), OnlyCapsules(kin))
    assert c.to_dict() == from_files.to_dict()



def test_a_record_batch_through_arrow_c_array(from_files):
    # a pyarrow RecordBatch (and anything with only `__arrow_c_array__` of a struct)
    legs = pa.csv.read_csv(LEGS).combine_chunks().to_batches()[0]
    assert hasattr(legs, "__arrow_c_array__")

    class ArrayOnly:
        def __arrow_c_array__(self, requested_schema=None):
            return legs.__arrow_c_array__(requested_schema)

    c = pygaitkit.Cohort(ArrayOnly(), KINEMATICS)
    assert c.to_dict() == from_files.to_dict()


def test_polars_chunks_and_typed_columns_give_the_file_s_cohort(from_files):
    legs = pl.read_csv(LEGS, try_parse_dates=True)
    assert legs.schema["visit_date"] == pl.Date
    kin = pl.concat([pl.read_csv(KINEMATICS).slice(0, 5000), pl.read_csv(KINEMATICS).slice(5000)], rechunk=False)
    assert kin.n_chunks() > 1
    assert pygaitkit.Cohort(legs, kin).analyze().to_dict() == from_files.analyze().to_dict()
    # categorical text and pandas datetimes, too
    cat = pl.read_csv(LEGS).with_columns(pl.col("diagnosis").cast(pl.Categorical))
    assert pygaitkit.Cohort(cat, kin).to_dict() == from_files.to_dict()
    p = pd.read_csv(LEGS, parse_dates=["visit_date"])
    assert str(p["visit_date"].dtype).startswith("datetime64")
    assert pygaitkit.Cohort(p, KINEMATICS).to_dict() == from_files.to_dict()


def test_a_time_of_day_is_not_a_visit_date():
    p = pd.read_csv(LEGS, parse_dates=["visit_date"])
    p.loc[2, "visit_date"] = p.loc[2, "visit_date"] + pd.Timedelta(hours=9)
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.Cohort(p, KINEMATICS)
    assert (e.value.row, e.value.column) == (2, "visit_date") and "09:00:00" in e.value.value


def test_patient_ids_stay_text(tmp_path):
    # zero-padded ids (as many lab systems write them) are text, never numbers
    legs = pl.read_csv(LEGS, infer_schema_length=0)
    kin = pl.read_csv(KINEMATICS, infer_schema_length=0)
    ids = {p: f"{i:05d}" for i, p in enumerate(legs["patient_id"].unique(maintain_order=True), 1)}
    legs = legs.with_columns(pl.col("patient_id").replace(ids))
    kin = kin.with_columns(pl.col("patient_id").replace(ids))
    c = pygaitkit.Cohort(legs, kin)
    params = c.params()
    assert params.schema["patient_id"] == pl.String
    assert params["patient_id"].str.starts_with("0").all()
    assert c.removed["patient_id"][0].startswith("0")
    assert c.analyze().to_dict()["cohort"]["removed"][0]["patient_id"].startswith("0")


def test_no_temporary_file_is_written(tmp_path, monkeypatch):
    # the old package wrote DataFrames to temporary CSV files; nothing may be written now
    for var in ("TMPDIR", "TEMP", "TMP"):
        monkeypatch.setenv(var, str(tmp_path))
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    pygaitkit.Cohort(pl.read_csv(LEGS), pl.read_csv(KINEMATICS)).analyze()
    assert os.listdir(tmp_path) == []


def test_report_tables_go_out_typed_through_arrow(from_files):
    a = from_files.analyze()
    t = a.tables["correlations"]
    assert t.schema["n"] == pl.UInt64 and t.schema["rho"] == pl.Float64 and t.schema["group"] == pl.String
    # the same native table, imported by pyarrow through the same capsule protocol
    native = a._native.arrow("correlations")
    assert pa.table(native).num_rows == t.height == native.num_rows
    assert pa.table(native).schema.field("rho").type == pa.float64()
    # missing numbers are nulls, not NaN or text
    flow = from_files.flow
    assert flow.schema["removed (legs)"] == pl.UInt64 and flow["removed (legs)"][0] is None


def test_full_precision_numbers_cross_exactly(tmp_path):
    # every float of the DataFrame reaches the readers as the same f64: numbers with
    # 17 significant digits (noise added), written to a file by polars' own writer
    # (shortest round-trip form) and given as the DataFrame, give one analysis.
    import numpy as np

    kin = pl.read_csv(KINEMATICS)
    rng = np.random.default_rng(7)
    num = [c for c, t in kin.schema.items() if t == pl.Float64 and c not in ("foot_off_pct", "pct", "cycle_pct")]
    kin = kin.with_columns([(pl.col(c) + pl.Series(rng.normal(0, 1e-6, kin.height))) for c in num])
    assert any(len(repr(x)) > 15 for x in kin[num[0]].head(20))
    path = tmp_path / "kin.csv"
    kin.write_csv(path)
    assert pygaitkit.Cohort(LEGS, kin).analyze().to_dict() == pygaitkit.Cohort(LEGS, path).analyze().to_dict()


def test_a_column_of_an_unsupported_type_is_an_input_error_naming_it():
    # Expected: gaitkit's InputError naming the frame and the column (never an error
    # from inside polars/pyarrow), for each way a frame comes in.
    legs = pl.read_csv(LEGS, infer_schema_length=0)
    cases = [
        ("visits", legs.with_columns(pl.lit([1, 2]).alias("visits"))),            # list
        ("extra", legs.with_columns(pl.struct(a=pl.lit(1)).alias("extra"))),        # struct
        ("wait", legs.with_columns(pl.duration(days=1).alias("wait"))),             # duration
        ("blob", legs.with_columns(pl.lit(b"\x00").alias("blob"))),                 # binary
        ("obj", legs.with_columns(pl.Series("obj", [object()] * legs.height,
                                            dtype=pl.Object))),                   # Object
        ("visits", legs.with_columns(pl.lit([1, 2]).alias("visits")).to_arrow()),   # pyarrow
    ]
    mixed = pd.read_csv(LEGS, dtype=str)
    mixed["age_years"] = mixed["age_years"].astype(object)
    mixed.loc[0, "age_years"] = 5                                                # int among str
    cases.append(("age_years", mixed))
    for column, frame in cases:
        with pytest.raises(pygaitkit.InputError) as e:
            pygaitkit.Cohort(frame, str(KINEMATICS))
        assert e.value.file == "<legs DataFrame>", (column, e.value.file)
        assert e.value.column == column, (column, str(e.value))
        assert f"`{column}`" in str(e.value), str(e.value)

"""Errors: each library error as a Python exception with where it is; a bad keyword
names the keyword.

Expected values: the cell the test itself spoils (its row, column and value), and the
CLI's message for the same file."""

import polars as pl
import pytest

import pygaitkit
from conftest import KINEMATICS, LEGS, cli


def bad_legs(tmp_path, row=3, value="X"):
    """The sample's legs with the `side` of data row `row` (0-based: the file's
    spreadsheet row row + 2) set to `value`."""
    text = LEGS.read_text().splitlines()
    col = text[0].split(",").index("side")
    cells = text[row + 1].split(",")
    cells[col] = value
    text[row + 1] = ",".join(cells)
    p = tmp_path / "legs.csv"
    p.write_text("\n".join(text) + "\n")
    return p


def test_a_file_s_error_names_file_row_column_value(tmp_path):
    p = bad_legs(tmp_path)
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.Cohort(p, KINEMATICS)
    err = e.value
    # data row 3 is the spreadsheet's row 5 (header = 1)
    assert (err.file, err.row, err.column, err.value) == (str(p), 5, "side", "X")
    # the CLI says the same
    assert str(err) in cli("cohort", "--legs", p, "--kinematics", KINEMATICS, check=False).stderr
    assert isinstance(err, pygaitkit.GaitkitError)


def test_a_dataframe_s_error_names_the_dataframe_and_its_row(tmp_path):
    df = pl.read_csv(bad_legs(tmp_path), infer_schema_length=0)
    assert df["side"][3] == "X"
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.Cohort(df, KINEMATICS)
    assert (e.value.file, e.value.row, e.value.column, e.value.value) == ("<legs DataFrame>", 3, "side", "X")
    assert str(e.value).startswith("<legs DataFrame>, row 3, column `side`, value \"X\": ")


def test_a_kinematics_dataframe_in_a_list_is_named_by_its_place():
    kin = pl.read_csv(KINEMATICS)
    bad = kin.with_columns(pl.when(pl.int_range(pl.len()) == 7).then(pl.lit("Z")).otherwise(pl.col("side")).alias("side"))
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.Cohort(LEGS, [bad.head(10), kin.slice(10)])
    assert e.value.file == "<kinematics DataFrame 0>" and e.value.row == 7 and e.value.column == "side"


def test_a_column_no_table_file_holds_is_an_input_error():
    legs = pl.read_csv(LEGS).with_columns(pl.lit([1, 2]).alias("extra"))
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.Cohort(legs, KINEMATICS)
    assert e.value.column == "extra" and "cannot be read" in str(e.value)
    legs = pl.read_csv(LEGS, infer_schema_length=0)
    legs = legs.with_columns(pl.when(pl.int_range(pl.len()) == 4).then(pl.lit("a\nb")).otherwise(pl.col("diagnosis")).alias("diagnosis"))
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.Cohort(legs, KINEMATICS)
    assert (e.value.row, e.value.column) == (4, "diagnosis") and "line break" in str(e.value)


def test_a_missing_file_is_an_input_error():
    with pytest.raises(pygaitkit.InputError) as e:
        pygaitkit.Cohort("/nonexistent/legs.csv", KINEMATICS)
    assert e.value.file == "/nonexistent/legs.csv" and e.value.row is None


def test_a_bad_setting_names_the_keyword():
    c = pygaitkit.Cohort(LEGS, KINEMATICS)
    with pytest.raises(pygaitkit.StudyError, match=r"windows='terminal_swing': no such window") as e:
        c.analyze(windows="terminal_swing")
    assert e.value.keyword == "windows"
    with pytest.raises(pygaitkit.StudyError, match=r"compare='knee_flexion': `knee_flexion` is the mean over a window: write PARAMETER@WINDOW") as e:
        c.analyze(compare="knee_flexion")
    assert e.value.keyword == "compare"
    with pytest.raises(pygaitkit.StudyError, match=r"unit='hips'") as e:
        c.analyze(unit="hips")
    assert e.value.keyword == "unit"
    with pytest.raises(pygaitkit.StudyError, match="group `nobody` has no included legs"):
        c.curves(groups=["hemiplegia", "nobody"])
    with pytest.raises(pygaitkit.StudyError) as e:
        c.params(windows=["bad=50:10"])
    assert e.value.keyword == "windows" and "bad=50:10" in str(e.value)


def test_an_unknown_keyword_is_a_type_error_naming_it():
    c = pygaitkit.Cohort(LEGS, KINEMATICS)
    with pytest.raises(TypeError, match=r"analyze\(\) got an unexpected keyword argument 'welsh'") as e:
        c.analyze(welsh=True)
    assert "welch" in str(e.value)  # and says the ones it takes
    with pytest.raises(TypeError, match=r"curves\(\) got an unexpected keyword argument 'alhpa'"):
        c.curves(alhpa=0.01)
    with pytest.raises(TypeError, match="summary"):
        c.summary(posture="x")


def test_criteria_errors():
    with pytest.raises(pygaitkit.StudyError, match="unknown criterion `botoxx`"):
        pygaitkit.Cohort(LEGS, KINEMATICS, botoxx={"months": 3})
    with pytest.raises(pygaitkit.StudyError, match="no key `month`"):
        pygaitkit.Cohort(LEGS, KINEMATICS, botox={"month": 3})
    with pytest.raises(pygaitkit.StudyError, match="kinematics") as e:
        pygaitkit.Cohort(LEGS, [])
    assert e.value.keyword == "kinematics"
    with pytest.raises(pygaitkit.StudyError, match=r"\[data\]"):
        pygaitkit.Cohort()
    with pytest.raises(TypeError, match="legs: expected a path"):
        pygaitkit.Cohort(42, KINEMATICS)


def test_model_errors():
    c = pygaitkit.Cohort(LEGS, KINEMATICS)
    with pytest.raises(pygaitkit.ModelError, match="nope"):
        c.summary(set={"nope": 1})
    with pytest.raises(pygaitkit.GaitkitError):
        c.summary("no_such_set")

"""How the objects show: in a terminal (``repr``) and in Jupyter (``_repr_html_``
for tables, ``_repr_svg_`` for figures).

Expected values: the reports' own tables and titles (each table shown, its title as
the caption, every row of a short table), and the CLI's SVG for the figure."""

import xml.etree.ElementTree as ET

import pytest

import pygaitkit
from conftest import KINEMATICS, LEGS


@pytest.fixture(scope="module")
def cohort():
    return pygaitkit.Cohort(LEGS, KINEMATICS)


def test_terminal_reprs(cohort):
    r = repr(cohort)
    assert r.startswith("<pygaitkit.Cohort: study brunner2008, 224 legs of 111 patients in, 129 included")
    assert "hemiplegia 49 legs" in r
    assert repr(cohort.study).startswith("<pygaitkit.Study brunner2008: groups hemiplegia, diplegia")
    assert "descriptives" in repr(cohort.analyze())
    curves = cohort.curves(variables=["hip_flexion"])
    assert repr(curves.variables["hip_flexion"]).startswith("<pygaitkit.Curve hip_flexion (deg): ")


def test_tables_show_as_html_in_jupyter(cohort):
    a = cohort.analyze()
    html = a._repr_html_()
    for name, title in a.titles.items():
        assert f"<caption>{title}</caption>" in html.replace("&#x27;", "'") or title in html
    assert html.count("<table") == len(a.tables)
    flow = cohort._repr_html_()
    # every row of the flow, its counts right-aligned
    assert flow.count("<tr>") >= cohort.flow.height + 1
    assert '<td style="text-align:right">224</td>' in flow
    # a long table is cut, saying so
    removed = pygaitkit.analysis.CohortFlow(cohort._native.flow())
    html = pygaitkit._frames.html_table(removed.removed, "removed", max_rows=5)
    assert html.count("<tr>") == 6 and f"5 of {removed.removed.height} rows shown" in html


def test_curves_show_as_svg(cohort):
    c = cohort.curves(variables=["hip_flexion", "knee_flexion"])
    svg = c._repr_svg_()
    root = ET.fromstring(svg)
    assert root.tag.endswith("svg")
    assert "Hip" in svg and "Knee" in svg

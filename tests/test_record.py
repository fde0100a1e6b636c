"""The record is declared once (sim/record.py): the arrays, the result and the docs follow it."""

import re
from pathlib import Path

import numpy as np

import airshipsim
from airshipsim.sim.record import RECORD_FIELDS, RESULT_VARIABLES, Record, make_record, variables_table

DOCS = Path(__file__).resolve().parents[1] / "docs" / "results.md"


def test_the_docs_variables_table_is_the_declared_one():
    text = DOCS.read_text()
    table = re.search(r"<!-- variables table: begin -->\n(.*?)\n<!-- variables table: end -->", text, re.S)
    assert table is not None, "docs/results.md lost its generated variables table"
    assert table.group(1) == variables_table()


def test_the_record_arrays_follow_the_fields():
    rec = make_record(4, diagnostics=False, actuator=False)
    assert Record._fields == tuple(f.name for f in RECORD_FIELDS)
    for field, array in zip(RECORD_FIELDS, rec):
        rows = 0 if field.kept != "always" else 5
        assert array.shape == ((rows, field.width) if field.width else (rows,)), field.name
        assert np.isnan(array).all()


def test_the_result_has_exactly_the_declared_variables_with_their_units():
    ds = airshipsim.simulate("positioning-actual", simulation__duration=1.0)
    expected = {v.name: v for v in RESULT_VARIABLES if v.kept in ("always", "diagnostics")}
    assert set(ds.data_vars) == set(expected)
    for name, v in expected.items():
        assert ds[name].dims == ("time", *v.dims), name
        assert ds[name].attrs == {"units": v.units, "long_name": v.long_name}, name


def test_actuator_mode_adds_the_actuator_variables_and_diagnostics_off_drops_lyapunov():
    ds = airshipsim.simulate("positioning-actual", simulation__duration=1.0, actuation__mode="actuator",
                             simulation__diagnostics=False)
    names = set(ds.data_vars)
    assert {"actuator_cmd", "actuator", "allocation_error"} <= names
    assert not {"lyapunov", "lyapunov_dot"} & names


def test_derived_variables_agree_with_the_state():
    """The ground velocity in body axes and in NED are the same vector (|u, v, w| = |v_ground|)."""
    ds = airshipsim.simulate("positioning-actual", simulation__duration=5.0)
    body = np.sqrt(ds.u**2 + ds.v**2 + ds.w**2).values
    ned = np.linalg.norm(ds.v_ground.values, axis=1)
    np.testing.assert_allclose(body, ned, rtol=1e-12, atol=1e-12)

"""The record is declared once (sim/record.py): the arrays, the result and the docs follow it."""

import re
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

import airshipsim
from airshipsim.sim.record import RECORD_FIELDS, RESULT_VARIABLES, Record, make_record, variable_attributes, variables_table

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
        width = 0 if field.kept == "added" else field.width  # no sensor added: no columns, two dimensions
        assert array.shape == ((rows, width) if width or field.kept == "added" else (rows,)), field.name
        assert np.isnan(array).all()


def test_the_record_is_one_allocation_its_fields_apart_and_contiguous():
    """One block (so that NumPy's hint for huge pages covers it), each field a C-contiguous view
    of rows of its own: writing one field leaves every other NaN."""
    rec = make_record(50)
    kept = [array for array in rec if array.size]
    assert all(array.flags.c_contiguous and array.base is kept[0].base for array in kept)
    assert kept[0].base.size == sum(array.size for array in rec)
    rec.X[...] = 1.0
    assert all(np.isnan(array).all() for name, array in zip(Record._fields, rec) if name != "X")


def test_the_result_has_exactly_the_declared_variables_with_their_units():
    ds = airshipsim.simulate("positioning-actual", simulation__duration=1.0)
    expected = {v.name: v for v in RESULT_VARIABLES if v.kept in ("always", "diagnostics")}
    assert set(ds.data_vars) == set(expected)
    for name, v in expected.items():
        assert ds[name].dims == ("time", *v.dims), name
        assert ds[name].attrs == variable_attributes(v), name
        units = ds[name].attrs.get("units") or ds[name].attrs["component_units"]
        assert units.split() == list(v.component_units()), name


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


ARCHITECTURE = Path(__file__).resolve().parents[1] / "docs" / "architecture.md"


def test_the_architecture_table_names_each_blocks_record_fields():
    """docs/architecture.md's blocks table lists, per block, exactly the fields that block records."""
    from airshipsim.sim.record import fields_of

    text = ARCHITECTURE.read_text()
    table = re.search(r"<!-- blocks table: begin -->\n(.*?)\n<!-- blocks table: end -->", text, re.S)
    assert table is not None, "docs/architecture.md lost its blocks table"
    rows = [line.split("|")[1:-1] for line in table.group(1).splitlines()[2:]]
    documented = {cells[0].strip(): set(re.findall(r"`(\w+)`", cells[-1])) for cells in rows}
    assert set(documented) >= {f.block for f in RECORD_FIELDS}  # a block may record nothing (navigation)
    for block, names in documented.items():
        assert names == set(fields_of(block)), block


def _written(record_function, *args):
    """The record fields a block's ``record_*`` function fills at step 1 (signals and work all 1)."""
    rec = make_record(3, barometer=True, readings=2)
    record_function(*args, rec)
    return {name for name, array in zip(Record._fields, rec) if not np.isnan(array[1]).all()}


def test_each_block_records_exactly_its_declared_fields():
    from airshipsim.model.inputs import MODES
    from airshipsim.sim.blocks import actuation, estimator, reference, sensors
    from airshipsim.sim.blocks.law import record_law
    from airshipsim.sim.blocks.signals import make_signals
    from airshipsim.sim.build import flight_context
    from airshipsim.sim.record import fields_of
    from airshipsim.wind.estimator import make_filter_work

    bus = make_signals()
    for array in bus:
        array[...] = 1.0
    EW = estimator.EstimatorWork(np.ones(3), np.ones((3, 3)), np.ones(2), make_filter_work())
    AWk = actuation.make_actuation_work(MODES["actuator"])
    for array in AWk[:-1]:
        array[...] = 1.0
    scenario = airshipsim.load_scenario("positioning-actual", {"actuation.mode": "actuator"})
    Ap, _ = actuation.make(scenario.actuation, flight_context(scenario, "bsmc"))
    SW = sensors.make_sensor_work(2)
    SW.baro[0] = 1.0
    SW.readings[:] = 1.0
    assert _written(sensors.record_sensors, 1, bus, SW) == set(fields_of("sensors"))
    assert _written(estimator.record_estimator, 1, bus, EW) == set(fields_of("estimator"))
    assert _written(reference.record_reference, 1, bus) == set(fields_of("reference"))
    assert _written(record_law, 1, bus) == set(fields_of("law"))
    assert _written(actuation.record_actuation, Ap.mode, 1, bus, AWk) == set(fields_of("actuation"))


def test_each_blocks_registry_names_exactly_the_scenarios_choices():
    """A kind added to a block's registry (or a choice added to the schema) without the other is
    caught here: the registries and the scenario keys that select them list the same names."""
    import typing

    from airshipsim.model.inputs import MODES
    from airshipsim.sim.blocks import reference, sensors
    from airshipsim.sim.blocks.actuation import Actuation
    from airshipsim.sim.blocks.reference import MISSION_TABLES, SampledMission, mission_table
    from airshipsim.sim.scenario import ResolvedConfiguration

    def choices(model, key):
        annotation = model.model_fields[key].annotation
        return set(typing.get_args(annotation))

    assert set(sensors.KINDS) == choices(ResolvedConfiguration, "sensing")
    assert {*reference.HEADINGS, "auto"} == choices(SampledMission, "heading")  # auto resolves to one of them
    assert set(MODES) == choices(Actuation, "mode")
    for kind in ("positioning", *reference.SAMPLED_MISSIONS):  # the schema takes its kinds from the registry
        assert mission_table({"kind": kind}).kind == kind
    for kind, table in MISSION_TABLES.items():  # each built-in kind has its own table
        assert choices(table, "kind") == {kind} and type(mission_table({"kind": kind})) is table
    with pytest.raises(ValidationError, match="expected one of 'positioning'"):
        mission_table({"kind": "loop"})


def test_a_record_without_series_holds_the_metrics_fields_as_the_full_one():
    """A sweep's metrics-only run flies into a record of only the fields the metrics read; the loop
    writes nothing else (the others have no rows), and those it keeps hold the full record's
    values bit for bit, in the actuator mode and with the diagnostics on."""
    from airshipsim.sim.build import build_loop, draw, prepare

    scenario = airshipsim.load_scenario("positioning-actual", {"actuation.mode": "actuator",
                                                               "simulation.duration": 20.0})
    full = build_loop(scenario, "bsmc")
    full.fly()
    prep = prepare(scenario, "bsmc")
    slim = draw(prep, scenario.simulation.seed, make_record(prep.n, True, True, series=False))
    slim.fly()
    kept = {f.name for f in RECORD_FIELDS if f.metrics}
    assert kept == {"X", "f_cmd", "f", "f_demand", "z1", "sigma", "eta_ref", "v_ref"}
    for field, values, reference in zip(RECORD_FIELDS, slim.record, full.record):
        if field.name in kept:
            np.testing.assert_array_equal(values, reference, err_msg=field.name)
        else:  # no barometer and no added sensor fly: their fields are kept in neither
            assert len(values) == 0, field.name
            assert len(reference) == (0 if field.kept in ("barometer", "added") else prep.n + 1), field.name

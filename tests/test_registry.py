"""One registry names every controller: the CLI, the plots, the sweeps and ``simulate`` read it,
and a controller added from outside the package through it flies everywhere a name does."""

import argparse

import numpy as np
import pytest

import airshipsim
from airshipsim.cli import build_parser
from airshipsim.control.framework import VARIANTS
from airshipsim.control.law_contract import CompiledLaw
from airshipsim.control.registry import CONTROLLERS, Controller, is_framework_law, law_of, register
from airshipsim.control.tables import Controller as ControllerTable
from airshipsim.io.errors import InputError
from airshipsim.plots.style import OTHER_COLOUR, controller_colour, controller_label
from airshipsim.sim.scenario import load_scenario, scenario_key_rows
from airshipsim.studies.spec import SweepSpec

PD = Controller("PD", "#17becf", "a PD on the position error (tests/sweep_laws.py)", "sweep_laws:pd_law")


@pytest.fixture
def pd_registered():
    register("pd", PD)
    yield
    CONTROLLERS.pop("pd")


def _choices(command: str) -> tuple:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction)).choices[command]
    return next(a for a in sub._actions if a.dest == "controller").choices


def test_the_framework_laws_are_the_frameworks_variants_and_every_other_has_a_factory():
    assert tuple(n for n in CONTROLLERS if is_framework_law(n)) == VARIANTS
    assert all(c.factory and ":" in c.factory for n, c in CONTROLLERS.items() if n not in VARIANTS)
    assert len({c.colour for c in CONTROLLERS.values()}) == len(CONTROLLERS)


@pytest.mark.parametrize("name", [n for n in CONTROLLERS if not is_framework_law(n)])
def test_each_baselines_factory_gives_a_law_of_the_contract_with_its_gains_table(name):
    scenario = load_scenario("positioning-actual")
    law = law_of(name, scenario)
    assert isinstance(law, CompiledLaw) and law.name == name and law.callback is not None
    assert ControllerTable.added_tables()[name] is type(scenario.controller.gains_of(name))  # [controller.NAME]


def test_the_command_line_offers_exactly_the_registered_controllers():
    assert tuple(_choices("simulate")) == tuple(CONTROLLERS) == tuple(_choices("tune"))


def test_the_plots_colour_and_label_from_the_registry():
    assert controller_colour("smc") == CONTROLLERS["smc"].colour and controller_label("bsmc1") == "BSMC-1"
    assert controller_colour("my.module:law") == OTHER_COLOUR and controller_label("my.module:law") == "law"


def test_an_unknown_controller_is_refused_by_name_everywhere():
    scenario = load_scenario("positioning-actual")
    with pytest.raises(ValueError, match="'pdd'.*expected one of bs, smc"):
        law_of("pdd", scenario)
    with pytest.raises(TypeError, match="controller: expected a name.*got a int"):
        law_of(123, scenario)
    with pytest.raises(ValueError, match="'pdd'"):
        SweepSpec(name="registry", scenario="positioning-actual", controllers=["pdd"])
    with pytest.raises(ValueError, match="already registered"):
        register("bsmc", PD)
    with pytest.raises(ValueError, match="module:function"):
        register("pd2", PD._replace(factory=None))


def test_a_controller_registered_from_a_test_file_flies_as_a_built_in_one(pd_registered):
    """The recipe of docs/architecture.md: one registry line (and the law's own file) and the
    controller flies by name in ``simulate``, ``batch`` and a sweep, in its colour."""
    options = dict(config="actual", simulation__duration=2.0)
    by_name = airshipsim.simulate("positioning-actual", controller="pd", **options)
    from sweep_laws import hold

    direct = airshipsim.simulate("positioning-actual", controller=hold, **options)
    assert by_name.attrs["controller"] == "hold" and by_name.attrs["status"] == "completed"
    np.testing.assert_array_equal(by_name.N.values, direct.N.values)
    stacked = airshipsim.batch("positioning-actual", controller="pd", seeds=[1, 2], workers=1, **options)
    assert list(stacked.status.values) == ["completed", "completed"]
    assert SweepSpec(name="registry", scenario="positioning-actual", controllers=["pd", "bsmc"]).controllers[0] == "pd"
    assert controller_colour("pd") == PD.colour and controller_label("pd") == "PD"


def test_a_registered_controllers_gains_table_is_a_scenario_table(pd_registered):
    """Its ``table`` in the registry makes ``[controller.NAME]`` a scenario table, checked by its
    keys, listed among the scenario's keys, and read by the factory."""
    register("pdg", PD._replace(factory="sweep_laws:pd_gains_law", table="sweep_laws:PDGains"))
    try:
        options = dict(config="actual", simulation__duration=5.0)
        default = airshipsim.simulate("positioning-actual", controller="pdg", **options)
        from sweep_laws import hold

        same = airshipsim.simulate("positioning-actual", controller=hold, **options)
        np.testing.assert_array_equal(default.N.values, same.N.values)  # its table's defaults are hold's gains
        soft = airshipsim.simulate(load_scenario("positioning-actual", {"controller.pdg.kp": 5.0,
                                                                        "simulation.duration": 5.0}), "pdg")
        assert not np.array_equal(soft.N.values, default.N.values)
        assert "controller.pdg.kd" in {row["key"] for row in scenario_key_rows()}
        with pytest.raises(InputError, match=r"controller.pdg.kpp': Extra inputs .*did you mean 'kp'"):
            load_scenario("positioning-actual", {"controller.pdg.kpp": 1.0})
    finally:
        CONTROLLERS.pop("pdg")
    with pytest.raises(InputError, match=r"controller.pdg': not a key of this table, nor a "
                                                    r"controller's gains table"):
        load_scenario("positioning-actual", {"controller.pdg.kp": 1.0})
    with pytest.raises(ValueError, match="module:Class"):
        register("pd3", PD._replace(table="PDGains"))

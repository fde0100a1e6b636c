"""Model uncertainty: the law's model differs from the plant by the scenario's factors."""

import numpy as np
import pytest

import airshipsim
from airshipsim.io.errors import InputError
from airshipsim.model.airship import law_model, load_airship, model_params
from airshipsim.sim.build import prepare
from airshipsim.sim.scenario import load_scenario

SHORT = {"simulation.duration": 5.0}


def test_exact_factors_give_the_plant_bit_for_bit():
    airship = load_airship()
    P, Pc = airship.params, model_params(airship)
    for name, value in P._asdict().items():
        assert np.array_equal(np.asarray(value), np.asarray(getattr(Pc, name))), name


def test_each_factor_changes_its_part_of_the_model_and_nothing_else():
    airship = load_airship()
    P = airship.params
    heavy = model_params(airship, mass_scale=1.2)
    assert heavy.mass == pytest.approx(1.2 * P.mass)
    assert heavy.M[0, 0] - P.M[0, 0] == pytest.approx(0.2 * P.mass)  # rigid mass only, added mass kept
    rho = airship.rho_ref
    assert heavy.mass - rho * heavy.volume == pytest.approx(P.mass - rho * P.volume)  # same static balance
    inert = model_params(airship, inertia_scale=0.8)
    assert inert.M[3, 3] - P.M[3, 3] == pytest.approx(-0.2 * airship.inertia[0, 0])
    assert inert.M[0, 0] == P.M[0, 0]
    added = model_params(airship, added_mass_scale=0.0)
    assert added.M[0, 0] == pytest.approx(P.mass + airship.M_fins[0, 0] * 0.0)
    low = model_params(airship, cg_offset=[0.0, 0.0, 0.3])
    assert low.M[3, 1] - P.M[3, 1] == pytest.approx(-P.mass * 0.3)  # M_RB coupling -m c_z
    aero = model_params(airship, aerodynamics_scale=0.8)
    assert aero.fin_lift == pytest.approx(0.8 * P.fin_lift) and aero.M is not None
    np.testing.assert_array_equal(aero.M, P.M)


def test_the_plant_flies_unchanged_and_the_law_sees_the_error():
    exact = prepare(load_scenario("positioning-actual", SHORT), "bsmc")
    wrong = prepare(load_scenario("positioning-actual", {**SHORT, "controller.model_error.mass_scale": 1.2}), "bsmc")
    np.testing.assert_array_equal(exact.plant.params.M, wrong.plant.params.M)
    assert wrong.law.params.plant.M[0, 0] > exact.law.params.plant.M[0, 0]


def test_a_wrong_model_changes_the_flight_and_an_exact_one_does_not():
    base = airshipsim.simulate("positioning-actual", simulation__duration=20.0)
    same = airshipsim.simulate("positioning-actual", simulation__duration=20.0,
                               controller__model_error__mass_scale=1.0)
    wrong = airshipsim.simulate("positioning-actual", simulation__duration=20.0,
                                controller__model_error__inertia_scale=0.5, controller__model_error__mass_scale=0.8)
    np.testing.assert_array_equal(base.force.values, same.force.values)
    assert np.abs(wrong.force.values - base.force.values).max() > 1.0


def test_the_lqr_designs_on_the_laws_model():
    from airshipsim.baselines.lqr import law

    exact = law(load_scenario("positioning-actual"))
    wrong = law(load_scenario("positioning-actual", {"controller.model_error.mass_scale": 1.5}))
    assert not np.allclose(exact.params.K, wrong.params.K)


def test_a_model_beyond_the_buoyancys_reach_is_refused_with_its_key():
    scenario = load_scenario("positioning-actual", {"controller.model_error.weighting_mass": 60.0})  # > rho V
    with pytest.raises(InputError, match="controller.model_error"):
        law_model(load_airship(), scenario)

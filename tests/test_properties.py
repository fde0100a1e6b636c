"""Property-based tests (hypothesis): the loader, frames, allocation, switching and the scenario
record hold for any input, not only the ones written down."""

import math
import tomllib

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from airshipsim.control.framework import Gains, SwitchingLaw, law_gains, switching_value
from airshipsim.io.errors import InputError, validate
from airshipsim.model.allocation import allocate_wrench
from airshipsim.model.frames import earth_to_body, euler_from_quaternion, quaternion_from_euler
from airshipsim.sim.scenario import Scenario, load_scenario, scenario_toml

FAST = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
leaves = st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=8)
documents = st.recursive(leaves, lambda children: st.lists(children, max_size=4)
                         | st.dictionaries(st.text(max_size=10), children, max_size=4), max_leaves=20)
KEYS = ["name", "config", "simulation.duration", "simulation.dt", "simulation.seed", "mission.kind", "mission.target",
        "wind.speed", "wind.from_deg", "wind.turbulence.sigma", "controller.K1", "controller.epsilon",
        "initial.altitude", "sensors.gps_rate", "actuation.mode", "airship_changes"]


def _valid_document():
    return tomllib.loads(scenario_toml(load_scenario("positioning-actual")))


def _validate_or_refuse(document):
    try:
        return validate(Scenario, document, "h.toml")
    except InputError as exc:
        assert str(exc).startswith("h.toml: key '") or "--set" in str(exc)
        return None


@FAST
@given(documents)
def test_any_document_is_a_scenario_or_a_clear_refusal(document):
    _validate_or_refuse(document if isinstance(document, dict) else {"name": document})


@FAST
@given(st.sampled_from(KEYS), leaves | documents)
def test_a_valid_scenario_with_one_key_replaced_is_accepted_or_refused_clearly(key, value):
    document = _valid_document()
    node = document
    *parents, last = key.split(".")
    for part in parents:
        node = node.setdefault(part, {})
    node[last] = value
    scenario = _validate_or_refuse(document)
    if scenario is not None:  # what is accepted is finite wherever it is a number
        floats = [v for v in _leaves(scenario.model_dump()) if isinstance(v, float)]
        assert all(math.isfinite(v) for v in floats)


def _leaves(node):
    if isinstance(node, dict):
        for v in node.values():
            yield from _leaves(v)
    elif isinstance(node, list):
        for v in node:
            yield from _leaves(v)
    else:
        yield node


angles = st.tuples(st.floats(-3.1, 3.1), st.floats(-1.5, 1.5), st.floats(-3.1, 3.1))


@FAST
@given(angles)
def test_euler_quaternion_and_rotation_round_trip(euler):
    q = quaternion_from_euler(*euler)
    assert abs(np.linalg.norm(q) - 1.0) < 1e-12
    np.testing.assert_allclose(euler_from_quaternion(q), euler, atol=1e-9)
    S = np.empty((3, 3))
    earth_to_body(q, S)
    np.testing.assert_allclose(S @ S.T, np.eye(3), atol=1e-12)
    assert abs(np.linalg.det(S) - 1.0) < 1e-12


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-300, 300), min_size=6, max_size=6), st.floats(0.0, 8.0))
def test_allocation_keeps_every_actuator_within_its_range(P, wrench, airspeed):
    x = np.array([airspeed, 0.0, 0.0, 0.0, 0.0, 0.0])
    u, error = allocate_wrench(P, x, 1.2, np.array(wrench))
    assert np.all(u >= P.u_min - 1e-9) and np.all(u <= P.u_max + 1e-9)
    assert np.all(np.isfinite(error))


def _gains(switching, epsilon):
    return law_gains(Gains(K1=[0.2] * 7, Lambda1=[0.05] * 7, Lambda2=[0.5] * 7, Lambda_s=[0.3] * 7,
                           switching=switching, epsilon=epsilon, variable_gain=False, rho0=0.1), "smc")


@FAST
@given(st.floats(-1e6, 1e6), st.floats(1e-6, 10.0))
def test_switching_is_odd_bounded_and_sat_tends_to_sign(sigma, epsilon):
    for law in (SwitchingLaw.SIGN, SwitchingLaw.SAT):
        G = _gains(law, epsilon)
        value = switching_value(G, sigma, 0, 0.0)
        assert switching_value(G, -sigma, 0, 0.0) == -value
        assert abs(value) <= 0.3
    if sigma != 0.0:
        sign = switching_value(_gains(SwitchingLaw.SIGN, epsilon), sigma, 0, 0.0)
        sat = switching_value(_gains(SwitchingLaw.SAT, epsilon * 1e-9), sigma, 0, 0.0)
        assert abs(sat - sign) <= 0.3 * epsilon * 1e-9 / (abs(sigma) + epsilon * 1e-9) + 1e-15


@FAST
@given(st.floats(0.0, 20.0), st.floats(-360.0, 360.0), st.integers(0, 2**31), st.floats(0.05, 3.0))
def test_a_resolved_scenario_dumped_and_loaded_is_the_same(speed, direction, seed, epsilon):
    scenario = load_scenario("windshift", {"wind.speed": speed, "wind.from_deg": direction,
                                           "simulation.seed": seed, "controller.epsilon": epsilon})
    again = Scenario.model_validate(tomllib.loads(scenario_toml(scenario)))
    assert again.model_dump() == {**scenario.model_dump(), "configuration": again.model_dump()["configuration"]}
    assert again.resolved_configuration() == scenario.resolved_configuration()

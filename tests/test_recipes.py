"""docs/architecture.md's recipes, each followed from this file, outside the package: a block is
added through its registry, never by editing airshipsim."""

import numpy as np
import pytest

import airshipsim
from airshipsim.guidance.paths import assemble, half_step_times
from airshipsim.io.errors import InputError
from airshipsim.sim.blocks import reference
from airshipsim.sim.scenario import load_scenario

CLIMB_M, CLIMB_S = 10.0, 40.0  # the climb's height and time


def climb(scenario, target, dt, duration):
    """A mission of this file: from the target, climb ``CLIMB_M`` in ``CLIMB_S`` on a quintic
    (rest to rest), the nose North."""
    t = half_step_times(dt, duration)
    x = np.clip(t / CLIMB_S, 0.0, 1.0)
    s = x**3 * (10 - 15 * x + 6 * x**2)
    s_dot = 30 * x**2 * (1 - x) ** 2 / CLIMB_S
    s_ddot = 60 * x * (1 - x) * (1 - 2 * x) / CLIMB_S**2
    up = np.array([0.0, 0.0, -CLIMB_M])
    zero = np.zeros(len(t))
    return assemble(t, target + s[:, None] * up, s_dot[:, None] * up, s_ddot[:, None] * up, zero, zero, zero)


@pytest.fixture
def climb_mission():
    reference.register_mission("climb", climb)
    yield "climb"
    del reference.SAMPLED_MISSIONS["climb"]


def test_a_mission_from_a_test_file_is_one_function_and_one_registry_line(climb_mission):
    with pytest.raises(ValueError, match="already registered"):
        reference.register_mission("climb", climb)
    scenario = load_scenario("positioning-ideal", {"mission.kind": climb_mission, "simulation.duration": 60.0,
                                                    "initial.north": 0.0})
    result = airshipsim.simulate(scenario, controller="bsmc")
    assert result.attrs["status"] == "completed"
    t = result.time.values
    expected = -(50.0 + CLIMB_M * np.clip(t / CLIMB_S, 0, 1) ** 3 * (10 - 15 * np.clip(t / CLIMB_S, 0, 1)
                                                                      + 6 * np.clip(t / CLIMB_S, 0, 1) ** 2))
    np.testing.assert_allclose(result.D_ref.values, expected, atol=1e-9)  # the loop flies this file's reference
    late = t > CLIMB_S + 10.0
    assert np.max(np.abs(result.D.values[late] - result.D_ref.values[late])) < 0.5  # and the law follows it up
    assert float(-result.D.values[-1]) == pytest.approx(50.0 + CLIMB_M, abs=0.5)


def test_a_kind_nobody_registered_is_refused_naming_the_key_and_the_kinds():
    with pytest.raises(InputError, match=r"mission.kind': expected one of 'positioning', 'mission-3d'"):
        load_scenario("positioning-ideal", {"mission.kind": "climb"})

"""The ground: a flight that comes down to it ends there, touched down or crashed."""

import numpy as np
import pytest

import airshipsim
from airshipsim.cli import main
from airshipsim.sim.blocks.ground import LIFT_OFF_HEIGHT, MAX_PENETRATION, GroundParams, GroundWork, on_the_ground


def _descent(ds):
    """m/s down over the last step of the record."""
    return float((ds.D.values[-1] - ds.D.values[-2]) / (ds.time.values[-1] - ds.time.values[-2]))


def test_contact_counts_after_lift_off_or_beyond_the_penetration_depth():
    ground, work = GroundParams(0.0, 1.0), GroundWork(np.zeros(1))
    state = np.zeros(13)
    for height, ends in ((-0.05, False), (0.3, False), (LIFT_OFF_HEIGHT + 0.01, False), (0.2, False), (0.0, True)):
        state[8] = -height
        assert on_the_ground(ground, state, work) == ends, height
    never_airborne = GroundWork(np.zeros(1))
    state[8] = MAX_PENETRATION - 0.01
    assert not on_the_ground(ground, state, never_airborne)
    state[8] = MAX_PENETRATION + 0.01
    assert on_the_ground(ground, state, never_airborne)


@pytest.mark.parametrize("mode", ["wrench", "actuator"])
def test_the_3d_missions_landing_ends_touched_down_on_the_ground(mode, tmp_path):
    """The landing's reference meets the ground at 0.5 m/s at t = 492.7 s; the airship follows it
    down and the flight ends at the contact, within the 1 m/s landing limit, every channel
    recorded at that last sample, the status counted as a flight flown (exit 0)."""
    out = tmp_path / "m.nc"
    assert main(["simulate", "mission-3d", "--set", f"actuation.mode={mode}", "--out", str(out)]) == 0
    ds = airshipsim.open_result(out)
    assert ds.attrs["status"] == "touched down"
    assert 490.0 < float(ds.time[-1]) < 495.0
    assert abs(float(ds.D[-1])) < 0.02  # within one step of the ground
    assert 0.0 < _descent(ds) <= 1.0  # the gusts move it: 0.08 to 0.51 m/s in seeds 1 to 4 on the actuators
    assert f"descending at {_descent(ds):.2f} m/s" in ds.attrs["message"]
    assert not any(np.isnan(ds[v].values).any() for v in ("force", "force_cmd", "N_ref", "eta_hat", "z1"))


@pytest.mark.parametrize("push_down, expected", [(0.0, "touched down"), (35.0, "crashed")])
def test_a_fall_ends_by_the_descent_speed_and_keeps_what_was_computed(push_down, expected):
    """Dropped from 10 m with no thrust, the airship's small heaviness against the hull's drag
    brings it down under the 1 m/s landing limit: touched down; pushed down by the 35 N Fz limit
    as well, faster: crashed; each at the time and speed the record's last two samples give."""
    from airshipsim.sim.scenario import resolve_scenario
    from airshipsim.sim.stepper import RUNNING, Simulator

    sim = Simulator(resolve_scenario("positioning-actual", overrides={
        "initial__altitude": 10.0, "mission__target": [0.0, 0.0, 10.0], "wind__speed": 0.0,
        "wind__turbulence__sigma": 0.0}))
    sim.reset()
    status = RUNNING
    while status == RUNNING:
        _, status = sim.step(np.array([0.0, 0.0, push_down, 0.0, 0.0, 0.0]))
    ds = sim.result()
    assert status == expected == ds.attrs["status"]
    assert (_descent(ds) > 1.0) == (expected == "crashed") and float(ds.D[-1]) >= 0.0
    assert f"at t = {float(ds.time[-1]):.2f} s" in ds.attrs["message"]
    assert np.isfinite(ds.N.values).all() and ds.time.size > 100


def test_a_batch_counts_each_members_landing():
    ds = airshipsim.batch("mission-3d", seeds=[1, 2], workers=1)
    assert list(ds.status.values) == ["touched down", "touched down"]


def test_a_loop_flown_again_starts_on_the_ground_afresh():
    """The airborne flag is the flight's, not the loop's: flown twice, the same loop flies the
    same mission to the same touchdown (it ended at the first step when the flag stayed set)."""
    from airshipsim.sim.build import build_loop
    from airshipsim.sim.scenario import resolve_scenario

    loop = build_loop(resolve_scenario("mission-3d"), "bsmc")
    first = loop.fly()
    assert first > 49000 and loop.fly() == first

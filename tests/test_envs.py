"""Gymnasium environments on the step API."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import airshipsim
import airshipsim.envs  # noqa: F401 - registers the environments
from airshipsim.control.law_contract import Measurement
from airshipsim.envs import TASKS
from airshipsim.sim.paper_law import PaperLaw
from airshipsim.sim.scenario import resolve_scenario


@pytest.mark.parametrize("name", sorted(TASKS))
def test_the_gymnasium_checker_passes(name):
    env = gym.make(f"airshipsim/{name}")
    check_env(env.unwrapped, skip_render_check=True)
    assert env.observation_space.shape == (23,) and env.action_space.shape == (6,)


def test_the_actuator_action_passes_the_checker_and_moves_the_actuators():
    env = gym.make("airshipsim/Positioning-v0", action="actuators", randomization=None)
    check_env(env.unwrapped, skip_render_check=True)
    env.reset(seed=3)
    action = np.zeros(10, dtype=np.float32)
    action[2:6] = 1.0  # full thrust, tilts at mid-range (0 rad), surfaces centred
    for _ in range(20):
        env.step(action)
    ds = env.unwrapped.result()
    np.testing.assert_allclose(ds.actuator_cmd.values[5, 2:6], env.unwrapped.u_high[2:6])
    assert ds.actuator.values[-2, 2] > 0.9 * env.unwrapped.u_high[2]  # the lag followed (the last row is not flown yet)
    assert float(ds.u[-1]) > float(ds.u[0]) + 0.5  # and the thrust accelerated the airship


def test_reset_with_a_seed_is_reproducible_and_randomises_the_conditions():
    env = gym.make("airshipsim/Positioning-v0")
    a, info_a = env.reset(seed=5)
    scenario_a = env.unwrapped.scenario
    b, info_b = env.reset(seed=5)
    assert env.unwrapped.scenario == scenario_a
    c, info_c = env.reset(seed=6)
    np.testing.assert_array_equal(a, b)
    assert info_a == info_b
    assert info_c["wind_speed"] != info_a["wind_speed"] and info_c["seed"] != info_a["seed"]
    assert info_c["payload_kg"] != info_a["payload_kg"] and abs(info_a["payload_kg"]) <= 0.5
    assert env.unwrapped.scenario.wind.speed == info_c["wind_speed"]  # the info is the episode's scenario


def test_leaving_the_region_terminates_and_the_missions_end_truncates():
    env = gym.make("airshipsim/Positioning-v0", max_distance=72.0, randomization=None, frame_skip=50)
    env.reset(seed=1)
    terminated = False
    for _ in range(100):  # full thrust away from the target (it starts 70.7 m away)
        _, reward, terminated, truncated, info = env.step(np.array([-1.0, 0, 0, 0, 0, 0], dtype=np.float32))
        assert reward <= 0.0
        if terminated or truncated:
            break
    assert terminated and info["status"] == "left the region"
    short = gym.make("airshipsim/Positioning-v0", randomization=None, frame_skip=10,
                     overrides={"simulation__duration": 1.0})
    short.reset(seed=1)
    ends = [short.step(np.zeros(6, dtype=np.float32))[2:4] for _ in range(11)]  # 101 periods: 0 s to 1 s
    assert ends[-1] == (False, True) and all(e == (False, False) for e in ends[:-1])


def test_the_bsmc_law_as_a_policy_reaches_the_target():
    """The paper's BSMC (the loop's own compiled law, sampled every step) flies the environment to
    the virtual circle: within 3 m of it at the end of 200 s."""
    env = gym.make("airshipsim/Positioning-v0", frame_skip=1, randomization=None, max_episode_steps=20001,
                   overrides={"simulation__duration": 200.0})
    base = env.unwrapped.base
    law = PaperLaw(base, "bsmc")
    obs, _ = env.reset(seed=2)
    steps, done = 0, False
    while not done:
        m = env.unwrapped.m
        action = law(m.t, m) / env.unwrapped.wrench_max
        obs, reward, terminated, truncated, _ = env.step(action.astype(np.float32))
        done, steps = terminated or truncated, steps + 1
    assert truncated and not terminated and steps == 20001  # periods from 0 s to 200 s
    ds = env.unwrapped.result()
    distance = np.hypot(ds.N.values[-1], ds.E.values[-1])
    assert distance < base.mission.radius + 3.0
    assert np.linalg.norm(obs[0:3]) < 3.0


def test_the_paper_law_through_the_step_api_is_the_built_in_loop_bit_for_bit():
    scenario = resolve_scenario("positioning-actual", overrides={"simulation__duration": 20.0})
    builtin = airshipsim.simulate(scenario, "bsmc")
    stepped = airshipsim.simulate(scenario, controller=PaperLaw(scenario, "bsmc"))
    for name in ("N", "E", "D", "force", "force_cmd", "sigma"):
        np.testing.assert_array_equal(stepped[name].values, builtin[name].values, err_msg=name)


def test_a_vector_environment_runs():
    envs = gym.vector.SyncVectorEnv([lambda: gym.make("airshipsim/Positioning-v0") for _ in range(2)])
    obs, _ = envs.reset(seed=[1, 2])
    assert obs.shape == (2, 23) and not np.array_equal(obs[0], obs[1])
    for _ in range(5):
        obs, rewards, terminated, truncated, info = envs.step(envs.action_space.sample())
    assert rewards.shape == (2,) and np.all(rewards <= 0)
    assert info["t"].dtype == np.float64 and info["status"].tolist() == ["running", "running"]
    envs.close()


def test_measurement_fields_are_the_contracts():
    assert Measurement._fields == ("t", "x_hat", "eta_hat", "wind_hat", "eta_d", "eta_d_dot", "eta_d_ddot")


def test_a_mission_that_starts_on_the_ground_is_not_ended_by_it():
    """PathTracking-v0's mission takes off from the ground (altitude 0): under the zero action the
    episode lasts until the mission's end or until the airship, which never lifts off, sinks a
    metre into the ground, the loop's own status named (it ended after one step, "left the region",
    when the limit was 1 m of altitude)."""
    env = gym.make("airshipsim/PathTracking-v0", randomization=None)
    env.reset(seed=1)
    steps, terminated, truncated = 0, False, False
    while not (terminated or truncated) and steps < 2000:
        _, _, terminated, truncated, info = env.step(np.zeros(6, dtype=np.float32))
        steps += 1
    assert steps > 10
    if terminated:
        assert info["status"] in ("touched down", "crashed")
        assert -env.unwrapped.sim.X[8] < -1.0  # the ground's MAX_PENETRATION, the airship never airborne


@pytest.mark.parametrize("module", ["airshipsim.envs", "airshipsim"])
def test_the_environments_register_in_gymnasiums_module_form(module):
    """``gymnasium.make("MODULE:airshipsim/Positioning-v0")`` in a fresh process: Gymnasium imports
    the module, which registers the ids (``airshipsim`` does once Gymnasium is imported)."""
    import subprocess
    import sys

    code = (f"import gymnasium as gym; env = gym.make('{module}:airshipsim/Positioning-v0'); "
            "print(env.spec.max_episode_steps, type(env.unwrapped).__name__)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["1201", "AirshipEnv"]
    quiet = subprocess.run([sys.executable, "-c", "import sys, airshipsim; print('gymnasium' in sys.modules)"],
                           capture_output=True, text=True, timeout=600)
    assert quiet.stdout.strip() == "False"  # no Gymnasium import for everyone else


@pytest.mark.parametrize("name", sorted(TASKS))
def test_max_episode_steps_is_the_missions_end(name):
    """Registered at the default frame_skip: the steps from 0 s to the bundled mission's end, where
    the environment truncates by itself; ``episode_steps`` gives it at another frame_skip."""
    from airshipsim.envs import DEFAULT_FRAME_SKIP, episode_steps

    scenario = airshipsim.load_scenario(TASKS[name][0])
    periods = round(scenario.simulation.duration / scenario.simulation.dt) + 1
    assert gym.spec(f"airshipsim/{name}").max_episode_steps == -(-periods // DEFAULT_FRAME_SKIP)
    assert episode_steps(name, 1) == periods
    if name == "VelocityTracking-v0":  # 600 steps: fly it to the end under the zero action
        env = gym.make(f"airshipsim/{name}", randomization=None, max_distance=1e4)
        env.reset(seed=1)
        steps, done = 0, False
        while not done:
            _, _, terminated, truncated, info = env.step(np.zeros(6, dtype=np.float32))
            steps, done = steps + 1, terminated or truncated
        assert truncated and steps == episode_steps(name) and info["t"] == pytest.approx(60.0)


def test_the_reward_is_of_order_one_per_step_whatever_the_frame_skip():
    """Each step's reward lies in [-1.11, 0], an average over its frames: the returns of one flight
    under two frame skips differ by the number of steps, not by the frames summed."""
    means = {}
    for frame_skip in (1, 10):
        env = gym.make("airshipsim/Positioning-v0", frame_skip=frame_skip, randomization=None,
                       max_episode_steps=None, overrides={"simulation__duration": 20.0})
        env.reset(seed=4)
        rewards, done = [], False
        while not done:
            _, reward, terminated, truncated, _ = env.step(np.zeros(6, dtype=np.float32))
            rewards.append(reward)
            done = terminated or truncated
        assert all(-1.11 <= r <= 0.0 for r in rewards)
        means[frame_skip] = np.mean(rewards)
    assert -1.0 < means[1] < -0.5  # 70 m from the target: the position term near -0.88
    assert means[10] == pytest.approx(means[1], rel=0.02)


def test_rgb_array_frames_pass_the_checker_and_draw_the_flight():
    env = gym.make("airshipsim/Positioning-v0", render_mode="rgb_array", randomization=None)
    check_env(env.unwrapped)  # the render check included
    env.reset(seed=1)
    first = env.render()
    for _ in range(200):  # full thrust forward for 20 s: a track to draw
        _, _, terminated, truncated, _ = env.step(np.array([1.0, 0, 0, 0, 0, 0], dtype=np.float32))
        if terminated or truncated:
            break
    later = env.render()
    assert first.shape == later.shape == (400, 400, 3) and first.dtype == np.uint8
    blue = np.all(np.abs(later.astype(int) - (31, 119, 180)) < 30, axis=2)  # the track's colour
    grey = np.all(np.abs(later.astype(int) - 153) < 10, axis=2)  # the virtual circle's
    assert blue.sum() > 50 and grey.sum() > 100 and np.any(first != later)
    assert env.unwrapped.metadata["render_fps"] == pytest.approx(10.0)


def test_human_rendering_without_a_display_is_refused_in_one_line(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(ValueError, match="needs a display"):
        gym.make("airshipsim/Positioning-v0", render_mode="human")


@pytest.mark.slow
def test_the_tutorials_random_search_improves_the_return():
    """docs/tutorials/rl-agent.md: the command's training, 20 iterations of basic random search on
    Positioning-v0, ends with an evaluation return at least a fifth above (less negative than) the
    zero policy's, and the curve is the environment's own deterministic replay."""
    from airshipsim.examples.random_search import train

    _, curve = train(log=lambda line: None)
    assert len(curve) == 21 and curve[0] < -400.0  # the zero policy drifts off
    assert curve[-1] > 0.8 * curve[0]


def test_the_rl_extra_and_the_core_install_what_the_rl_tutorial_imports():
    """Every module the RL tutorial's code imports comes with airshipsim's core dependencies or
    its ``[rl]`` extra (pyproject.toml), so that ``pip install "airshipsim[rl]"`` runs the page."""
    import re
    import tomllib
    from importlib.metadata import packages_distributions
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    project = tomllib.loads((root / "pyproject.toml").read_text())["project"]
    requirement = re.compile(r"[A-Za-z0-9_.-]+")
    installed = {requirement.match(r).group().lower() for r in project["dependencies"] + project["optional-dependencies"]["rl"]}
    page = (root / "docs" / "tutorials" / "rl-agent.md").read_text()
    code = "\n".join(re.findall(r"```python\n(.*?)```", page, flags=re.S))
    modules = set(re.findall(r"^\s*(?:import|from) ([A-Za-z_]\w*)", code, flags=re.M)) - {"airshipsim"}
    assert "gymnasium" in modules  # the page's own imports are read
    distributions = packages_distributions()
    for module in modules:
        assert {d.lower() for d in distributions[module]} & installed, module

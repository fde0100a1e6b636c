"""The compilation policy's tools (``airshipsim.jit``)."""

import json
import os
import subprocess
import sys

import numba
import pytest

from airshipsim.jit import compile_progress


def test_compile_progress_counts_what_numba_compiles_and_says_so():
    lines = []

    @numba.njit
    def twice(x):
        total = 0.0
        for _ in range(3):
            total += x
        return total - x

    with compile_progress(lines.append, every_s=0.001, announce="compiling, once"):
        assert twice(3.0) == 6.0
    assert lines.pop(0) == "compiling, once"  # said when the first function starts compiling
    assert lines[-1].startswith("compiled 1 function in ") and lines[-1].endswith("later runs load them from the cache")
    assert all("now " in line and "twice" in line for line in lines[:-1])  # the ticks name what compiles
    lines.clear()
    with compile_progress(lines.append, every_s=0.001):
        assert twice(4.0) == 8.0  # compiled already: nothing compiles, nothing is said
    assert lines == []


COMPILED_NAMES = """
import json, sys
from numba.core import event

import airshipsim

names = []


class Names(event.Listener):
    def on_start(self, ev):
        names.append(ev.data["dispatcher"].py_func.__qualname__)

    def on_end(self, ev):
        pass


with event.install_listener("numba:compile", Names()):
    airshipsim.simulate(sys.argv[1], simulation__duration=0.05)
print(json.dumps(names))
"""

SAMPLED_ONLY = {"fly_steps_sampled_wrench", "fly_steps_sampled_actuator", "last_derivative", "reach_limits",
                "allocated_command", "joseph_update"}  # the sampled step, the actuators' reach, the wind filter


@pytest.mark.slow
@pytest.mark.parametrize("scenario, shape_kernel, absent", [
    ("positioning-ideal", "fly_steps_continuous", SAMPLED_ONLY),
    ("positioning-actual", "fly_steps_sampled_wrench",
     {"fly_steps_continuous", "rk4_step_continuous", "fly_steps_sampled_actuator", "allocated_command"}),
])
def test_a_flight_compiles_only_the_loop_of_its_shape(tmp_path, scenario, shape_kernel, absent):
    """On an empty cache a flight compiles its own shape's kernel (``closed_loop.Shape``) and none
    of what only the other shapes run: the branches pruned before typing compile nothing."""
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"} | {"AIRSHIPSIM_CACHE_DIR": str(tmp_path)}
    done = subprocess.run([sys.executable, "-c", COMPILED_NAMES, scenario], env=env, capture_output=True, text=True,
                          timeout=900)
    assert done.returncode == 0, done.stderr
    names = set(json.loads(done.stdout.splitlines()[-1]))
    assert shape_kernel in names
    assert not names & absent, names & absent


def test_the_shape_a_scenario_names_is_the_shape_its_loop_flies():
    """``shape_of_scenario`` (which ``reproduce`` compiles by) agrees with the loop ``build_loop``
    makes, for each configuration and actuation mode; each shape has a kernel of its own name."""
    from airshipsim.sim.build import build_loop, shape_of_scenario
    from airshipsim.sim.closed_loop import loop_kernel, shape_of
    from airshipsim.sim.scenario import load_scenario

    shapes = set()
    for name, overrides in [("positioning-ideal", {}), ("positioning-actual", {}),
                            ("positioning-actual", {"actuation.mode": "actuator"}),
                            ("velocity-tracking", {"config": "ideal"})]:
        scenario = load_scenario(name, {**overrides, "simulation.duration": 1.0})
        shape = shape_of(build_loop(scenario, "bsmc").spec)
        assert shape_of_scenario(scenario) == shape
        shapes.add(shape)
    assert len(shapes) == 3
    assert len({shape.kernel_name for shape in shapes}) == 3
    assert len({loop_kernel(shape).py_func.__qualname__ for shape in shapes}) == 3

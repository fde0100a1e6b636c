"""A member of a prepared batch: what a run costs beside its flight once the scenario is prepared.

Prepares `mission-3d` (actual, BSMC) once and stacks the records of ten seeds, as `airshipsim.batch`
does; for each seed, draws the member's wind, turbulence and sensor noise (`draw`) and flies it into
its rows of the stack (`Loop.fly`), timing each part; then labels the ten members at once
(`stacked_result`).  Overhead per member = drawing + a tenth of the labelling.  Target (issue 11):
at most 10 ms.  Also prints what the member's normal numbers alone cost (as the draw takes them,
and from NumPy's generator), a flight into rows written before (what the first writes into the stack's fresh
memory cost) and one into fresh memory as NumPy allocates it (with its hint for huge pages, which
the stack declines: `record.small_pages_zeros`), and ten members of `airshipsim.batch` on one and on two threads against ten
`airshipsim.simulate` calls.

The whole measurement (preparation, ten members, labelling) is repeated (``--repeats``, 3 by
default) and the pass with the least overhead is printed, with the range of all passes: on a
shared machine a neighbour's load moves a pass by up to twice (9.2 to 23.2 ms a member in three
single-pass runs within ten minutes of 2026-12-20), and the least is the code's own cost, as
``timeit`` takes it.

    python benchmarks/bench_batch.py [--repeats 3]
"""

import argparse
import time

import numpy as np

import airshipsim
from airshipsim.normals import standard_normals
from airshipsim.sim.blocks.sensors import every
from airshipsim.sim.build import draw, prepare
from airshipsim.sim.ending import flight_message
from airshipsim.sim.record import Record, make_record_stack, member_record, record_shapes
from airshipsim.sim.result import stacked_result
from airshipsim.sim.scenario import resolve_scenario

SEEDS = range(1, 11)
TARGET_MS = 10.0


def timed(function):
    start = time.perf_counter()
    value = function()
    return value, time.perf_counter() - start


def member_pass(scenario) -> tuple:
    """One pass: seconds of the preparation, of a member's drawing, flight into its fresh rows and
    into rows written before (medians over the members), of labelling the members, and of a
    flight into fresh memory as NumPy allocates it; and the preparation."""
    prep, prepare_s = timed(lambda: prepare(scenario, "bsmc"))
    records = make_record_stack(len(SEEDS), prep.n, *prep.record_kind())
    winds, messages, parts = np.empty((len(SEEDS), prep.n + 1, 3)), [], []
    for i, seed in enumerate(SEEDS):
        loop, draw_s = timed(lambda seed=seed, i=i: draw(prep, seed, member_record(records, i)))
        done, fly_s = timed(loop.fly)
        _, again_s = timed(loop.fly)  # the same rows, written before
        winds[i] = loop.wind[:, 0:3]
        messages.append(flight_message(loop, done))
        parts.append((draw_s, fly_s, again_s))
    _, label_s = timed(lambda: stacked_result(scenario, "bsmc", prep.airship, prep.t, winds, records, prep.actuation.params.mode,
                                              "seed", list(SEEDS), messages, [prep.n + 1] * len(SEEDS)))
    hinted = Record(*[np.empty(shape) for shape in record_shapes(prep.n, *prep.record_kind())])
    _, hinted_s = timed(draw(prep, 1, hinted).fly)  # fresh memory as NumPy allocates it: huge pages hinted
    draw_s, fly_s, again_s = np.median(parts, axis=0)
    return (prepare_s, draw_s, fly_s, again_s, label_s, hinted_s), prep


def overhead_ms(timing: tuple) -> float:
    """A member's overhead beside its flight (ms): its drawing and its share of the labelling."""
    _, draw_s, _, _, label_s, _ = timing
    return (draw_s + label_s / len(SEEDS)) * 1e3


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="passes of the whole measurement (the least is printed)")
    repeats = max(parser.parse_args().repeats, 1)
    scenario = resolve_scenario("mission-3d", "actual")
    airshipsim.simulate(scenario, "bsmc", simulation__duration=1.0, mission__partial=True)  # compile or load
    passes = [member_pass(scenario) for _ in range(repeats)]
    overheads = [overhead_ms(timing) for timing, _ in passes]
    (prepare_s, draw_s, fly_s, again_s, label_s, hinted_s), prep = passes[int(np.argmin(overheads))]
    overhead = min(overheads)
    sensors = prep.scenario.sensors
    gps_fixes = prep.n // every(sensors.gps_rate, prep.context.dt) + 1
    normals = 14 * (prep.n + 1) + 6 * gps_fixes  # 9 sensor noise and 5 gust numbers a step, 6 a GPS fix
    out = np.empty(normals)
    rng = np.random.default_rng(0)
    numpy_s = min(timed(lambda: rng.standard_normal(out=out))[1] for _ in range(5))
    fast_s = min(timed(lambda: standard_normals(rng, normals))[1] for _ in range(5))
    print(f"mission-3d ({prep.n} steps), the least of {repeats} passes: prepared once in {prepare_s * 1e3:.0f} ms; "
          f"per member (median of {len(SEEDS)}): draw {draw_s * 1e3:.1f} ms, flight {fly_s * 1e3:.1f} ms into its fresh "
          f"rows of the stack ({again_s * 1e3:.1f} ms into rows written before, {hinted_s * 1e3:.1f} ms into fresh memory "
          f"as NumPy allocates it, with huge pages hinted); labelling the {len(SEEDS)} members "
          f"{label_s * 1e3:.1f} ms ({label_s / len(SEEDS) * 1e3:.1f} ms each)")
    print(f"overhead beside the flight: {overhead:.1f} ms per member ({overhead / TARGET_MS:.1f} x the target of "
          f"{TARGET_MS:g} ms: {'met' if overhead <= TARGET_MS else 'not met'}; passes "
          f"{', '.join(f'{o:.1f}' for o in overheads)} ms); the member's {normals / 1e6:.2f} M normal numbers alone: "
          f"{fast_s * 1e3:.1f} ms as the draw takes them (airshipsim.normals), {numpy_s * 1e3:.1f} ms from NumPy's "
          f"standard_normal (the same numbers)")
    _, one_s = timed(lambda: airshipsim.batch(scenario, "bsmc", seeds=SEEDS, workers=1))
    _, two_s = timed(lambda: airshipsim.batch(scenario, "bsmc", seeds=SEEDS, workers=2))
    _, single_s = timed(lambda: [airshipsim.simulate(scenario, "bsmc", seed=s) for s in SEEDS])
    print(f"{len(SEEDS)} members: airshipsim.batch {one_s:.2f} s on one thread, {two_s:.2f} s on two "
          f"({one_s / two_s:.2f} x); {len(SEEDS)} airshipsim.simulate calls {single_s:.2f} s ({single_s / one_s:.2f} x "
          f"the batch on one thread)")


if __name__ == "__main__":
    main()

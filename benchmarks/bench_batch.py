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

    python benchmarks/bench_batch.py
"""

import time

import numpy as np

import airshipsim
from airshipsim.normals import standard_normals
from airshipsim.sim.blocks.sensors import every
from airshipsim.sim.record import Record, make_record_stack, member_record, record_shapes
from airshipsim.sim.result import stacked_result
from airshipsim.sim.simulate import draw, flight_message, prepare, resolve_scenario

SEEDS = range(1, 11)
TARGET_MS = 10.0


def timed(function):
    start = time.perf_counter()
    value = function()
    return value, time.perf_counter() - start


def main():
    scenario = resolve_scenario("mission-3d", "actual")
    airshipsim.simulate(scenario, "bsmc", simulation__duration=1.0, mission__partial=True)  # compile or load
    prep, prepare_s = timed(lambda: prepare(scenario, "bsmc"))
    records = make_record_stack(len(SEEDS), prep.n, *prep.record_kind())
    winds, messages, parts = np.empty((len(SEEDS), prep.n + 1, 3)), [], []
    for i, seed in enumerate(SEEDS):
        loop, draw_s = timed(lambda: draw(prep, seed, member_record(records, i)))
        done, fly_s = timed(loop.fly)
        _, again_s = timed(loop.fly)  # the same rows, written before
        winds[i] = loop.wind[:, 0:3]
        messages.append(flight_message(loop, done))
        parts.append((draw_s, fly_s, again_s))
    _, label_s = timed(lambda: stacked_result(scenario, "bsmc", prep.airship, prep.t, winds, records, prep.act.mode,
                                              "seed", list(SEEDS), messages, [prep.n + 1] * len(SEEDS)))
    hinted = Record(*[np.empty(shape) for shape in record_shapes(prep.n, *prep.record_kind())])
    _, hinted_s = timed(draw(prep, 1, hinted).fly)  # fresh memory as NumPy allocates it: huge pages hinted
    draw_s, fly_s, again_s = np.median(parts, axis=0)
    overhead_ms = (draw_s + label_s / len(SEEDS)) * 1e3
    sensors = prep.scenario.sensors
    gps_fixes = prep.n // every(sensors.gps_rate, prep.dt) + 1
    normals = 14 * (prep.n + 1) + 6 * gps_fixes  # 9 sensor noise and 5 gust numbers a step, 6 a GPS fix
    out = np.empty(normals)
    rng = np.random.default_rng(0)
    numpy_s = min(timed(lambda: rng.standard_normal(out=out))[1] for _ in range(5))
    fast_s = min(timed(lambda: standard_normals(rng, normals))[1] for _ in range(5))
    print(f"mission-3d ({prep.n} steps): prepared once in {prepare_s * 1e3:.0f} ms; per member (median of "
          f"{len(SEEDS)}): draw {draw_s * 1e3:.1f} ms, flight {fly_s * 1e3:.1f} ms into its fresh rows of the stack "
          f"({again_s * 1e3:.1f} ms into rows written before, {hinted_s * 1e3:.1f} ms into fresh memory as NumPy "
          f"allocates it, with huge pages hinted); labelling the {len(SEEDS)} members "
          f"{label_s * 1e3:.1f} ms ({label_s / len(SEEDS) * 1e3:.1f} ms each)")
    print(f"overhead beside the flight: {overhead_ms:.1f} ms per member ({overhead_ms / TARGET_MS:.1f} x the "
          f"target of {TARGET_MS:g} ms); the member's {normals / 1e6:.2f} M normal numbers alone: "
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

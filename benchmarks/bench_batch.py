"""A member of a prepared batch: what a run costs beside its flight once the scenario is prepared.

Prepares `mission-3d` (actual, BSMC) once, then for each of ten seeds draws the member's wind,
turbulence and sensor noise (`draw`, into the record of the member before, as `airshipsim.batch`
does), flies it (`Loop.fly`), labels the result (`labelled_result`) and copies it into the stack
(`MemberStack.add`), timing each part; then ten members of `airshipsim.batch` against ten
`airshipsim.simulate` calls.  Target (issue 11): at most 10 ms of overhead per member.  Also
prints the floor of the drawing: NumPy's generator alone drawing the member's normal numbers.

    python benchmarks/bench_batch.py
"""

import time

import numpy as np

import airshipsim
from airshipsim.sim.result import labelled_result
from airshipsim.sim.simulate import MemberStack, draw, prepare, resolve_scenario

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
    parts, record, stack = [], None, None
    for i, seed in enumerate(SEEDS):
        loop, draw_s = timed(lambda: draw(prep, seed, record))  # into the last member's record, as batch does
        record = loop.record
        done, fly_s = timed(loop.fly)
        member, label_s = timed(lambda: labelled_result(loop.scenario, "bsmc", loop.airship, loop.t,
                                                        loop.wind[:, 0:3], loop.record, done, loop.mode, "completed"))
        stack = stack or MemberStack(member, len(SEEDS))
        _, stack_s = timed(lambda: stack.add(i, member))
        parts.append((draw_s, fly_s, label_s, stack_s))
    draw_s, fly_s, label_s, stack_s = np.median(parts, axis=0)
    overhead_ms = (draw_s + label_s + stack_s) * 1e3
    normals = 20 * (prep.n + 1)  # 15 sensor noise and 5 gust numbers a step
    out = np.empty(normals)
    rng = np.random.default_rng(0)
    floor_s = min(timed(lambda: rng.standard_normal(out=out))[1] for _ in range(5))
    print(f"mission-3d ({prep.n} steps): prepared once in {prepare_s * 1e3:.0f} ms; per member (median of "
          f"{len(SEEDS)}): draw {draw_s * 1e3:.1f} ms, flight {fly_s * 1e3:.1f} ms, labelling {label_s * 1e3:.1f} ms, "
          f"stacking {stack_s * 1e3:.1f} ms")
    print(f"overhead beside the flight: {overhead_ms:.1f} ms per member ({overhead_ms / TARGET_MS:.1f} x the "
          f"target of {TARGET_MS:g} ms); NumPy's generator alone takes {floor_s * 1e3:.1f} ms for the member's "
          f"{normals / 1e6:.2f} M normal numbers (the draw takes them from the same streams, compiled)")
    member_bytes = sum(v.values.nbytes for v in member.data_vars.values())
    fresh = np.empty(member_bytes // 8)
    _, fresh_s = timed(lambda: fresh.fill(1.0))
    _, again_s = timed(lambda: fresh.fill(2.0))
    print(f"writing a member's {member_bytes / 1e6:.0f} MB into fresh memory: {fresh_s * 1e3:.1f} ms; "
          f"written again: {again_s * 1e3:.1f} ms (the first touches are most of the stacking)")
    _, batch_s = timed(lambda: airshipsim.batch(scenario, "bsmc", seeds=SEEDS))
    _, single_s = timed(lambda: [airshipsim.simulate(scenario, "bsmc", seed=s) for s in SEEDS])
    print(f"{len(SEEDS)} members: airshipsim.batch {batch_s:.2f} s, {len(SEEDS)} airshipsim.simulate calls "
          f"{single_s:.2f} s ({single_s / batch_s:.2f} x)")


if __name__ == "__main__":
    main()

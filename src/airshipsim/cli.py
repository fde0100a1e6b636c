"""The ``airshipsim`` command line."""

import argparse
import math
import os
import sys
import textwrap
import threading
from pathlib import Path

import airshipsim.interrupts as interrupts
from airshipsim.control.registry import CONTROLLERS
from airshipsim.io.errors import InputError, WriteError
from airshipsim.memory import keep_freed_memory
from airshipsim.model.ranges import MAX_AIRSPEED, MAX_ANGLE_DEG, MAX_RUNS, MAX_WIND
from airshipsim.model.state import DOWN, Q2
from airshipsim.version import __version__


def number(kind=float, low=None, strict=False, high=None):
    """An argparse type: a finite ``kind`` (float or int), at least ``low`` (above it if ``strict``)
    and at most ``high``."""
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r}: expected {'an integer' if kind is int else 'a number'}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r}: expected a finite number")
        if low is not None and (value <= low if strict else value < low):
            raise argparse.ArgumentTypeError(f"{text!r}: expected a value {'>' if strict else '>='} {low}")
        if high is not None and value > high:
            raise argparse.ArgumentTypeError(f"{text!r}: expected a value <= {high:g}")
        return value

    return parse


def _workers(requested):
    """``--workers``: at most the core count (a note says when capped)."""
    cores = os.cpu_count() or 1
    if requested is not None and requested > cores:
        print(f"airshipsim: note: --workers {requested} capped at the {cores} cores of this machine", file=sys.stderr)
        return cores
    return requested


def _modes(args):
    import numpy as np

    from airshipsim.analysis.modes import mode_table, plot_modes
    from airshipsim.io.outputs import check_output_folder, write_csv
    from airshipsim.model.airship import load_airship

    airship = load_airship(args.airship)
    out = check_output_folder(args.out)
    table = mode_table(np.arange(0.0, args.max_airspeed + 1e-9, args.step), airship=airship, mode=args.mode)
    write_csv(out / "modes.csv", [{"airspeed_m_s": m.airspeed, "mode": m.name, "real_1_s": f"{m.eigenvalue.real:.6g}",
                                   "imag_rad_s": f"{m.eigenvalue.imag:.6g}", "period_s": f"{m.period:.4g}",
                                   "damping_ratio": f"{m.damping:.4g}"} for m in table])
    plot_modes(table, out / "modes.png")
    hover = [m for m in table if m.airspeed == 0.0]
    for m in hover:
        print(f"hover: {m.name:15s} period {m.period:7.1f} s")
    print(f"wrote {out / 'modes.csv'} and {out / 'modes.png'}")


def _linearize(args):
    import numpy as np

    from airshipsim.analysis.linearize import linearize
    from airshipsim.analysis.modes import classify
    from airshipsim.io.outputs import atomic_output, check_output_file
    from airshipsim.model.airship import load_airship

    out = check_output_file(args.out, "linear model", suffixes=(".npz", ".mat")) if args.out else None
    sys = linearize(airspeed=args.airspeed, wind_speed=args.wind, wind_from_deg=args.wind_from, mode=args.mode,
                    airship=load_airship(args.airship))
    point = sys.trim
    print(f"{point.airship.name} linearised at airspeed {point.airspeed:.2f} m/s ({args.mode} mode; "
          f"{len(sys.state_labels)} states, Euler angles for the attitude)")
    print(f"{'mode':18s} {'eigenvalue (1/s)':>24s} {'frequency (rad/s)':>18s} {'damping':>8s} {'period (s)':>11s}  "
          "dominant states")
    for m in classify(sys, point.airspeed):
        value = f"{m.eigenvalue.real:.4g} {'+-' if m.eigenvalue.imag else '  '} {abs(m.eigenvalue.imag):.4g}j"
        period = f"{m.period:.1f}" if np.isfinite(m.period) else "-"
        print(f"{m.name:18s} {value:>24s} {m.frequency:18.4g} {m.damping:8.3f} {period:>11s}  {', '.join(m.dominant)}")
    if out is None:
        return
    names = {"states": np.array(sys.state_labels), "inputs": np.array(sys.input_labels),
             "outputs": np.array(sys.output_labels)}
    matrices = {"A": sys.A, "B": sys.B, "C": sys.C, "D": sys.D, "x_trim": point.X,
                "u_trim": point.actuators if point.actuators is not None else point.wrench}
    with atomic_output(out) as tmp:
        if out.suffix == ".npz":
            with open(tmp, "wb") as handle:
                np.savez(handle, **matrices, **names)
        else:
            from scipy.io import savemat

            savemat(tmp, {**matrices, **{k: np.array(v, dtype=object) for k, v in names.items()}})
    print(f"wrote {out}: A, B, C, D, the trim state and input, and the names of states, inputs and outputs")


def _trim(args):
    import numpy as np

    from airshipsim.analysis.trim import trim
    from airshipsim.model.airship import WRENCH_NAMES, load_airship

    point = trim(airspeed=args.airspeed, wind_speed=args.wind, wind_from_deg=args.wind_from,
                 mode=args.mode, airship=load_airship(args.airship), grouping=args.grouping)
    theta = np.degrees(2 * np.arcsin(point.X[Q2]))
    ground = point.airspeed - args.wind  # nose into the wind
    flight = "hover" if args.airspeed is None else "level flight"
    print(f"{point.airship.name} trim, {flight} into the wind ({args.wind:g} m/s from {args.wind_from:g} deg): airspeed "
          f"{point.airspeed:.2f} m/s, ground speed {abs(ground):.2f} m/s, pitch {theta:.2f} deg, altitude "
          f"{-point.X[DOWN]:.0f} m; residual {point.residual:.1e} (N, N m)")
    print("wrench:    " + "  ".join(f"{n} {v:8.3f} {'N' if i < 3 else 'N m'}"
                                    for i, (n, v) in enumerate(zip(WRENCH_NAMES, point.wrench))))
    if point.actuators is not None:
        u = point.actuators
        print(f"surfaces:  delta_e {np.degrees(u[0]):7.2f} deg  delta_r {np.degrees(u[1]):7.2f} deg")
        print("thrust:    " + "  ".join(f"delta_{i + 1} {u[2 + i]:6.2f} N" for i in range(4)))
        print("tilt:      " + "  ".join(f"delta_v{i + 1} {np.degrees(u[6 + i]):6.1f} deg" for i in range(4)))


def _airship(args):
    from airshipsim.model.airship import derived_table, load_airship

    airship = load_airship(args.airship)
    if args.envelope:
        return _envelope(args, airship)
    if args.coefficients:
        return _coefficients(args, airship)
    if args.out or args.airspeed:
        raise InputError("airship: --out and --airspeed go with --coefficients or --envelope")
    print(derived_table(airship))
    print(f"\n(the airship file: {airship.source}; \"physics.md N\" is section N of docs/physics.md, "
          "the project's physics reference, also on the documentation site)")


def _coefficients(args, airship):
    from airshipsim.io.outputs import check_output_file, write_csv
    from airshipsim.model.coefficients import COLUMNS, format_cuts, static_coefficients

    if args.airspeed and len(args.airspeed) > 1:
        raise InputError("airship --coefficients: --airspeed takes one airspeed (m/s)")
    airspeed = args.airspeed[0] if args.airspeed else 5.0
    if airspeed <= 0:
        raise InputError(f"airship --coefficients --airspeed {airspeed:g}: expected an airspeed above 0 m/s")
    out = check_output_file(args.out, "coefficient table", inputs=(airship.source,), suffixes=(".csv",)) if args.out else None
    rows = static_coefficients(airship, airspeed=airspeed)
    print(f"{airship.name} static coefficients at {airspeed:g} m/s, rho = {airship.rho_ref:.4f} kg/m^3; "
          "body axes FRD, forces on qbar V^(2/3), moments on qbar V about the CV")
    print(format_cuts(rows))
    if out:
        write_csv(out, rows, COLUMNS)
        print(f"wrote {out} ({len(rows)} rows: every alpha and beta from -20 to 20 deg)")


SCENARIO_SUMMARY_WIDTH = 100  # characters of a description in the scenario list, cut at a word
MIN_MODES_STEP = 0.01  # m/s: modes over the model's airspeeds in at most 3000 trims
ENVELOPE_AIRSPEEDS = (0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 15.0)  # m/s, airship --envelope


def _envelope(args, airship):
    from airshipsim.analysis.envelope import COLUMNS, format_envelope, plot_envelope, wrench_envelope
    from airshipsim.io.outputs import FIGURE_FORMATS, check_output_file, write_csv

    out = check_output_file(args.out, "envelope table or figure", inputs=(airship.source,),
                            suffixes=(".csv", *FIGURE_FORMATS)) if args.out else None
    rows = wrench_envelope(args.airspeed or ENVELOPE_AIRSPEEDS, airship)
    print(f"{airship.name}: the wrench its actuators reach in level flight, rho = {airship.rho_ref:.4f} kg/m^3 "
          "(alone: the others free; at trim: the others at the level-flight trim; allocation: within the "
          "allocation's bounds, what actuator mode flies; paper: results.tex)")
    print(format_envelope(rows))
    print("Fy comes from the rudders alone: no thruster pushes sideways, so the paper's 30 N at every speed "
          "implies a lateral thrust source this model does not have.")
    if out is None:
        return
    if out.suffix.lower() == ".csv":
        write_csv(out, rows, list(COLUMNS))
    else:
        plot_envelope(rows, out)
    print(f"wrote {out}")


def _scenarios(args):
    from airshipsim.sim.scenario import bundled_scenarios, load_scenario, scenario_toml

    if args.show:
        scenario = load_scenario(args.show, _parse_sets(args.set))
        print(f"# {scenario.name}, fully resolved (every key, defaults included; docs/scenarios.md says what "
              "each means): save it and edit it to make your own")
        print(scenario_toml(scenario), end="")
        return
    for name, path in sorted(bundled_scenarios().items()):
        scenario = load_scenario(path)
        summary = textwrap.shorten(scenario.description, SCENARIO_SUMMARY_WIDTH, placeholder=" ...")
        print(f"{name:20s} {scenario.config:6s} {summary}")


def _parse_sets(pairs):
    from airshipsim.sim.scenario import parse_value

    overrides = {}
    for pair in pairs or []:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise InputError(f"--set {pair!r}: expected KEY=VALUE, for example wind.speed=3.0")
        overrides[key.strip()] = parse_value(value.strip())
    return overrides


def _simulate(args):
    from airshipsim.io.outputs import check_output_file, safe_file_name
    from airshipsim.jit import compile_progress
    from airshipsim.sim.files import save_result
    from airshipsim.sim.scenario import load_scenario
    from airshipsim.sim.simulate import simulate

    overrides = _parse_sets(args.set)
    if args.config:
        overrides["config"] = args.config
    if args.seed is not None:
        overrides["simulation.seed"] = args.seed
    scenario = load_scenario(args.scenario, overrides)
    out = check_output_file(args.out or f"{safe_file_name(scenario.name)}-{args.controller}.nc", "NetCDF result",
                            inputs=(args.scenario, scenario.airship), suffixes=(".nc",))
    with compile_progress(lambda line: print(f"airshipsim: {line}", file=sys.stderr)):
        result = simulate(scenario, controller=args.controller)
    save_result(result, out, dtype=args.precision)
    print(f"{scenario.name} / {args.controller} / {scenario.config}: {result.attrs['message']}")
    for line in _flight_summary(result):
        print(f"  {line}")
    print(f"wrote {out}")
    from airshipsim.sim.result import ExitStatus

    return 0 if ExitStatus(result.attrs["status"]).flown else 1


def _flight_summary(result) -> list[str]:
    """The numbers a user compares between flights, a line each (metrics/run.py)."""
    from airshipsim.metrics.run import AXES, run_metrics

    m = run_metrics(result, result.attrs["wrench_limits"])
    lines = [f"distance to the reference: RMS {m['rms_distance_m']:.2f} m, largest {m['max_distance_m']:.2f} m, "
             f"at the end {m['final_distance_m']:.2f} m; velocity error RMS {m['rms_velocity_error_m_s']:.2f} m/s"]
    if result.attrs["mission_kind"] == "positioning":
        radius = float(result.attrs["radius"])
        lines.append(f"reaches the {radius:g} m circle at {m['settling_time_s']:.1f} s for good"
                     if m["settling_time_s"] == m["settling_time_s"] else f"never reaches the {radius:g} m circle for good")
    saturated = [f"{a} {m[f'saturated_{a}_s']:.1f} s in {m[f'saturation_episodes_{a}']} episodes" for a in AXES
                 if m[f"saturation_episodes_{a}"]]
    limits = "its limit" if result.attrs.get("limits_flown") != "actuators" else "the paper's limit"
    lines.append(f"command beyond {limits}: " + (", ".join(saturated) if saturated else "never"))
    return lines


def _reproduce(args):
    from airshipsim.reproduce.main import reproduce

    result = reproduce(Path(args.out), quick=args.quick, workers=_workers(args.workers), seeds=args.seeds,
                       sensitivity=args.sensitivity)
    for row in result["claims"]:
        dependent = ", seed-dependent" if row["seed_dependent"] else ""
        print(f"  claim {row['id']:2d} ({row['section']}): {row['verdict']:13s} holds in {row['share_holds']:4.0%} "
              f"of {row['seeds']:2d} seed(s){dependent}, calm: {row['verdict_calm']:13s} {row['claim']}")
    print(result["summary"])
    c = result["counts"]
    dependent = sum(bool(row["seed_dependent"]) for row in result["claims"])
    print(f"{c['holds']} of {len(result['claims'])} claims hold, {c['no effect']} no effect, {c['indeterminate']} "
          f"indeterminate, {c['contradicted']} contradicted (over {result['seeds']} seeds; {dependent} seed-dependent) "
          f"in {result['flights']} flights; report: {Path(args.out) / 'report.html'}")


def _sweep(args):
    from airshipsim.studies.engine import sweep
    from airshipsim.studies.flights import FAILED

    table = sweep(args.sweep, out=args.out, workers=_workers(args.workers), scheduler=args.scheduler,
                  resume=args.resume, force=args.force, keep_series=args.keep_series, max_runs=args.max_runs)
    completed = table.status.eq("completed")
    for controller, runs in table.groupby("controller", sort=False):
        done = completed[runs.index]
        rms = runs.rms_distance_m[done] if "rms_distance_m" in runs else runs.run_id[:0]
        summary = f", RMS distance median {rms.median():.2f} m, worst {rms.max():.2f} m" if len(rms) else ""
        print(f"  {controller:10s} {int(done.sum()):5d} of {len(runs)} runs completed{summary}")
    print(f"wrote {Path(args.out) / 'runs.parquet'} ({len(table)} runs) and {Path(args.out) / 'report.html'}")
    failed = table[table.status.isin(FAILED)]
    if failed.empty:
        return 0
    first = failed.iloc[0]
    print(f"airshipsim: error: {len(failed)} of {len(table)} runs failed (status {' or '.join(FAILED)}, not a flight's "
          f"outcome); the first, run {first.run_id} ({first.controller}): {first.message}", file=sys.stderr)
    return 1


def _tune(args):
    from airshipsim.studies.tune import parse_range, tune

    if args.study is not None:
        from airshipsim.studies.fair import fair_comparison

        fair_comparison(Path(args.out), trials=args.trials, workers=_workers(args.workers), scheduler=args.scheduler,
                        resume=args.resume, sampler_seed=args.sampler_seed)
        return 0
    if args.scenario is None or args.controller is None or args.seeds is None or args.trials is None:
        raise InputError("tune: give SCENARIO, --controller, --trials and --seeds (or --study fair-comparison)")
    result = tune(args.scenario, args.controller, args.trials, args.seeds, args.out,
                  validate_seeds=args.validate_seeds, workers=_workers(args.workers), scheduler=args.scheduler,
                  resume=args.resume, cost=args.cost, sampler_seed=args.sampler_seed, overrides=_parse_sets(args.set),
                  ranges=dict(parse_range(r) for r in args.range or []))
    gains = ", ".join(f"{name} {value:.4g}" for name, value in result["best"].items())
    print(f"best of {result['trials']} trials: mean cost {result['best_cost']:.4g} m over the training seeds; {gains}")
    validation = result["validation"]
    if validation:
        v = validation["improvement"]
        print(f"validation on {validation['seeds']} unseen seeds: scenario's gains "
              f"{validation['cost_scenario_gains']['mean']:.4g} m, tuned {validation['cost_tuned']['mean']:.4g} m, "
              f"improvement {v['mean']:.4g} m (95 %: {v['low']:.4g} to {v['high']:.4g})")
    print(f"wrote {Path(args.out) / 'trials.parquet'}, tuned.toml, {'validation.csv, ' if validation else ''}"
          "report.html")
    return 0


def _export(args):
    from airshipsim.io.outputs import check_output_file
    from airshipsim.sim.files import export_result, open_result

    ds = open_result(args.result)
    out = check_output_file(args.out or Path(args.result).with_suffix(f".{args.format}"), f"{args.format} export",
                            inputs=(args.result,), suffixes=(f".{args.format}",))
    export_result(ds, out, args.format)
    print(f"wrote {out} ({ds.sizes['time']} samples)")


def _plot(args):
    from airshipsim.io.outputs import FIGURE_FORMATS, check_output_file, save_figure
    from airshipsim.plots.run import FIGURES
    from airshipsim.plots.style import plt
    from airshipsim.sim.files import open_result

    ds = open_result(args.result)
    kinds = list(FIGURES) if args.kind == "all" else [args.kind]
    stem = Path(args.out) if args.out else Path(args.result).with_suffix(".png")
    targets = {kind: check_output_file(args.out if args.out and len(kinds) == 1 else
                                       stem.with_name(f"{stem.stem}-{kind}{stem.suffix or '.png'}"), "figure",
                                       inputs=(args.result,), suffixes=FIGURE_FORMATS)
               for kind in kinds}
    for kind, out in targets.items():
        try:
            fig = FIGURES[kind](ds)
        except (KeyError, ValueError) as exc:
            if len(kinds) == 1:
                raise InputError(f"{args.result}: cannot draw '{kind}': {exc}") from None
            print(f"skipped {kind}: {exc}")
            continue
        save_figure(fig, out)
        plt.close(fig)  # every kind's figure in turn: none is kept open
        print(f"wrote {out}")


def _trim_point_arguments(parser, mode_help: str):
    """The flight condition of a trim point: airspeed, wind, input mode, airship file."""
    parser.add_argument("--airspeed", type=number(float, 0.0, high=MAX_AIRSPEED), default=None,
                        help=f"m/s, at most {MAX_AIRSPEED:g} (default: hover in the wind)")
    parser.add_argument("--wind", type=number(float, 0.0, high=MAX_WIND), default=0.0,
                        help=f"wind speed, m/s, at most {MAX_WIND:g} (default 0)")
    parser.add_argument("--wind-from", type=number(float, -MAX_ANGLE_DEG, high=MAX_ANGLE_DEG), default=0.0,
                        help="direction the wind blows from, deg (default 0)")
    parser.add_argument("--mode", choices=("wrench", "actuator"), default="wrench", help=mode_help)
    parser.add_argument("--airship", help="airship parameter file (default: bundled NOAMAY)")


def _described(add_parser):
    """``add_parser`` whose command's own ``--help`` opens with its one-line help."""
    def add(name, **kw):
        kw.setdefault("description", kw.get("help"))
        return add_parser(name, **kw)

    return add


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="airshipsim", description=__doc__.strip() + " " +
                                     "Robotic-airship simulation and unified BS/SMC/BSMC control.")
    parser.add_argument("--version", action="version", version=f"airshipsim {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser = _described(sub.add_parser)

    modes = sub.add_parser("modes", help="eigenvalues of the linearised airship over airspeed, with a plot")
    modes.add_argument("--out", default="modes", help="output folder (default: modes; results is the reproduction's)")
    modes.add_argument("--max-airspeed", type=number(float, 0.0, high=MAX_AIRSPEED), default=15.0,
                       help=f"m/s, at most {MAX_AIRSPEED:g} (default 15)")
    modes.add_argument("--step", type=number(float, MIN_MODES_STEP, high=MAX_AIRSPEED), default=0.5,
                       help=f"airspeed step, m/s, at least {MIN_MODES_STEP:g} (default 0.5)")
    modes.add_argument("--mode", choices=("wrench", "actuator"), default="wrench",
                       help="inputs: the wrench Fx..Mz (N, N m) or the ten actuators (rad, N) (default: wrench)")
    modes.add_argument("--airship", help="airship parameter file (default: bundled NOAMAY)")
    modes.set_defaults(run=_modes)

    rep = sub.add_parser("reproduce", help="every figure, metric and claim of the paper's section IV")
    rep.add_argument("--out", default="results", help="output folder (default: results)")
    rep.add_argument("--quick", action="store_true", help="shortened runs (for CI); every output is still written")
    rep.add_argument("--workers", type=number(int, 1), default=None, help="parallel processes (default: every core)")
    rep.add_argument("--seeds", type=number(int, 1), default=None,
                     help="turbulence seeds per turbulent case, 1..N (default 40; --quick: 3)")
    rep.add_argument("--sensitivity", action="store_true",
                     help="also each claim with one assumption changed at a time (sensitivity.csv; 10 seeds each)")
    rep.set_defaults(run=_reproduce)

    scen = sub.add_parser("scenarios", help="list the bundled scenarios, or print one fully resolved (--show)")
    scen.add_argument("--show", metavar="NAME", help="print this scenario (a bundled name or a file) fully resolved, "
                      "as TOML: a template to copy")
    scen.add_argument("--set", action="append", metavar="KEY=VALUE", help="with --show: override a key first")
    scen.set_defaults(run=_scenarios)

    simulate = sub.add_parser("simulate", help="fly a scenario with a controller and write the result (NetCDF)")
    simulate.add_argument("scenario", help="a bundled scenario name (see 'airshipsim scenarios') or a TOML file")
    simulate.add_argument("--controller", choices=tuple(CONTROLLERS), default="bsmc",
                          help="; ".join(f"{name}: {c.description}" for name, c in CONTROLLERS.items())
                          + " (default: bsmc)")
    simulate.add_argument("--config", choices=("ideal", "actual"),
                          help="override the scenario's configuration preset (its [configuration] keys still win)")
    simulate.add_argument("--seed", type=number(int, 0), help="override the scenario's seed")
    simulate.add_argument("--set", action="append", metavar="KEY=VALUE",
                          help="override a scenario key by its dotted path (repeatable), e.g. wind.speed=3")
    simulate.add_argument("--out", help="output NetCDF file (default SCENARIO-CONTROLLER.nc)")
    simulate.add_argument("--precision", choices=("float32", "float64"), default="float32",
                          help="of the file's values (default float32: 7 digits, a third of the size; zlib-compressed "
                          "NetCDF-4 either way)")
    simulate.set_defaults(run=_simulate)

    sw = sub.add_parser("sweep", help="a Monte Carlo study or parameter sweep (runs.parquet, report.html)")
    sw.add_argument("sweep", help="a sweep file (TOML) or a bundled sweep's name (robustness)")
    sw.add_argument("--out", required=True, help="output folder (finished runs there are kept and skipped)")
    sw.add_argument("--workers", type=number(int, 1), default=None, help="processes (default: every core)")
    sw.add_argument("--scheduler", metavar="ADDRESS|local", help="run on a Dask cluster: a scheduler address "
                    "(tcp://host:8786) or 'local' for a LocalCluster of --workers processes (needs airshipsim[cluster])")
    sw.add_argument("--resume", action="store_true", help="demand that OUT holds this sweep started before")
    sw.add_argument("--force", action="store_true", help="OUT holds another sweep: discard its runs and start anew")
    sw.add_argument("--max-runs", type=number(int, 1), default=MAX_RUNS, metavar="N",
                    help=f"refuse a sweep of more than N runs before expanding it (default {MAX_RUNS:,})")
    sw.add_argument("--keep-series", action="store_true", help="also keep every run's time series "
                    "(OUT/series/chunk-NNNNN.nc, one NetCDF file per chunk; large: ~50 MB per 495 s run)")
    sw.set_defaults(run=_sweep)

    tn = sub.add_parser("tune", help="tune a controller's gains (Optuna TPE) on training seeds, validated on others")
    tn.add_argument("scenario", nargs="?", help="a bundled scenario name or a TOML file")
    tn.add_argument("--controller", choices=tuple(CONTROLLERS),
                    help="the controller whose gains are searched (its search space: docs/tuning.md)")
    tn.add_argument("--trials", type=number(int), help="trials of the study (each flies every training seed)")
    tn.add_argument("--seeds", metavar="A-B", help="training seeds (A-B inclusive, or A,B,C), flown by every trial")
    tn.add_argument("--validate-seeds", metavar="A-B", help="seeds the best gains and the scenario's own are flown "
                    "on afterwards (validation.csv), disjoint from the training seeds")
    tn.add_argument("--out", required=True, help="output folder (its journal.log resumes a killed study)")
    tn.add_argument("--workers", type=number(int, 1), default=None, help="processes (default: every core)")
    tn.add_argument("--scheduler", metavar="ADDRESS|local", help="a Dask scheduler address or 'local' "
                    "(needs airshipsim[cluster])")
    tn.add_argument("--resume", action="store_true", help="continue the study in OUT, keeping its finished trials")
    tn.add_argument("--cost", metavar="MODULE:FUNCTION", help="a cost(result) -> float of the labelled result "
                    "instead of the default J (docs/tuning.md)")
    tn.add_argument("--sampler-seed", type=number(int, 0), default=0, help="the TPE sampler's seed (default 0)")
    tn.add_argument("--set", action="append", metavar="KEY=VALUE", help="override a scenario key (repeatable)")
    tn.add_argument("--range", action="append", metavar="NAME=LOW:HIGH", help="a gain's search range over the "
                    "declared one (repeatable), e.g. K1_position=0.05:1")
    tn.add_argument("--study", choices=("fair-comparison",), help="the bundled study: BS, SMC, BSMC, PID and LQR "
                    "tuned alike on positioning-actual and mission-3d (--trials each, default 100)")
    tn.set_defaults(run=_tune)

    export = sub.add_parser("export", help="a result (NetCDF) as CSV, MATLAB .mat or Parquet")
    export.add_argument("result", help="a result file written by 'airshipsim simulate' (.nc)")
    export.add_argument("--format", choices=("csv", "mat", "parquet"), required=True,
                        help="csv: a header of names [units]; mat: one variable per signal (scipy.io, for "
                        "MATLAB and Simulink); parquet: for data tools, units in the file's metadata")
    export.add_argument("--out", help="output file (default: RESULT with the format's suffix)")
    export.set_defaults(run=_export)

    plot = sub.add_parser("plot", help="the standard figures of any run (a result file: .nc, .parquet, .mat, .csv)")
    plot.add_argument("result", help="a result file written by 'airshipsim simulate' (or exported)")
    plot.add_argument("--kind", choices=("path", "path3d", "responses", "forces", "phase", "lyapunov", "all"),
                      default="path", help="all: every kind, RESULT-KIND.png (or OUT-KIND.SUFFIX); "
                      "path: North-East with the reference (and the virtual circle); path3d; "
                      "responses: N, E, altitude and attitude against time; forces: the six wrench axes, commanded "
                      "and acting, with the run's limits; phase: the North error plane with the sliding line "
                      "z2 = 0; lyapunov: V and dV/dt (default: path)")
    plot.add_argument("--out", help="image file, its format from the suffix (default RESULT-KIND.png)")
    plot.set_defaults(run=_plot)

    ship = sub.add_parser("airship", help="print the airship's derived quantities (mass, CG, inertia, M, ...), "
                          "its static aerodynamic coefficients or the wrench its actuators can reach")
    ship.add_argument("--airship", help="airship parameter file (default: bundled NOAMAY)")
    ship.add_argument("--coefficients", action="store_true",
                      help="print the coefficients of hull, fins and total over alpha (beta = 0) and beta "
                           "(alpha = 0), -20 to 20 deg every 2 deg; --out writes every (alpha, beta) pair")
    ship.add_argument("--envelope", action="store_true",
                      help="print the wrench the actuators reach per axis over airspeed, beside the paper's limits "
                           "(docs/model.md)")
    ship.add_argument("--airspeed", type=number(float, 0.0, high=MAX_AIRSPEED), nargs="+",
                      help="m/s: one for --coefficients (default 5, above 0), any for --envelope (default 0 to 15), "
                           f"at most {MAX_AIRSPEED:g}")
    ship.add_argument("--out", help="--coefficients: a CSV file (part, alpha_deg, beta_deg, CX, ..., Cn); --envelope: "
                                    "a CSV table or a .png, .svg or .pdf figure")
    ship.set_defaults(run=_airship)

    lin = sub.add_parser("linearize", help="the linear model at a trim point: its modes, and A, B, C, D to a file")
    _trim_point_arguments(lin, "inputs: the wrench Fx..Mz (N, N m) or the ten actuators (rad, N) (default: wrench)")
    lin.add_argument("--out", help="a .npz (NumPy) or .mat (MATLAB) file for A, B, C, D and the names")
    lin.set_defaults(run=_linearize)

    trim = sub.add_parser("trim", help="trim for level flight or hover and print the inputs")
    _trim_point_arguments(trim, "solve for the wrench (N, N m) or for the ten actuators and the pitch "
                          "(default: wrench)")
    trim.add_argument("--grouping", default="independent", help="actuator mode: how the four thrusters are "
                      "grouped in the allocation (default: independent)",
                      choices=("collective", "longitudinal", "lateral", "independent"))
    trim.set_defaults(run=_trim)
    return parser


def main(argv=None) -> int:
    """Run a command: 0 done, 1 a flight diverged, runs failed or an output could not be written,
    2 bad input, 130 Ctrl-C, 141 the reader of its output went away, 143 SIGTERM.  A signal stops
    the command at a safe point (``airshipsim.interrupts``) and outputs are written whole or not
    at all, so an interrupt leaves every finished file and no partial one.  ``argv`` None: the
    process's own command line, whose process keeps the signal handlers."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # argparse: --help, --version (0) or a bad argument (2, its message printed)
        return exc.code
    keep_freed_memory()  # this process is the command's own
    if threading.current_thread() is not threading.main_thread():  # no signal reaches another thread
        return _run(args)
    status = 0
    try:
        with interrupts.on_signals(restore=argv is not None):
            status = _run(args)
    except interrupts.Interrupted:
        pass
    except Exception:  # noqa: BLE001 - what an interrupt broke where it landed (a pool, a writer) is the interrupt
        if interrupts.received() is None:
            raise
    stopped = interrupts.received()
    if stopped is None:
        return status
    print(f"airshipsim: stopped by {stopped[0]}; the files already written are whole, none is half-written",
          file=sys.stderr)
    return stopped[1]


BROKEN_PIPE = 141  # 128 + SIGPIPE: what a shell reports for a command whose reader closed the pipe


def _run(args) -> int:
    """The command's exit status; bad input is one line (status 2)."""
    try:
        return args.run(args) or 0
    except InputError as exc:
        if interrupts.received() is None:
            print(f"airshipsim: error: {exc}", file=sys.stderr)
        return 2
    except WriteError as exc:  # a full disk, a file too large: what was written before stays whole
        if interrupts.received() is None:
            print(f"airshipsim: error: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # the reader of the output went away (| head): nothing more to say
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # the final flush must not fail again
        return BROKEN_PIPE


"""The ``airshipsim`` command line."""

import argparse
import sys
from pathlib import Path

from airshipsim import __version__
from airshipsim.io.errors import InputError


def _modes(args):
    import csv

    import numpy as np

    from airshipsim.analysis.modes import mode_table, plot_modes
    from airshipsim.model.airship import load_airship

    airship = load_airship(args.airship)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    table = mode_table(np.arange(0.0, args.max_airspeed + 1e-9, args.step), airship=airship, mode=args.mode)
    with open(out / "modes.csv", "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["airspeed_m_s", "mode", "real_1_s", "imag_rad_s", "period_s", "damping_ratio"])
        for m in table:
            writer.writerow([m.airspeed, m.name, f"{m.eigenvalue.real:.6g}", f"{m.eigenvalue.imag:.6g}",
                             f"{m.period:.4g}", f"{m.damping:.4g}"])
    plot_modes(table, out / "modes.png")
    hover = [m for m in table if m.airspeed == 0.0]
    for m in hover:
        print(f"hover: {m.name:15s} period {m.period:7.1f} s")
    print(f"wrote {out / 'modes.csv'} and {out / 'modes.png'}")


def _trim(args):
    import numpy as np

    from airshipsim.analysis.trim import trim
    from airshipsim.model.airship import ACTUATOR_NAMES, WRENCH_NAMES, load_airship

    point = trim(airspeed=args.airspeed, wind_speed=args.wind, wind_from_deg=args.wind_from,
                 mode=args.mode, airship=load_airship(args.airship), configuration=args.configuration)
    theta = np.degrees(2 * np.arcsin(point.X[11]))
    print(f"trim: airspeed {point.airspeed:.3f} m/s, pitch {theta:.3f} deg, residual {point.residual:.2e}")
    for name, value in zip(WRENCH_NAMES, point.wrench):
        print(f"  {name:3s} {value:10.4f}")
    if point.actuators is not None:
        for name, value in zip(ACTUATOR_NAMES, point.actuators):
            print(f"  {name:8s} {value:10.4f}")


def _airship(args):
    from airshipsim.model.airship import derived_table, load_airship

    print(derived_table(load_airship(args.airship)))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="airshipsim", description=__doc__.strip() + " " +
                                     "Robotic-airship simulation and unified BS/SMC/BSMC control.")
    parser.add_argument("--version", action="version", version=f"airshipsim {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    modes = sub.add_parser("modes", help="eigenvalues of the linearised airship over airspeed, with a plot")
    modes.add_argument("--out", default="results", help="output folder (default: results)")
    modes.add_argument("--max-airspeed", type=float, default=15.0, help="m/s (default 15)")
    modes.add_argument("--step", type=float, default=0.5, help="airspeed step, m/s (default 0.5)")
    modes.add_argument("--mode", choices=("wrench", "actuator"), default="wrench")
    modes.add_argument("--airship", help="airship parameter file (default: bundled NOAMAY)")
    modes.set_defaults(run=_modes)

    ship = sub.add_parser("airship", help="print the airship's derived quantities (mass, CG, inertia, M, ...)")
    ship.add_argument("--airship", help="airship parameter file (default: bundled NOAMAY)")
    ship.set_defaults(run=_airship)

    trim = sub.add_parser("trim", help="trim for level flight or hover and print the inputs")
    trim.add_argument("--airspeed", type=float, default=None, help="m/s (default: hover in the wind)")
    trim.add_argument("--wind", type=float, default=0.0, help="wind speed, m/s")
    trim.add_argument("--wind-from", type=float, default=0.0, help="direction the wind blows from, deg")
    trim.add_argument("--mode", choices=("wrench", "actuator"), default="wrench")
    trim.add_argument("--configuration", default="independent",
                      choices=("collective", "longitudinal", "lateral", "independent"))
    trim.add_argument("--airship", help="airship parameter file (default: bundled NOAMAY)")
    trim.set_defaults(run=_trim)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        args.run(args)
    except InputError as exc:
        print(f"airshipsim: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Hostile inputs: every bad input is refused before the flight in one line naming the file or
key, with exit status 2 and no traceback, and leaves no file behind, whole or partial."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from airshipsim.cli import main
from airshipsim.model.airship import default_airship_path
from airshipsim.sim.files import open_result

BASE = """name = "hostile"
config = "ideal"
[simulation]
duration = 0.2
[mission]
kind = "positioning"
"""

# (id, --set overrides, text appended to the scenario file, what the message must name)
SCENARIO_CASES = [
    ("landing-speed-zero", ["ground.landing_speed=0"], "", "ground.landing_speed"),
    ("landing-speed-beyond", ["ground.landing_speed=100"], "", "ground.landing_speed"),
    ("ground-above-the-start", ["ground.altitude=60"], "", "ground.altitude"),
    ("ground-negative", ["ground.altitude=-5"], "", "ground.altitude"),
    ("wind-nan", ["wind.speed=nan"], "", "wind.speed"),
    ("wind-inf", ["wind.speed=inf"], "", "wind.speed"),
    ("wind-negative", ["wind.speed=-1"], "", "wind.speed"),
    ("wind-hurricane", ["wind.speed=50"], "", "wind.speed"),
    ("wind-direction-nan", ["wind.from_deg=nan"], "", "wind.from_deg"),
    ("target-nan", ["mission.target=[nan, 0, 50]"], "", "mission.target"),
    ("radius-negative", ["mission.radius=-1"], "", "mission.radius"),
    ("mission-kind", ["mission.kind='loop'"], "", "mission.kind"),
    ("turn-radius-zero", ["mission.kind='mission-3d'", "mission.turn_radius=0"], "", "mission.turn_radius"),
    ("sideslip-share", ["mission.kind='hold'", "mission.sideslip_force_share=2"], "", "mission.sideslip_force_share"),
    ("heading-option", ["mission.kind='velocity'", "mission.heading='sideways'"], "", "mission.heading"),
    ("key-of-another-kind", ["mission.velocity=[1, 0, 0]"], "", "not a key of a 'positioning' mission"),
    ("dt-zero", ["simulation.dt=0"], "", "simulation.dt"),
    ("dt-too-large", ["simulation.dt=1"], "", "simulation.dt"),
    ("dt-tiny", ["simulation.dt=1e-9"], "", "simulation.dt"),
    ("duration-inf", ["simulation.duration=inf"], "", "simulation.duration"),
    ("duration-huge", ["simulation.duration=1e9"], "", "simulation.duration"),
    ("duration-negative", ["simulation.duration=-3"], "", "simulation.duration"),
    ("duration-below-step", ["simulation.duration=0.001"], "", "simulation"),
    ("seed-negative", ["simulation.seed=-1"], "", "simulation.seed"),
    ("seed-text", ["simulation.seed='abc'"], "", "simulation.seed"),
    ("gain-nan", ["controller.K1=nan"], "", "controller.K1"),
    ("gain-negative", ["controller.K1=-1"], "", "controller.K1"),
    ("gain-length", ["controller.Lambda1=[1, 2]"], "", "controller.Lambda1"),
    ("epsilon-zero", ["controller.epsilon=0"], "", "controller.epsilon"),
    ("rho0-negative", ["controller.rho0=-0.1"], "", "controller.rho0"),
    ("weighting-mass-huge", ["controller.model_error.weighting_mass=1e6"], "", "weighting_mass"),
    ("aero-scale-zero", ["controller.model_error.aerodynamics_scale=0"], "", "aerodynamics_scale"),
    ("altitude-underground", ["initial.altitude=-5"], "", "initial.altitude"),
    ("altitude-stratosphere", ["initial.altitude=20000"], "", "initial.altitude"),
    ("yaw-nan", ["initial.yaw_deg=nan"], "", "initial.yaw_deg"),
    ("velocity-inf", ["initial.ground_velocity=[1, inf, 0]"], "", "initial.ground_velocity"),
    ("gps-rate-zero", ["sensors.gps_rate=0"], "", "sensors.gps_rate"),
    ("gps-noise-nan", ["sensors.gps_position_noise=nan"], "", "sensors.gps_position_noise"),
    ("noise-negative", ["sensors.gyro_noise=-1"], "", "sensors.gyro_noise"),
    ("turbulence-violent", ["wind.turbulence.sigma=50"], "", "wind.turbulence.sigma"),
    ("turbulence-high", ["wind.turbulence.sigma=1", "wind.turbulence.altitude=5000"], "", "wind.turbulence.altitude"),
    ("turbulence-nan", ["wind.turbulence.sigma=nan"], "", "wind.turbulence.sigma"),
    ("shift-violent", [], "[wind.shift]\ntime = 1.0\nspeed = 100.0\nfrom_deg = 0.0\n", "wind.shift.speed"),
    ("shift-no-time", [], "[wind.shift]\nspeed = 1.0\nfrom_deg = 0.0\n", "wind.shift.time"),
    ("config-name", ["config='weird'"], "", "config"),
    ("configuration-value", ["configuration.switching='tanh'"], "", "configuration.switching"),
    ("actuation-mode", ["actuation.mode='rockets'"], "", "actuation.mode"),
    ("saturation-option", ["actuation.saturation='soft'"], "", "actuation.saturation"),
    ("renamed-key", ["actuation.thrust_configuration='lateral'"], "", "is now 'thrust_grouping'"),
    ("unknown-key", ["wind.speeed=3"], "", "wind.speeed"),
    ("unknown-table", ["weather.rain=1"], "", "weather"),
    ("value-not-table", ["mission.kind.x=1"], "", "--set mission.kind.x"),
    ("table-replaced", ["simulation=1"], "", "--set simulation"),
    ("mission-cut-short", ["mission.kind='mission-3d'", "simulation.duration=100"], "", "simulation.duration"),
    ("airship-missing", ["airship='no-such-airship.toml'"], "", "no-such-airship.toml"),
    ("airship-change-nan", [], "[airship_changes]\n\"hull.length\" = nan\n", "airship_changes"),
    ("airship-change-unknown", [], "[airship_changes]\n\"hull.lenght\" = 11.0\n", "hull.lenght"),
    ("airship-change-negative", [], "[airship_changes]\n\"hull.volume\" = -40.0\n", "hull.volume"),
    # bounds before arithmetic: each number in the range the model supports, checked before it is used
    ("duration-max-float", ["simulation.duration=1e308"], "", "simulation.duration"),
    ("dt-subnormal", ["simulation.dt=5e-324"], "", "simulation.dt"),
    ("gps-rate-tiny", ["sensors.gps_rate=1e-300"], "", "sensors.gps_rate"),
    ("gps-rate-huge", ["sensors.gps_rate=1e300"], "", "sensors.gps_rate"),
    ("north-far", ["initial.north=1e300"], "", "initial.north"),
    ("velocity-far", ["initial.ground_velocity=[1e300, 0, 0]"], "", "initial.ground_velocity"),
    ("gain-huge", ["controller.K1=1e300"], "", "controller.K1"),
    ("epsilon-huge", ["controller.epsilon=1e300"], "", "controller.epsilon"),
    ("noise-huge", ["sensors.gyro_noise=1e300"], "", "sensors.gyro_noise"),
    ("target-far", ["mission.target=[1e300, 0, 50]"], "", "mission.target"),
    ("seed-beyond-63-bits", ["simulation.seed=9223372036854775808"], "", "simulation.seed"),
    ("direction-huge", ["wind.from_deg=1e300"], "", "wind.from_deg"),
    ("pid-gain-huge", ["controller.pid.attitude_gain=[1e300, 1, 1]"], "", "controller.pid.attitude_gain"),
    ("lqr-airspeed-beyond", ["controller.lqr.airspeeds=[0, 100]"], "", "controller.lqr.airspeeds"),
    # strict types: a number is never a string or a boolean, a boolean never a number or a string
    ("duration-string", ["simulation.duration='0.3'"], "", "simulation.duration': Input should be a valid number"),
    ("duration-boolean", ["simulation.duration=true"], "", "simulation.duration': Input should be a valid number"),
    ("seed-boolean", ["simulation.seed=true"], "", "simulation.seed': Input should be a valid integer"),
    ("seed-float", ["simulation.seed=1.5"], "", "simulation.seed': Input should be a valid integer"),
    ("diagnostics-string", ["simulation.diagnostics='no'"], "", "simulation.diagnostics': Input should be a valid "
     "boolean"),
    ("diagnostics-number", ["simulation.diagnostics=1"], "", "simulation.diagnostics': Input should be a valid "
     "boolean"),
    ("air-data-string", ["sensors.air_data='false'"], "", "sensors.air_data"),
    ("gain-strings", ["controller.K1=['1', '1', '1', '1', '1', '1', '1']"], "", "controller.K1"),
    ("file-duration-string", [], "[wind]\nspeed = \"2\"\n", "wind.speed': Input should be a valid number"),
    ("file-lag-number", [], "[configuration]\nlag = 0\n", "configuration.lag': Input should be a valid boolean"),
]


def _check_refused(capsys, argv, status, names, folder):
    code = main(argv)
    err = capsys.readouterr().err
    assert code == status, err
    assert names in err, err
    assert "Traceback" not in err
    assert not [p for p in folder.rglob("*") if ".partial" in p.name or p.suffix == ".nc"], "a file was left"
    return err


@pytest.mark.parametrize("sets, extra, names", [c[1:] for c in SCENARIO_CASES], ids=[c[0] for c in SCENARIO_CASES])
def test_a_bad_scenario_is_refused_before_the_flight(tmp_path, capsys, sets, extra, names):
    scenario = tmp_path / "s.toml"
    scenario.write_text(BASE + extra)
    argv = ["simulate", str(scenario), "--out", str(tmp_path / "out" / "r.nc")]
    for s in sets:
        argv += ["--set", s]
    err = _check_refused(capsys, argv, 2, names, tmp_path)
    assert err.count("\n") <= 3  # one line per offending key


def _airship_file(tmp_path, old, new):
    text = default_airship_path().read_text()
    assert old in text
    path = tmp_path / "ship.toml"
    path.write_text(text.replace(old, new, 1))
    return path


AIRSHIP_CASES = [
    ("unit-feet", 'unit = "m", source = "paper, modeling.tex', 'unit = "ft", source = "paper, modeling.tex', "unit"),
    ("temperature-below-zero-kelvin", "temperature_offset = { value = 0.0", "temperature_offset = { value = -400.0",
     "temperature_offset"),
    ("limit-nan", "value = [150.0, 30.0, 35.0, 10.0, 90.0, 90.0]", "value = [150.0, nan, 35.0, 10.0, 90.0, 90.0]",
     "wrench_limits"),
    ("volume-zero", "volume = { value = 40.0", "volume = { value = 0.0", "hull.volume"),
    ("fin-area-inf", "fin_area = { value = 1.6", "fin_area = { value = inf", "tail.fin_area"),
    ("volume-string", "volume = { value = 40.0", 'volume = { value = "40.0"', "hull.volume"),
    ("volume-boolean", "volume = { value = 40.0", "volume = { value = true", "hull.volume"),
    # physical validity: each entry's range and the relations between entries (model/schema.py)
    ("cg-above-the-centre-of-buoyancy", "position = { value = [0.6, 0.0, 1.6]", "position = { value = [0.6, 0.0, -1.6]",
     "the centre of gravity is at z = -0.6"),
    ("wrench-limit-negative", "value = [150.0, 30.0,", "value = [-150.0, 30.0,", "wrench_limits"),
    ("tilt-min-not-below-max", "tilt_min = { value = -180.0", "tilt_min = { value = 180.0", "thrusters.tilt_min"),
    ("deflection-1e6", "max_deflection = { value = 25.0", "max_deflection = { value = 1e6", "tail.max_deflection"),
    ("diameter-20-m-on-40-m3", "diameter = { value = 2.55", "diameter = { value = 20.0",
     "key 'hull.volume': 40 m^3 on a hull of 11 m by 20 m"),
    ("reference-altitude-30-km", "reference_altitude = { value = 50.0", "reference_altitude = { value = 30000.0",
     "environment.reference_altitude"),
    ("gravity-near-zero", "gravity = { value = 9.80665", "gravity = { value = 0.01", "environment.gravity"),
    ("viscosity-near-zero", "air_viscosity = { value = 1.79e-5", "air_viscosity = { value = 1e-12",
     "aerodynamics.air_viscosity"),
    ("too-heavy-to-hold", "mass = { value = 22.0", "mass = { value = 200.0", "weight less buoyancy"),
    ("hold-thrust-above-max", "tilt_hold_thrust = { value = 0.5", "tilt_hold_thrust = { value = 50.0",
     "thrusters.tilt_hold_thrust"),
    ("thruster-off-the-airship", "value = [[2.0, 1.6, 0.8]", "value = [[20.0, 1.6, 0.8]", "thrusters.positions.0"),
]


@pytest.mark.parametrize("old, new, names", [c[1:] for c in AIRSHIP_CASES], ids=[c[0] for c in AIRSHIP_CASES])
def test_a_bad_airship_file_is_refused(tmp_path, capsys, old, new, names):
    ship = _airship_file(tmp_path, old, new)
    _check_refused(capsys, ["airship", "--airship", str(ship)], 2, names, tmp_path)


def _file_cases(tmp_path):
    (tmp_path / "binary.toml").write_bytes(bytes(range(256)) * 4)
    (tmp_path / "syntax.toml").write_text("name = \n[simulation\n")
    (tmp_path / "empty.toml").write_text("")
    (tmp_path / "folder.toml").mkdir()
    (tmp_path / "regular").write_text("")
    os.mkfifo(tmp_path / "fifo.toml")  # opened for reading it would wait for a writer forever
    (tmp_path / "huge.toml").write_text("# " + "x" * (2 * 1024**2) + "\n")
    (tmp_path / "fifo.parquet").symlink_to(tmp_path / "fifo.toml")
    return {
        "missing-scenario": (["simulate", str(tmp_path / "nope.toml")], "nope.toml"),
        "binary-scenario": (["simulate", str(tmp_path / "binary.toml")], "binary.toml"),
        "syntax-scenario": (["simulate", str(tmp_path / "syntax.toml")], "not valid TOML"),
        "empty-scenario": (["simulate", str(tmp_path / "empty.toml")], "simulation"),
        "directory-scenario": (["simulate", str(tmp_path / "folder.toml")], "is a directory"),
        "binary-airship": (["airship", "--airship", str(tmp_path / "binary.toml")], "binary.toml"),
        "missing-airship": (["trim", "--airship", str(tmp_path / "nope.toml")], "nope.toml"),
        "out-in-proc": (["simulate", "positioning-ideal", "--out", "/proc/airshipsim.nc"], "/proc/airshipsim.nc"),
        "out-under-a-file": (["simulate", "positioning-ideal", "--out", str(tmp_path / "regular" / "r.nc")],
                             "is a file, not a folder"),
        "out-a-directory": (["simulate", "positioning-ideal", "--out", str(tmp_path)], "is a directory"),
        "csv-under-a-file": (["airship", "--coefficients", "--out", str(tmp_path / "regular" / "c.csv")],
                             "is a file, not a folder"),
        "modes-under-a-file": (["modes", "--out", str(tmp_path / "regular" / "m")], "is a file, not a folder"),
        "reproduce-under-a-file": (["reproduce", "--quick", "--out", str(tmp_path / "regular" / "r")],
                                   "is a file, not a folder"),
        "set-without-equals": (["simulate", "positioning-ideal", "--set", "wind.speed"], "--set 'wind.speed'"),
        "set-without-key": (["simulate", "positioning-ideal", "--set", "=3"], "--set '=3'"),
        "set-bundled-key": (["simulate", "positioning-ideal", "--set", "wind.speed=-2"], "--set wind.speed=-2"),
        "unknown-scenario-name": (["simulate", "no-such-scenario"], "not a bundled scenario"),
        "fifo-scenario": (["simulate", str(tmp_path / "fifo.toml")], "fifo.toml: not a regular file"),
        "urandom-airship": (["airship", "--airship", "/dev/urandom"], "/dev/urandom: not a regular file"),
        "zero-airship": (["trim", "--airship", "/dev/zero"], "/dev/zero: not a regular file"),
        "huge-scenario": (["simulate", str(tmp_path / "huge.toml")], "expected a TOML file of at most 1 MB"),
        "fifo-sweep": (["sweep", str(tmp_path / "fifo.toml"), "--out", str(tmp_path / "sw")], "not a regular file"),
        "fifo-result": (["plot", str(tmp_path / "fifo.parquet"), "--out", str(tmp_path / "p.png")], "not a regular file"),
        "device-result": (["export", "/dev/zero", "--format", "csv", "--out", str(tmp_path / "e.csv")],
                          "/dev/zero: not a regular file"),
    }


FILE_CASES = ["missing-scenario", "binary-scenario", "syntax-scenario", "empty-scenario", "directory-scenario",
              "binary-airship", "missing-airship", "out-in-proc", "out-under-a-file", "out-a-directory",
              "csv-under-a-file", "modes-under-a-file", "reproduce-under-a-file", "set-without-equals",
              "set-without-key", "set-bundled-key", "unknown-scenario-name", "fifo-scenario", "urandom-airship",
              "zero-airship", "huge-scenario", "fifo-sweep", "fifo-result", "device-result"]


@pytest.mark.parametrize("case", FILE_CASES)
def test_a_bad_file_or_path_is_one_line(tmp_path, capsys, case):
    argv, names = _file_cases(tmp_path)[case]
    _check_refused(capsys, argv, 2, names, tmp_path)


NUMBER_CASES = [
    ("seed-negative", ["simulate", "positioning-ideal", "--seed", "-1"], "--seed"),
    ("seed-text", ["simulate", "positioning-ideal", "--seed", "abc"], "--seed"),
    ("workers-zero", ["reproduce", "--workers", "0"], "--workers"),
    ("seeds-zero", ["reproduce", "--seeds", "0"], "--seeds"),
    ("modes-step-zero", ["modes", "--step", "0"], "--step"),
    ("modes-step-nan", ["modes", "--step", "nan"], "--step"),
    ("modes-airspeed-negative", ["modes", "--max-airspeed", "-1"], "--max-airspeed"),
    ("trim-airspeed-negative", ["trim", "--airspeed", "-1"], "--airspeed"),
    ("trim-wind-inf", ["trim", "--wind", "inf"], "--wind"),
    ("trim-direction-nan", ["trim", "--wind-from", "nan"], "--wind-from"),
    ("coefficients-airspeed-zero", ["airship", "--coefficients", "--airspeed", "0"], "--airspeed"),
    ("envelope-airspeed-beyond-model", ["airship", "--envelope", "--airspeed", "1e7"], "--airspeed"),
    ("trim-airspeed-huge", ["trim", "--airspeed", "1e300"], "--airspeed"),
    ("trim-wind-beyond-model", ["trim", "--wind", "25"], "--wind"),
    ("linearize-airspeed-beyond-model", ["linearize", "--airspeed", "100"], "--airspeed"),
    ("modes-airspeed-huge", ["modes", "--max-airspeed", "1e7", "--step", "1"], "--max-airspeed"),
    ("modes-step-tiny", ["modes", "--step", "1e-9"], "--step"),
    ("envelope-airspeed-negative", ["airship", "--envelope", "--airspeed", "5", "-2"], "--airspeed"),
    ("envelope-airspeed-nan", ["airship", "--envelope", "--airspeed", "nan"], "--airspeed"),
    ("envelope-out-suffix", ["airship", "--envelope", "--out", "envelope.txt"], "envelope.txt: expected the name"),
    ("actuation-limits-unknown", ["simulate", "positioning-ideal", "--set", "actuation.limits=motors"],
     "actuation.limits"),
]


@pytest.mark.parametrize("argv, names", [c[1:] for c in NUMBER_CASES], ids=[c[0] for c in NUMBER_CASES])
def test_a_bad_number_on_the_command_line_is_refused(tmp_path, capsys, argv, names):
    _check_refused(capsys, argv, 2, names, tmp_path)


def test_counting_the_hostile_cases():
    assert len(SCENARIO_CASES) + len(AIRSHIP_CASES) + len(FILE_CASES) + len(NUMBER_CASES) >= 60


def test_a_diverging_flight_exits_1_naming_time_variable_and_value(tmp_path, capsys):
    scenario = tmp_path / "s.toml"
    scenario.write_text(BASE)
    out = tmp_path / "d.nc"
    sets = ["config=actual", "configuration.saturation=false", "configuration.lag=false", "controller.K1=1000",
            "initial.north=-20", "simulation.duration=5"]
    code = main(["simulate", str(scenario), "--out", str(out), *sum((["--set", s] for s in sets), [])])
    output = capsys.readouterr().out
    assert code == 1
    assert "diverged at t = 0.02 s: air-relative speed" in output and "above 100 m/s" in output
    assert xr.load_dataset(out).attrs["status"] == "diverged"  # the partial flight is kept


def test_the_default_output_name_stays_in_the_working_folder(tmp_path, capsys, monkeypatch):
    scenario = tmp_path / "s.toml"
    scenario.write_text(BASE.replace('name = "hostile"', 'name = "../escaped"'))
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    assert main(["simulate", str(scenario)]) == 0
    assert [p.name for p in work.iterdir()] == ["escaped-bsmc.nc"] and not (tmp_path / "escaped-bsmc.nc").exists()


def test_an_airship_file_named_by_a_scenario_lies_beside_it(tmp_path, capsys, monkeypatch):
    folder = tmp_path / "project"
    folder.mkdir()
    (folder / "ship.toml").write_text(default_airship_path().read_text())
    (folder / "s.toml").write_text('airship = "ship.toml"\n' + BASE)  # a top-level key, before the tables
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", str(folder / "s.toml"), "--out", str(tmp_path / "r.nc")]) == 0


def test_a_killed_simulation_leaves_the_previous_result_intact(tmp_path):
    """SIGKILL at several moments of a flight and its write: the earlier file stays readable and
    unchanged, or is the new one whole; no partial file is left under the target's name."""
    out = tmp_path / "r.nc"
    command = [sys.executable, "-m", "airshipsim", "simulate", "mission-3d", "--out", str(out)]
    subprocess.run(command + ["--set", "simulation.duration=20", "--set", "mission.partial=true"], check=True,
                   capture_output=True)
    before = xr.load_dataset(out)
    for delay in (0.3, 1.0, 1.6, 2.2):
        process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(delay)
        process.send_signal(signal.SIGKILL)
        process.wait()
        after = xr.load_dataset(out)
        assert after.equals(before) or float(after.time[-1]) > 400.0
    assert [p.name for p in tmp_path.iterdir() if not p.name.startswith(".")] == ["r.nc"]


def _read_until(stream, text: str, timeout: float) -> str:
    """What ``stream`` gives until ``text`` appears (or the time is up)."""
    import select

    seen, deadline = "", time.monotonic() + timeout
    while text not in seen and time.monotonic() < deadline:
        ready, _, _ = select.select([stream], [], [], 0.5)
        if ready:
            chunk = os.read(stream.fileno(), 4096).decode(errors="replace")
            if not chunk:
                break
            seen += chunk
    return seen


def test_ctrl_c_and_sigterm_exit_130_and_143_with_one_line(tmp_path):
    for sig, status in ((signal.SIGINT, 130), (signal.SIGTERM, 143)):
        # as from a terminal: a test run in the background (CI under nohup ... &) inherits an ignored
        # SIGINT, under which Python installs no Ctrl-C handler at all
        process = subprocess.Popen([sys.executable, "-m", "airshipsim", "reproduce", "--quick", "--out",
                                    str(tmp_path / sig.name), "--workers", "2"], stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"},
                                   preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        seen = _read_until(process.stderr, "flights", timeout=180)  # flying (a cold cache compiles first)
        time.sleep(1.0)
        process.send_signal(sig)
        _, rest = process.communicate(timeout=60)
        err = seen + rest
        assert process.returncode == status, err[-2000:]
        assert "stopped by" in err and "Traceback" not in err
        assert not list((tmp_path / sig.name).rglob("*.partial*"))
        assert np.all([p.stat().st_size > 0 for p in (tmp_path / sig.name).rglob("*.nc")])


def _timed_lines(stream, lines: list):
    """Append ``(time, line)`` for each line of ``stream`` as it comes."""
    for line in stream:
        lines.append((time.monotonic(), line))


def test_a_signal_at_any_moment_stops_the_command_with_one_line(tmp_path):
    """Ctrl-C or SIGTERM at moments spread over a whole ``simulate`` (the imports, the cache's
    load, the flight, the metrics, the write): exit 130 or 143, the stop line last, no traceback and
    no "Exception ignored" (an interrupt raised in a finalizer is recorded, not swallowed), and the
    result either the previous file or the new one whole.  Exit 0 only if the command had written
    its result and said so before the signal was sent."""
    import threading

    out = tmp_path / "r.nc"
    command = [sys.executable, "-m", "airshipsim", "simulate", "positioning-ideal", "--out", str(out)]
    subprocess.run(command, check=True, capture_output=True)  # the compiled core is cached now
    started = time.monotonic()
    subprocess.run(command, check=True, capture_output=True)
    duration = time.monotonic() - started  # of a warm command
    for i, delay in enumerate(np.linspace(0.2, duration, 10)):  # from after Python's own start-up (tens of ms)
        (sig, status), name = ((signal.SIGINT, 130), (signal.SIGTERM, 143))[i % 2], ("Ctrl-C", "SIGTERM")[i % 2]
        process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                   env={**os.environ, "PYTHONUNBUFFERED": "1"},
                                   preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        lines = []
        reader = threading.Thread(target=_timed_lines, args=(process.stdout, lines))
        reader.start()
        time.sleep(delay)
        sent = time.monotonic()
        process.send_signal(sig)
        err = process.stderr.read()
        process.wait(timeout=60)
        reader.join()
        assert "Traceback" not in err and "Exception ignored" not in err, (delay, err[-2000:])
        if process.returncode == 0:  # the signal came after the work: the result written and said so
            assert [t for t, line in lines if line.startswith("wrote")][0] < sent, (delay, lines)
        else:
            assert process.returncode == status, (delay, err[-2000:])
            assert err.strip().splitlines()[-1].startswith(f"airshipsim: stopped by {name}")
        assert sorted(p.name for p in tmp_path.iterdir()) == ["r.nc"]
        assert float(open_result(out).time[-1]) > 0


@pytest.mark.parametrize("kw", [{"airspeed": -1.0}, {"airspeed": float("nan")}, {"wind_speed": float("inf")},
                                {"wind_from_deg": float("nan")}, {"airspeed": 1e300}, {"airspeed": 31.0},
                                {"wind_speed": 25.0}, {"altitude": 20000.0}])
def test_the_trim_api_refuses_what_the_command_line_refuses(kw):
    from airshipsim.analysis.trim import trim
    from airshipsim.io.errors import InputError

    with pytest.raises(InputError, match="trim: airspeed.*model/ranges.py"):
        trim(**kw)


@pytest.mark.parametrize("override, suggestion", [("wind.sped=3", "'speed'"), ("simulaton.duration=3", "'simulation'"),
                                                  ("wind.turbulence.sigm=1", "'sigma'")])
def test_a_key_typo_is_answered_with_the_key_meant(tmp_path, capsys, override, suggestion):
    assert main(["simulate", "positioning-ideal", "--set", override, "--out", str(tmp_path / "x.nc")]) == 2
    err = capsys.readouterr().err
    assert f"did you mean {suggestion}?" in err and "Traceback" not in err
    assert not (tmp_path / "x.nc").exists()


@pytest.mark.parametrize("override, reason", [("sensors.pitot_rate=18", "updates at each GPS fix"),
                                              ("estimator.q_air_data=0.5", "from [wind.turbulence]")])
def test_a_removed_key_is_answered_with_what_replaced_it(tmp_path, capsys, override, reason):
    assert main(["simulate", "positioning-actual", "--set", override, "--out", str(tmp_path / "x.nc")]) == 2
    err = capsys.readouterr().err
    assert "removed: " in err and reason in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x.nc").exists()


def _short_result(tmp_path):
    result = tmp_path / "run.nc"
    assert main(["simulate", "positioning-ideal", "--set", "simulation.duration=0.2", "--out", str(result)]) == 0
    return result


def _snapshot(folder):
    """Every entry under ``folder`` with its kind and bytes (a link by its target)."""
    return {p: (os.readlink(p) if p.is_symlink() else p.read_bytes() if p.is_file() else p.is_dir())
            for p in sorted(folder.rglob("*"))}


@pytest.mark.parametrize("case", ["export over its input", "export onto a hard link of its input",
                                  "simulate over its scenario", "plot over its result", "a symbolic link",
                                  "a FIFO", "a device"])
def test_an_output_that_is_an_input_or_not_a_regular_file_is_refused_and_nothing_changes(tmp_path, capsys, case):
    """One rule (io/outputs.check_output_file, and atomic_output for the library's writers): the
    output may not be the command's own input, by any name, nor an existing non-regular file,
    which writing would replace (a symbolic link, a FIFO, a device node such as /dev/null)."""
    result = _short_result(tmp_path)
    capsys.readouterr()
    scenario = tmp_path / "s.toml"
    scenario.write_text(BASE)
    if case == "export onto a hard link of its input":
        os.link(result, tmp_path / "alias.parquet")
    if case == "a symbolic link":
        (tmp_path / "elsewhere.csv").write_text("mine\n")
        os.symlink(tmp_path / "elsewhere.csv", tmp_path / "link.csv")
    if case == "a FIFO":
        os.mkfifo(tmp_path / "pipe.csv")
    argv, names = {
        "export over its input": (["export", str(result), "--format", "parquet", "--out", str(result)], "input"),
        "export onto a hard link of its input": (["export", str(result), "--format", "parquet", "--out",
                                                  str(tmp_path / "alias.parquet")], "input"),
        "simulate over its scenario": (["simulate", str(scenario), "--out", str(scenario)], "input"),
        "plot over its result": (["plot", str(result), "--out", str(result)], "input"),
        "a symbolic link": (["export", str(result), "--format", "csv", "--out", str(tmp_path / "link.csv")],
                            "symbolic link"),
        "a FIFO": (["export", str(result), "--format", "csv", "--out", str(tmp_path / "pipe.csv")], "FIFO"),
        "a device": (["export", str(result), "--format", "csv", "--out", "/dev/null"], "a device"),
    }[case]
    before = _snapshot(tmp_path)
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2 and names in err and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert _snapshot(tmp_path) == before
    assert os.path.exists("/dev/null") and not os.path.isfile("/dev/null")


def test_the_library_writers_refuse_a_symbolic_link_too(tmp_path):
    import airshipsim
    from airshipsim.io.errors import InputError
    from airshipsim.sim.files import save_result

    ds = airshipsim.open_result(_short_result(tmp_path))
    (tmp_path / "target.nc").write_bytes(b"keep")
    os.symlink(tmp_path / "target.nc", tmp_path / "link.nc")
    with pytest.raises(InputError, match="symbolic link"):
        save_result(ds, tmp_path / "link.nc")
    assert (tmp_path / "link.nc").is_symlink() and (tmp_path / "target.nc").read_bytes() == b"keep"


@pytest.mark.slow
def test_a_reproduction_removes_only_what_an_earlier_one_wrote(tmp_path):
    """``reproduce --out DIR`` into a folder holding the user's own files keeps them: the second run
    removes only the files the first listed in its manifest, and says so."""
    out = tmp_path / "results"
    mine = {out / "figures" / "my-own-figure.png": b"mine", out / "runs" / "my-own-result.nc": b"not netcdf",
            out / "notes.txt": b"keep me"}
    for path, data in mine.items():
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
    argv = [sys.executable, "-m", "airshipsim", "reproduce", "--quick", "--out", str(out), "--workers", "2"]
    first = subprocess.run(argv, capture_output=True, text=True, timeout=1200)
    assert first.returncode == 0, first.stderr[-2000:]
    manifest = json.loads((out / ".airshipsim-reproduction.json").read_text())["files"]
    assert "claims.csv" in manifest and not any("my-own" in name or "notes" in name for name in manifest)
    (out / "runs" / "stale-from-before.nc").write_bytes(b"x")  # not listed: the user's as well
    second = subprocess.run(argv, capture_output=True, text=True, timeout=1200)
    assert second.returncode == 0, second.stderr[-2000:]
    assert "removing the" in second.stdout and "the folder's other files stay" in second.stdout
    assert all(path.read_bytes() == data for path, data in mine.items())
    assert (out / "runs" / "stale-from-before.nc").exists() and (out / "claims.csv").exists()


def test_the_python_api_is_as_strict_but_takes_numpys_numbers():
    """A string or a boolean where a number is asked is refused from Python as from a file; a
    NumPy number (a pandas cell, a seed of ``numpy.arange``) is the number it holds."""
    import airshipsim
    from airshipsim.io.errors import InputError

    for overrides in ({"simulation__duration": "0.3"}, {"simulation__duration": True}, {"simulation__seed": True}):
        with pytest.raises(InputError, match="Input should be a valid"):
            airshipsim.simulate("positioning-ideal", **overrides)
    options = dict(simulation__duration=np.float32(0.2), simulation__diagnostics=np.bool_(False))
    by_numpy = airshipsim.simulate("positioning-ideal", seed=np.int64(3), **options)
    by_python = airshipsim.simulate("positioning-ideal", seed=3, simulation__duration=float(np.float32(0.2)),
                                    simulation__diagnostics=False)
    assert by_numpy.attrs["seed"] == 3
    np.testing.assert_array_equal(by_numpy.N.values, by_python.N.values)


def test_the_python_api_refuses_a_bad_argument_by_its_name_before_anything_flies(tmp_path):
    """The rules of the command line from Python: a clear error naming the argument (or the law,
    what it returned and what was expected) before the flight, never a bare TypeError deep inside,
    a silent truncation or a read past an array's end."""
    import numba

    import airshipsim
    from airshipsim.io.errors import InputError

    sim = airshipsim.Simulator("positioning-actual")  # a name, as simulate takes
    with pytest.raises(RuntimeError, match="call reset"):
        sim.result()
    m = sim.reset(seed=2)
    assert m.t == 0.0
    for command, shown in ((np.zeros((2, 3)), r"shape \(2, 3\)"), (np.zeros(6, dtype=complex), "complex"),
                           (["1"] * 6, "<U1"), (np.zeros(3), r"shape \(3,\)")):
        with pytest.raises(ValueError, match=f"the law user must return 6 values .*{shown}"):
            sim.step(command)
    with pytest.raises(TypeError, match=r"reset: seed: expected an integer, got 2.7"):
        sim.reset(seed=2.7)

    @numba.njit
    def three(t, m, params):
        return np.zeros(3)

    short = airshipsim.CompiledLaw(three, (), "three")
    with pytest.raises(ValueError, match=r"the law three must return 6 values .*shape \(3,\)"):
        airshipsim.simulate("positioning-actual", controller=short, simulation__duration=1.0)
    with pytest.raises(TypeError, match=r"seed: expected an integer, got True"):
        airshipsim.simulate("positioning-ideal", seed=True)
    with pytest.raises(TypeError, match=r"batch: seeds: expected an integer, got 1.9"):
        airshipsim.batch("positioning-ideal", seeds=[1.9])
    with pytest.raises(TypeError, match="batch: seeds: expected an iterable of integers, got None"):
        airshipsim.batch("positioning-ideal", seeds=None)
    with pytest.raises(TypeError, match="scenario: expected a bundled scenario's name.*got 123"):
        airshipsim.simulate(123)
    with pytest.raises(TypeError, match="spec: expected a bundled sweep's name"):
        airshipsim.sweep(3.5, out=tmp_path / "s")
    with pytest.raises(InputError, match="key 'chunk_size'"):
        airshipsim.sweep({"name": "d", "scenario": "positioning-ideal", "controllers": ["bs"], "chunk_size": 0},
                         out=tmp_path / "s")
    assert not (tmp_path / "s").exists()


def test_a_gym_environment_refuses_a_frame_skip_that_never_advances():
    from airshipsim.envs.airship_env import AirshipEnv

    for bad, error in ((0, ValueError), (2.5, TypeError), (True, TypeError)):
        with pytest.raises(error, match="frame_skip"):
            AirshipEnv(frame_skip=bad)


@pytest.mark.parametrize("name", ["other.nc", "text.nc", "text.mat", "zero.mat", "other.parquet", "other.csv"])
def test_a_file_that_holds_no_result_is_one_line_for_plot_and_export(tmp_path, capsys, name):
    import pandas as pd

    path = tmp_path / name
    if name == "other.nc":
        xr.Dataset({"x": ("t", np.arange(3.0))}).to_netcdf(path, engine="h5netcdf")
    elif name == "zero.mat":
        path.write_bytes(bytes(4096))
    elif name == "other.parquet":
        pd.DataFrame({"a": [1, 2]}).to_parquet(path)
    elif name == "other.csv":
        path.write_text("time [s],a\n0,1\n")
    else:
        path.write_text("not a result\n")
    out = tmp_path / "out"
    out.mkdir()
    for argv in (["plot", str(path), "--out", str(out / "p.png")],
                 ["export", str(path), "--format", "csv", "--out", str(out / "e.csv")]):
        err = _check_refused(capsys, argv, 2, name, out)
        assert "not a readable result file" in err or "not an airshipsim result" in err
        assert err.count("\n") == 1 and not list(out.iterdir())


@pytest.fixture(scope="module")
def small_result(tmp_path_factory):
    """A short flight's result file, outside the folders the tests check for leftovers."""
    folder = tmp_path_factory.mktemp("result")
    (folder / "s.toml").write_text(BASE)
    assert main(["simulate", str(folder / "s.toml"), "--out", str(folder / "r.nc")]) == 0
    return folder / "r.nc"


def _output_name_cases(folder, result):
    return {
        "out-nul-byte": (["simulate", "positioning-ideal", "--out", str(folder / "r\x00.nc")], "NUL byte"),
        "out-name-too-long": (["simulate", "positioning-ideal", "--out", str(folder / ("x" * 245 + ".nc"))],
                              "a name too long for the file system"),
        "simulate-out-not-nc": (["simulate", "positioning-ideal", "--out", str(folder / "r.txt")], "ending in .nc"),
        "plot-out-no-suffix": (["plot", str(result), "--kind", "path", "--out", str(folder / "fig")],
                               "ending in .png, .pdf or .svg, got no suffix"),
        "plot-out-nc": (["plot", str(result), "--kind", "path", "--out", str(folder / "x.nc")],
                        "ending in .png, .pdf or .svg, got .nc"),
        "export-out-another-format": (["export", str(result), "--format", "csv", "--out", str(folder / "x.parquet")],
                                      "ending in .csv"),
        "linearize-out-csv": (["linearize", "--out", str(folder / "lin.csv")], "ending in .npz or .mat"),
    }


@pytest.mark.parametrize("case", ["out-nul-byte", "out-name-too-long", "simulate-out-not-nc", "plot-out-no-suffix",
                                  "plot-out-nc", "export-out-another-format", "linearize-out-csv"])
def test_an_output_name_that_cannot_be_written_is_refused_before_the_work(tmp_path, capsys, small_result, case):
    argv, names = _output_name_cases(tmp_path, small_result)[case]
    _check_refused(capsys, argv, 2, names, tmp_path)
    assert not list(tmp_path.iterdir())


def _limited_file_size(limit_bytes: int):
    """For a child process: files it writes may not exceed ``limit_bytes`` (a write beyond fails
    with EFBIG, File too large, as a full disk fails with ENOSPC)."""
    def limit():
        import resource

        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_bytes, limit_bytes))
    return limit


@pytest.mark.parametrize("command, target", [
    (["simulate", "positioning-ideal", "--out", "{folder}/r.nc"], "r.nc"),
    (["export", "{result}", "--format", "csv", "--out", "{folder}/r.csv"], "r.csv"),
    (["export", "{result}", "--format", "parquet", "--out", "{folder}/r.parquet"], "r.parquet"),
    (["plot", "{result}", "--kind", "responses", "--out", "{folder}/r.png"], "r.png"),
])
def test_a_write_that_fails_is_one_line_exit_1_and_leaves_the_previous_file(tmp_path, small_result, command, target):
    """Writes fail part-way (a file-size limit stands in for a full disk): exit 1, one line naming
    the file and the reason, the previous file unchanged, no temporary left."""
    previous = tmp_path / target
    previous.write_bytes(b"the previous file")
    argv = [a.format(folder=tmp_path, result=small_result) for a in command]
    run = subprocess.run([sys.executable, "-m", "airshipsim", *argv], capture_output=True, text=True,
                         preexec_fn=_limited_file_size(4096))
    errors = [line for line in run.stderr.splitlines() if line.startswith("airshipsim: error")]
    assert run.returncode == 1, run.stderr[-2000:]
    assert len(errors) == 1 and f"{previous}: cannot be written (File too large)" in errors[0]
    assert "Traceback" not in run.stderr
    assert previous.read_bytes() == b"the previous file"
    assert sorted(p.name for p in tmp_path.iterdir()) == [target]


def test_a_result_larger_than_the_free_space_is_not_written_at_all(tmp_path, small_result, monkeypatch, capsys):
    import shutil

    from airshipsim.io import outputs

    monkeypatch.setattr(outputs.shutil, "disk_usage", lambda folder: shutil._ntuple_diskusage(10**9, 10**9, 1000))
    assert main(["export", str(small_result), "--format", "csv", "--out", str(tmp_path / "r.csv")]) == 0  # streamed
    assert main(["simulate", str(small_result.with_name("s.toml")), "--out", str(tmp_path / "r.nc")]) == 1
    err = capsys.readouterr().err
    assert "r.nc: cannot be written (it takes" in err and "the disk has 0.0 MB free" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.csv"]


@pytest.mark.skipif(os.geteuid() != 0, reason="mounts a small file system (root)")
def test_a_full_disk_is_one_line_and_no_crash(tmp_path, small_result):
    """A real full disk (a 256 kB tmpfs): HDF5 writing to it once crashed the process (SIGSEGV);
    the result is built in memory and refused for want of room, and a CSV that fills the disk while
    streamed is removed, each with one line and exit 1."""
    disk = tmp_path / "disk"
    disk.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(disk)], capture_output=True).returncode:
        pytest.skip("cannot mount a tmpfs here")
    try:
        for argv, reason in ((["simulate", "mission-3d", "--set", "simulation.duration=60", "--set",
                               "mission.partial=true", "--out", str(disk / "r.nc")], "the disk has"),
                             (["export", str(small_result), "--format", "csv", "--out", str(disk / "r.csv")],
                              "No space left on device")):
            (disk / "filler").write_bytes(b"x" * 250_000)  # 8 kB left: less than the 0.2 s flight's csv
            run = subprocess.run([sys.executable, "-m", "airshipsim", *argv], capture_output=True, text=True)
            assert run.returncode == 1 and reason in run.stderr and "Traceback" not in run.stderr, run.stderr[-2000:]
            assert sorted(p.name for p in disk.iterdir()) == ["filler"]
    finally:
        subprocess.run(["umount", "-l", str(disk)], check=False)

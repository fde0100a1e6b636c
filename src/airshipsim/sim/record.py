"""The record of a flight, declared once.

``RECORD_FIELDS`` lists the arrays the compiled loop fills (one row per step boundary);
it generates the ``Record`` named tuple and its arrays (``make_record``).
``RESULT_VARIABLES`` lists the labelled result's variables, each with its dimensions, units
and meaning and where its values come from; it generates the result (``sim/result.py``) and the
variables table of docs/results.md (``variables_table``, kept equal by a test).
"""

import math
import mmap
from collections import namedtuple
from typing import NamedTuple

import numpy as np

from airshipsim.memory import arrays_in_one_block


class RecordField(NamedTuple):
    name: str
    width: int  # columns per step (0: one value per step; kept "added": the added sensors' columns)
    kept: str  # "always", "diagnostics" (simulation.diagnostics), "actuator" (actuator mode), "barometer" (one
    # flies), "added" (sensors added with sensors/registry.py fly)
    block: str  # the block of the loop that records it (sim/blocks, docs/architecture.md)
    meaning: str
    metrics: bool = False  # read by the run's metrics: kept also in a run that keeps no series (a sweep's)


RECORD_FIELDS = (
    RecordField("X", 13, "always", "plant", "true state x = (u_a, v_a, w_a, p, q, r, N, E, D, q0..q3)", metrics=True),
    RecordField("f_cmd", 6, "always", "law", "the law's wrench", metrics=True),
    RecordField("f", 6, "always", "actuation", "wrench acting on the airship", metrics=True),
    RecordField("f_demand", 6, "always", "actuation", "the wrench entering the saturation", metrics=True),
    RecordField("z1", 7, "always", "law", "backstepping error z1", metrics=True),
    RecordField("z2", 7, "always", "law", "backstepping error z2"),
    RecordField("sigma", 7, "always", "law", "sliding variable", metrics=True),
    RecordField("V", 0, "diagnostics", "diagnostics", "Lyapunov function (true state)"),
    RecordField("V_dot", 0, "diagnostics", "diagnostics", "its rate along the flight"),
    RecordField("wind_est", 3, "always", "estimator", "wind the law used"),
    RecordField("innovation", 2, "always", "estimator", "first innovation and its variance at each update"),
    RecordField("P_diag", 3, "always", "estimator", "Kalman covariance diagonal"),
    RecordField("eta_ref", 7, "always", "reference", "reference eta_d", metrics=True),
    RecordField("v_ref", 3, "always", "reference", "reference ground velocity", metrics=True),
    RecordField("u_cmd", 10, "actuator", "actuation", "allocated actuator commands"),
    RecordField("u", 10, "actuator", "actuation", "lagged actuators"),
    RecordField("alloc_error", 6, "actuator", "actuation", "desired minus allocated wrench"),
    RecordField("x_hat", 6, "always", "sensors", "what the law saw: air-relative velocity and rates"),
    RecordField("eta_hat", 7, "always", "sensors", "what the law saw: position and attitude"),
    RecordField("baro_altitude", 0, "barometer", "sensors", "the barometer's altitude reading at each sample"),
    RecordField("readings", 0, "added", "sensors", "the added sensors' readings, in the order of their names"),
)

Record = namedtuple("Record", [f.name for f in RECORD_FIELDS])
Record.__doc__ = "The compiled loop's preallocated outputs (``RECORD_FIELDS``), one row per step boundary."


def fields_of(block: str) -> tuple[str, ...]:
    """The names of the record fields the loop's block ``block`` writes."""
    return tuple(f.name for f in RECORD_FIELDS if f.block == block)


def record_shapes(n: int, diagnostics: bool = True, actuator: bool = True, barometer: bool = False,
                  readings: int = 0, *, series: bool = True) -> list[tuple]:
    """Shapes of the record arrays of ``n`` steps, with ``readings`` columns of added sensors; a
    field not kept has no rows (without ``series``, only the fields the metrics read are kept; the
    loop writes no others)."""
    kept = {"always": True, "diagnostics": diagnostics, "actuator": actuator, "barometer": barometer,
            "added": readings > 0}
    shapes = []
    for f in RECORD_FIELDS:
        rows = n + 1 if kept[f.kept] and (series or f.metrics) else 0
        if f.kept == "added":  # two dimensions whatever the columns: the loop's type is the same
            shapes.append((rows, readings))
        else:
            shapes.append((rows, f.width) if f.width else (rows,))
    return shapes


def make_record(n: int, diagnostics: bool = True, actuator: bool = True, barometer: bool = False, readings: int = 0,
                *, series: bool = True) -> Record:
    """The record of ``n`` steps, filled with NaN (``record_shapes``), in one allocation:
    in huge pages (``airshipsim.memory``).  Where the kernel compacts memory to find them the
    first writes could stall, which is why a batch's stack declines them (``small_pages_zeros``),
    but a single run's record no more than its state and references, which NumPy gives huge pages
    anyway."""
    return Record(*arrays_in_one_block(record_shapes(n, diagnostics, actuator, barometer, readings, series=series),
                                       np.nan))


def make_record_stack(members: int, n: int, diagnostics: bool = True, actuator: bool = True,
                      barometer: bool = False, readings: int = 0) -> Record:
    """The records of ``members`` flights of ``n`` steps, stacked: arrays ``(members, *shape)``,
    zeros until each member's flight writes its rows (``member_record``)."""
    shapes = record_shapes(n, diagnostics, actuator, barometer, readings)
    return Record(*[small_pages_zeros((members, *shape)) for shape in shapes])


def small_pages_zeros(shape: tuple) -> np.ndarray:
    """Zeros of ``shape`` (float64) in memory of their own that declines transparent huge pages.

    NumPy asks the kernel for huge pages on every large array; where the kernel then compacts
    memory to find them (``/sys/kernel/mm/transparent_hugepage/defrag`` = ``madvise``, the
    common default), the first writes into a batch's fresh stack can stall for several times a
    member's flight.  Where huge pages come without compaction they are faster, but the choice
    that cannot stall is kept (``benchmarks/bench_batch.py`` times one flight into fresh memory
    as NumPy allocates it, docs/benchmarks.md).  The memory is returned when the array is freed."""
    size = math.prod(shape)
    if size == 0:
        return np.zeros(shape)
    memory = mmap.mmap(-1, 8 * size)  # anonymous: zero-filled pages on first touch
    if hasattr(mmap, "MADV_NOHUGEPAGE"):  # Linux
        memory.madvise(mmap.MADV_NOHUGEPAGE)
    return np.frombuffer(memory, dtype=np.float64).reshape(shape)


def member_record(stack: Record, i: int) -> Record:
    """The record of member ``i`` of ``stack``: views of its rows, which the loop flies into."""
    return Record(*[values[i] for values in stack])


def record_bytes_per_step() -> int:
    """Bytes of every record field in one step (all kept)."""
    return 8 * sum(max(f.width, 1) for f in RECORD_FIELDS)


class Variable(NamedTuple):
    name: str
    dims: tuple  # after "time"
    units: str | tuple  # UDUNITS-2; a tuple gives each component of its second dimension its own
    long_name: str
    source: str  # key of the values computed by sim/result.py::result_values
    kept: str = "always"  # as RecordField.kept

    def component_units(self) -> tuple:
        """The unit of each component of the second dimension (or the one unit, once)."""
        return self.units if isinstance(self.units, tuple) else (self.units,)


T, AX, ETA, NED, BODY, ACT = (), ("axis",), ("eta",), ("ned",), ("body",), ("actuators",)
# the units of the stacked variables, per component: forces and moments (Fx..Mz); position and
# attitude quaternion (N, E, D, q0..q3) and their rates; air velocity and body rates; the ten
# actuators (the two tail surfaces' and four tilt angles, the four thrusts)
WRENCH_UNITS = ("N", "N", "N", "N.m", "N.m", "N.m")  # UDUNITS' product: "." (a list attribute is space-separated)
POSE_UNITS = ("m", "m", "m", "1", "1", "1", "1")
POSE_RATE_UNITS = ("m/s", "m/s", "m/s", "1/s", "1/s", "1/s", "1/s")
BODY_UNITS = ("m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s")
ACTUATOR_UNITS = ("rad", "rad", "N", "N", "N", "N", "rad", "rad", "rad", "rad")

RESULT_VARIABLES = (
    Variable("N", T, "m", "North position", "N"),
    Variable("E", T, "m", "East position", "E"),
    Variable("D", T, "m", "Down position (altitude is -D)", "D"),
    Variable("phi", T, "rad", "roll angle (ZYX Euler)", "phi"),
    Variable("theta", T, "rad", "pitch angle (ZYX Euler)", "theta"),
    Variable("psi", T, "rad", "yaw angle (ZYX Euler), wrapped to [-pi, pi] (numpy.unwrap gives it continuous)", "psi"),
    Variable("u", T, "m/s", "ground velocity, body x (v_a + S v_w)", "u_ground"),
    Variable("v", T, "m/s", "ground velocity, body y", "v_ground_body"),
    Variable("w", T, "m/s", "ground velocity, body z", "w_ground"),
    Variable("p", T, "rad/s", "roll rate", "p"),
    Variable("q", T, "rad/s", "pitch rate", "q"),
    Variable("r", T, "rad/s", "yaw rate", "r"),
    Variable("airspeed", T, "m/s", "true airspeed V_t", "airspeed"),
    Variable("alpha", T, "rad", "angle of attack", "alpha"),
    Variable("beta", T, "rad", "sideslip angle", "beta"),
    Variable("N_ref", T, "m", "reference North position", "N_ref"),
    Variable("E_ref", T, "m", "reference East position", "E_ref"),
    Variable("D_ref", T, "m", "reference Down position", "D_ref"),
    Variable("psi_ref", T, "rad", "reference yaw angle, wrapped to [-pi, pi] as psi is (the law takes the short "
             "arc between them)", "psi_ref"),
    Variable("v_ref", NED, "m/s", "reference ground velocity (NED; zero for positioning)", "v_ref"),
    Variable("v_ground", NED, "m/s", "ground velocity (NED)", "v_ground"),
    Variable("force_cmd", AX, WRENCH_UNITS, "control wrench commanded by the law", "f_cmd"),
    Variable("force", AX, WRENCH_UNITS, "wrench acting on the airship (after saturation and lag)", "f"),
    Variable("force_demand", AX, WRENCH_UNITS, "wrench entering the saturation: the law's, its moments corrected by "
             "the attitude priority (the law's in actuator mode and in continuous control)", "f_demand"),
    Variable("z1", ETA, POSE_UNITS, "backstepping error z1 = eta - eta_d", "z1"),
    Variable("z2", ETA, POSE_RATE_UNITS, "backstepping error z2 = z1_dot + K1 z1", "z2"),
    Variable("sigma", ETA, POSE_RATE_UNITS, "sliding variable of the controller", "sigma"),
    Variable("x_hat", BODY, BODY_UNITS,
             "what the law saw: air-relative velocity u_a, v_a, w_a and rates p, q, r (body axes)", "x_hat"),
    Variable("eta_hat", ETA, POSE_UNITS, "what the law saw: position N, E, D and attitude q0..q3", "eta_hat"),
    Variable("wind", NED, "m/s", "wind velocity (NED: mean, shift and turbulence)", "wind"),
    Variable("wind_est", NED, "m/s", "wind used by the controller (Kalman estimate or true)", "wind_est"),
    Variable("wind_est_var", NED, "m2/s2", "Kalman covariance diagonal of the wind estimate", "P_diag"),
    Variable("innovation", T, "m/s", "first innovation of the wind estimator at each update (North with air "
             "data, the Pitot's without; NaN between updates)", "pitot_innovation"),
    Variable("innovation_var", T, "m2/s2", "its predicted variance", "innovation_var"),
    Variable("lyapunov", T, "1", "Lyapunov function of Table 1 (true state)", "V", "diagnostics"),
    Variable("lyapunov_dot", T, "1/s", "time derivative of the Lyapunov function along the flight", "V_dot",
             "diagnostics"),
    Variable("actuator_cmd", ACT, ACTUATOR_UNITS, "actuator commands from the allocation", "u_cmd", "actuator"),
    Variable("actuator", ACT, ACTUATOR_UNITS, "actuators after saturation and lag", "u", "actuator"),
    Variable("allocation_error", AX, WRENCH_UNITS, "desired minus allocated wrench", "alloc_error", "actuator"),
    Variable("baro_altitude", T, "m", "the barometer's altitude reading (its bias and noise in it; NaN between "
             "samples)", "baro_altitude", "barometer"),
)

# CF standard names of the variables that have one (CF standard name table; the platform's
# angles follow the aircraft convention, as the ZYX Euler angles of NED and FRD do)
STANDARD_NAMES = {"phi": "platform_roll", "theta": "platform_pitch", "psi": "platform_yaw",
                  "airspeed": "platform_speed_wrt_air"}
CONVENTIONS = "CF-1.10"  # the result file's Conventions attribute
# time from the flight's start: no CF standard_name "time", whose units need a reference date
# ("s since ..."), which would make every reader turn the seconds into dates
TIME_ATTRIBUTES = {"units": "s", "long_name": "time", "axis": "T"}


def variable_attributes(v: Variable) -> dict:
    """A result variable's attributes: its UDUNITS ``units`` or, stacking quantities of several
    units (forces and moments), ``component_units`` along its second dimension, space-separated
    as CF's lists are (``"N N N N.m N.m N.m"``; CF gives a variable one unit), its ``long_name``
    and CF ``standard_name``."""
    units = {"units": v.units} if isinstance(v.units, str) else {"component_units": " ".join(v.units)}
    standard = {"standard_name": STANDARD_NAMES[v.name]} if v.name in STANDARD_NAMES else {}
    return {**units, "long_name": v.long_name, **standard}


KEPT_NOTE = {"always": "", "diagnostics": "with `simulation.diagnostics = true`", "actuator": "actuator mode",
             "barometer": "with `[sensors.barometer]`"}


def variables_table() -> str:
    """The Markdown table of ``RESULT_VARIABLES`` (docs/results.md, "Variables")."""
    lines = ["| variable | dims | units | meaning | kept |", "| --- | --- | --- | --- | --- |"]
    for v in RESULT_VARIABLES:
        dims = ", ".join(("time", *v.dims))
        units = ", ".join(v.component_units())
        lines.append(f"| `{v.name}` | {dims} | {units} | {v.long_name} | {KEPT_NOTE[v.kept] or 'always'} |")
    return "\n".join(lines)

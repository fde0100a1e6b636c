"""An airship described by a parameter file, with every derived quantity computed.

``load_airship`` reads a TOML file (``airships/noamay.toml`` by default), validates it and
derives the equivalent ellipsoid, mass properties, virtual masses (Lamb), the mass matrix ``M``
of eq. ``dinamica:airship:reformulada`` and its inverse, drag and fin coefficients.
``Airship.plant`` packs them into ``PlantParams``, the flat record the compiled
right-hand side reads.
"""

import math
from dataclasses import dataclass, replace
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import NamedTuple

import numpy as np

from airshipsim.io.errors import InputError, read_toml, validate
from airshipsim.model.added_mass import VirtualMasses, lamb_factors, virtual_masses
from airshipsim.model.atmosphere import helium_density, isa_density
from airshipsim.model.schema import AirshipFile, balance_errors, range_errors, relation_errors, unit_errors

N_ACTUATORS = 10  # u = [delta_e, delta_r, delta_1..4, delta_v1..4] (modeling.tex)
ACTUATOR_NAMES = ("delta_e", "delta_r", "delta_1", "delta_2", "delta_3", "delta_4",
                  "delta_v1", "delta_v2", "delta_v3", "delta_v4")
WRENCH_NAMES = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
ELEVATOR, RUDDER = 0, 1


class PlantParams(NamedTuple):
    """Everything the compiled plant reads, SI units (see ``Airship`` for meanings)."""

    M: np.ndarray  # (6, 6) generalised mass matrix M = M_RB + M_A, kg / kg m / kg m^2
    M_inv: np.ndarray  # (6, 6)
    mass: float  # m, kg
    volume: float  # V, m^3
    cg: np.ndarray  # (3,) c = r_CG - r_CV, m
    gravity: float  # g, m/s^2
    temperature_offset: float  # dT of the ISA day, K
    coupling: float  # 1: Kirchhoff correction F_c on (rigid body and fins), 0: paper's Omega6 only
    potential_area: float  # eta_k (k2 - k1) A(xi_0), m^2: hull potential force Z = -rho potential_area |u| w
    potential_volume: float  # eta_k (k2 - k1) [xi_0 A(xi_0) + V_f(xi_0)], m^3: Munk moment M = rho potential_volume u w
    drag_area: float  # C_DV V^(2/3), m^2: axial drag = -1/2 rho drag_area u|u|
    crossflow_area: float  # C_dc J1, m^2: hull cross-flow force (aft of the separation station)
    crossflow_arm: float  # J2 / J1, m: body x of the cross-flow force (negative: aft)
    crossflow_moment: float  # C_dc J3, m^4: hull rotational damping
    fin_position: np.ndarray  # (4, 3) fin centres of pressure, m
    fin_normal: np.ndarray  # (4, 3) fin normals (direction of the fin's lift)
    fin_lift: float  # S_f CL_alpha eta_f, m^2 (per fin, per rad)
    fin_crossflow: float  # S_f C_Df, m^2
    fin_added_mass: float  # m_f, kg, each fin at the reference density (its share of M and its Kirchhoff couple)
    fin_added_volume: float  # m_f / rho_ref, m^3: the share of that couple the fin lift's centre of pressure holds, per density
    fin_control: float  # S_f CL_delta eta_f, m^2 (per rad)
    fin_surface: np.ndarray  # (4,) int: ELEVATOR or RUDDER
    fin_control_direction: np.ndarray  # (4, 3) force direction for a positive deflection
    thruster_position: np.ndarray  # (4, 3), m
    tilt_hold_thrust: float  # N: below this commanded thrust a tilt holds its angle (hysteresis)
    tilt_rate: float  # rad/s: the tilt servos' rate limit (inf: none)
    u_min: np.ndarray  # (10,) actuator lower limits (rad, N, rad)
    u_max: np.ndarray  # (10,)
    actuator_tau: np.ndarray  # (10,) first-order lag time constants, s
    wrench_tau: np.ndarray  # (6,) lag time constants in wrench mode, s
    wrench_max: np.ndarray  # (6,) |f| limits in wrench mode, N and N m


@dataclass(frozen=True)
class Airship:
    """A validated airship with its derived quantities (SI units), made by ``load_airship``.

    Attributes
    ----------
    name, source : str
        The airship's name and where its data comes from.
    length, diameter, volume : float
        Hull length (m), largest diameter (m), envelope volume (m^3).
    semi_axes : tuple of float
        ``(a, b)`` of the equal-volume, equal-length ellipsoid (m).
    reference_altitude, rho_ref : float
        The reference altitude (m) and its air density (kg/m^3).
    mass, helium_mass : float
        Structural mass and the lifting gas's (kg).
    cg : numpy.ndarray
        Centre of gravity from the centre of volume (m, body axes).
    inertia : numpy.ndarray
        ``J_CV`` (3, 3), kg m^2, about the centre of volume.
    virtual : VirtualMasses
        The hull's added masses (Lamb's factors).
    fin_added_mass : float
        Each fin's added mass normal to its plane (kg).
    M_fins, M : numpy.ndarray
        (6, 6) the fins' share of the mass matrix and the whole mass matrix at the CV.
    drag_coefficient, fin_lift_slope : float
        ``C_DV`` (volume-referenced) and one fin's ``CL_alpha`` on the hull (per rad).
    params : PlantParams
        What the compiled plant reads.
    """

    name: str
    source: str
    length: float
    diameter: float
    volume: float
    semi_axes: tuple[float, float]  # (a, b) of the equal-volume, equal-length ellipsoid, m
    reference_altitude: float
    rho_ref: float  # air density at the reference altitude, kg/m^3
    mass: float
    helium_mass: float
    cg: np.ndarray
    inertia: np.ndarray  # J_CV (3, 3), kg m^2, about the centre of volume
    virtual: VirtualMasses
    fin_added_mass: float  # kg, each fin, normal to its plane (equal-area disc, Lamb)
    M_fins: np.ndarray  # (6, 6) the fins' share of M, at the CV
    M: np.ndarray
    drag_coefficient: float  # C_DV, volume-referenced (V^(2/3))
    fin_lift_slope: float  # CL_alpha of one fin on the hull, per rad
    params: PlantParams

    @property
    def weighting_mass(self) -> float:
        """``m_w = m - rho V`` at the reference altitude, kg (modeling.tex)."""
        return self.mass - self.rho_ref * self.volume

    def plant(self, **changes) -> PlantParams:
        """The compiled plant's parameters, optionally with fields replaced."""
        return self.params._replace(**changes)

    def with_params(self, params: PlantParams) -> "Airship":
        """This airship as a model that believes ``params`` (e.g. ``model_params``)."""
        return replace(self, params=params, M=params.M)


def model_params(airship: Airship, mass_scale=1.0, inertia_scale=1.0, added_mass_scale=1.0, cg_offset=(0.0, 0.0, 0.0),
                 weighting_mass=0.0, aerodynamics_scale=1.0) -> PlantParams:
    """The plant's parameters as a model with these errors believes them (the defaults: exact,
    bit for bit):

    * rigid-body mass ``m' = mass_scale m`` and inertia about the CV ``J' = inertia_scale J_CV``
      in ``M_RB`` and in the weight; the centre of gravity ``c' = c + cg_offset`` (m) in ``M_RB``
      and in the restoring moment;
    * added masses ``M_A' = added_mass_scale (M_A + M_fins)``, the fins' Kirchhoff couple with them;
    * the static balance: the model's displaced air ``rho V'`` is set so that its weighting mass
      is ``m_w + weighting_mass`` (kg), whatever ``mass_scale``: a mass error is an inertia error;
    * every coefficient of ``F_a1`` times ``aerodynamics_scale`` (the fin lift's share of the
      couple with them).

    Parameters
    ----------
    airship : Airship
        The true airship.
    mass_scale, inertia_scale, added_mass_scale, aerodynamics_scale : float, default 1
        The factors above.
    cg_offset : array_like, default (0, 0, 0)
        The centre of gravity's error (m, body axes).
    weighting_mass : float, default 0
        The static balance's error (kg).

    Returns
    -------
    PlantParams
        The plant as the model believes it.
    """
    P, v, rho, k = airship.params, airship.virtual, airship.rho_ref, aerodynamics_scale
    mass = mass_scale * P.mass
    volume = P.volume + (mass - P.mass) / rho - weighting_mass / rho
    if not volume > 0.0:
        raise ValueError(f"the model's displaced air ({rho * volume:.1f} kg) would be zero or negative: "
                         f"weighting_mass = {weighting_mass} kg, mass_scale = {mass_scale} are beyond the buoyancy's reach")
    cg = P.cg + np.asarray(cg_offset, dtype=float)
    virtual = VirtualMasses(*(added_mass_scale * value for value in v))
    M = _mass_matrix(mass, cg, inertia_scale * airship.inertia, virtual) + added_mass_scale * airship.M_fins
    return P._replace(M=M, M_inv=np.linalg.inv(M), mass=mass, volume=volume, cg=cg,
                      drag_area=k * P.drag_area, crossflow_area=k * P.crossflow_area,
                      crossflow_moment=k * P.crossflow_moment, potential_area=k * P.potential_area,
                      potential_volume=k * P.potential_volume, fin_lift=k * P.fin_lift,
                      fin_crossflow=k * P.fin_crossflow, fin_added_mass=added_mass_scale * P.fin_added_mass,
                      fin_added_volume=k * P.fin_added_volume)


def law_model(airship: Airship, scenario) -> PlantParams:
    """The plant parameters as the law of ``scenario`` believes them: its ``controller.model_error``
    table's errors (``model_params``), an ``InputError`` naming that key if they are not an airship's."""
    try:
        return model_params(airship, **scenario.controller.model_error.model_dump())
    except ValueError as exc:
        raise InputError(f"scenario {scenario.name}: key 'controller.model_error': {exc}") from None


def derived_table(airship: Airship) -> str:
    """Markdown table of the quantities derived from the parameter file (docs/model.md)."""
    P, v = airship.params, airship.virtual
    a, b = airship.semi_axes
    J = airship.inertia
    rows = [
        ("equivalent ellipsoid a, b", f"{a:.3f}, {b:.4f} m", "equal volume and length: b = sqrt(3V / (4 pi a))"),
        ("fineness a/b", f"{a / b:.3f}", "of the equivalent ellipsoid"),
        ("air density at reference altitude", f"{airship.rho_ref:.5f} kg/m^3", "ISA (physics.md 6)"),
        ("helium mass", f"{airship.helium_mass:.3f} kg", "rho_He(h_ref) V, pure helium at ambient p, T"),
        ("total mass m", f"{airship.mass:.3f} kg", "components + helium"),
        ("weighting mass m_w = m - rho V", f"{airship.weighting_mass:.3f} kg", "at the reference altitude"),
        ("CG offset c", f"({airship.cg[0]:.3f}, {airship.cg[1]:.3f}, {airship.cg[2]:.3f}) m", "first moment / m"),
        ("J_CV diagonal", f"{J[0, 0]:.1f}, {J[1, 1]:.1f}, {J[2, 2]:.1f} kg m^2", "shell + helium ellipsoid + point masses"),
        ("J_CV xz product", f"{J[0, 2]:.2f} kg m^2", "-sum m x z"),
        ("virtual masses m_x', m_y' = m_z'", f"{v.m_x:.2f}, {v.m_y:.2f} kg", "Lamb k1, k2 times rho V"),
        ("virtual inertia J_y' = J_z'", f"{v.J_y:.1f} kg m^2", "Lamb k' times rho V (a^2 + b^2) / 5"),
        ("fin added mass (each)", f"{airship.fin_added_mass:.2f} kg", "equal-area disc 8/3 rho R^3 (Lamb); roll "
         f"{airship.M_fins[3, 3]:.1f} kg m^2 in M"),
        ("hull drag C_DV", f"{airship.drag_coefficient:.4f}", "Hoerner at Re_V(5 m/s) times appendage factor"),
        ("hull potential force eta_k (k2 - k1) A(xi_0)", f"{P.potential_area:.3f} m^2",
         "CZ1 V^(2/3) of physics.md 1.4(a), times rho |u| w"),
        ("hull potential moment eta_k (k2 - k1) [xi_0 A + V_f]", f"{P.potential_volume:.2f} m^3",
         "CM1 V (Munk, forebody ahead of xi_0), times rho u w"),
        ("hull cross-flow C_dc J1, arm J2/J1", f"{P.crossflow_area:.2f} m^2, {P.crossflow_arm:.2f} m",
         "aft of the separation station"),
        ("hull rotational damping C_dc J3", f"{P.crossflow_moment:.1f} m^4", "J3 = int 2r abs(xi)^3, whole hull"),
        ("fin lift slope CL_alpha (one fin)", f"{airship.fin_lift_slope:.3f} /rad", "Helmbold at the geometric aspect ratio"),
        ("fin centre of pressure", f"x = {P.fin_position[0, 0]:.2f} m, r = {P.fin_position[0, 1]:.3f} m",
         "hull radius + 45 % span"),
    ]
    lines = ["| quantity | value | how |", "| --- | --- | --- |"]
    lines += [f"| {name} | {value} | {how} |" for name, value, how in rows]
    return "\n".join(lines)


def default_airship_path() -> Path:
    return Path(str(resources.files("airshipsim") / "airships" / "noamay.toml"))


def load_airship(path: str | Path | None = None, changes: dict | None = None) -> Airship:
    """Read, validate and derive an airship from its TOML file.

    Parameters
    ----------
    path : str or path, optional
        The airship file (default NOAMAY's, bundled).
    changes : dict, optional
        Dotted keys of the file and their new values (a list index is a key:
        ``{"aerodynamics.munk_efficiency": 0.3, "mass.component.2.position": [0.6, 0, 0.7]}``); an
        entry given as ``{value, unit, source}`` gets its ``value`` replaced, and its source then
        names the change.

    Returns
    -------
    Airship
        The parameters with their sources and the derived plant (``.plant()``).
    """
    path = Path(path) if path is not None else default_airship_path()
    data = read_toml(path)
    for key, value in (changes or {}).items():
        _change(data, key, value, path)
    spec = validate(AirshipFile, data, path)
    _refuse(path, unit_errors(data))
    _refuse(path, range_errors(spec) + relation_errors(spec))
    airship = _derive(spec, str(path))
    _refuse(path, balance_errors(spec, airship.mass, airship.cg, airship.rho_ref * airship.volume))
    return airship


def _refuse(path: Path, errors: list[str]):
    """An ``InputError`` of one line per error, each naming the file, if there are any."""
    if errors:
        raise InputError("\n".join(f"{path}: {e}" for e in errors))


def _change(data: dict, key: str, value, path: Path):
    """Replace the entry at the dotted ``key`` of the raw airship file ``data`` by ``value``."""
    *parents, last = key.split(".")
    node = data
    try:
        for part in parents:
            node = node[int(part)] if isinstance(node, list) else node[part]
        entry = node[int(last)] if isinstance(node, list) else node[last]
    except (KeyError, IndexError, ValueError, TypeError):
        raise InputError(f"{path}: airship change '{key}': no such key in the airship file") from None
    if isinstance(entry, dict) and "value" in entry:
        entry["value"] = value
        entry["source"] = f"changed by the scenario (airship_changes '{key}'), was: {entry.get('source', '')}"
    elif isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value


def _derive(spec: AirshipFile, source: str) -> Airship:
    length, diameter, volume = spec.hull.length.value, spec.hull.diameter.value, spec.hull.volume.value
    a = length / 2.0
    b = math.sqrt(3.0 * volume / (4.0 * math.pi * a))  # equal-volume, equal-length ellipsoid (b < a: relation_errors)
    h_ref = spec.environment.reference_altitude.value
    dT = spec.environment.temperature_offset.value
    rho = float(isa_density(h_ref, dT))
    helium = helium_density(h_ref, dT) * volume
    thrusters = np.array(spec.thrusters.positions.value, dtype=float)

    mass, first_moment, inertia = _mass_properties(spec, a, b, helium, thrusters)
    cg = first_moment / mass
    virtual = virtual_masses(rho, volume, length, a / b)

    aero, tail = spec.aerodynamics, spec.tail
    xi_s = aero.separation_station.value
    k1, k2, _ = lamb_factors(a / b)
    J1, J2 = hull_moment(a, b, 0, -a, xi_s), hull_moment(a, b, 1, -a, xi_s, signed=True)
    drag = aero.appendage_drag_factor.value * hoerner_hull_drag(
        length / diameter, rho * aero.drag_reference_speed.value * volume ** (1 / 3) / aero.air_viscosity.value)
    cl_alpha = helmbold_lift_slope(tail.fin_aspect_ratio.value)
    S_f, arm = tail.fin_area.value, tail.fin_arm.value
    span = math.sqrt(tail.fin_aspect_ratio.value * S_f)
    r_cp = b * math.sqrt(1.0 - (arm / a) ** 2) + 0.45 * span  # centre of pressure near 45 % span
    fin_position = np.array([[-arm, r_cp, 0.0], [-arm, -r_cp, 0.0], [-arm, 0.0, -r_cp], [-arm, 0.0, r_cp]])
    fin_normal = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
    # positive delta_e (trailing edge down) lifts the tail, positive delta_r pushes it to +y
    fin_control_direction = np.array([[0.0, 0.0, -1.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
    fin_added = disc_added_mass(rho, S_f)
    M_fins = fin_added_mass_matrix(fin_added, fin_position, fin_normal)
    M = _mass_matrix(mass, cg, inertia, virtual) + M_fins
    eta_f = tail.fin_efficiency.value
    delta_max = math.radians(tail.max_deflection.value)
    t_max = spec.thrusters.max_thrust.value
    tilt = (math.radians(spec.thrusters.tilt_min.value), math.radians(spec.thrusters.tilt_max.value))
    u_min = np.array([-delta_max, -delta_max] + [0.0] * 4 + [tilt[0]] * 4)
    u_max = np.array([delta_max, delta_max] + [t_max] * 4 + [tilt[1]] * 4)
    tau = spec.actuators.time_constant.value
    eta_k = aero.munk_efficiency.value
    params = PlantParams(
        M=M, M_inv=np.linalg.inv(M), mass=mass, volume=volume, cg=cg,
        gravity=spec.environment.gravity.value, temperature_offset=dT, coupling=1.0,
        potential_area=eta_k * (k2 - k1) * ellipsoid_section(a, b, xi_s),
        potential_volume=eta_k * (k2 - k1) * (xi_s * ellipsoid_section(a, b, xi_s) + ellipsoid_volume_ahead(a, b, xi_s)),
        drag_area=drag * volume ** (2 / 3),
        crossflow_area=aero.crossflow_drag_coefficient.value * J1,
        crossflow_arm=J2 / J1,
        crossflow_moment=aero.crossflow_drag_coefficient.value * hull_moment(a, b, 3, -a, a),
        fin_position=fin_position, fin_normal=fin_normal,
        fin_lift=S_f * cl_alpha * eta_f, fin_crossflow=S_f * tail.fin_crossflow_drag_coefficient.value,
        fin_added_mass=fin_added, fin_added_volume=fin_added / rho,
        fin_control=S_f * tail.flap_effectiveness.value * cl_alpha * eta_f,
        fin_surface=np.array([ELEVATOR, ELEVATOR, RUDDER, RUDDER]),
        fin_control_direction=fin_control_direction,
        thruster_position=thrusters, tilt_hold_thrust=spec.thrusters.tilt_hold_thrust.value,
        tilt_rate=math.radians(spec.thrusters.tilt_rate.value) if spec.thrusters.tilt_rate else math.inf,
        u_min=u_min, u_max=u_max,
        actuator_tau=np.full(N_ACTUATORS, tau), wrench_tau=np.full(6, tau),
        wrench_max=np.array(spec.wrench_limits.value, dtype=float),
    )
    return Airship(
        name=spec.name, source=source, length=length, diameter=diameter, volume=volume,
        semi_axes=(a, b), reference_altitude=h_ref, rho_ref=rho, mass=mass, helium_mass=helium,
        cg=cg, inertia=inertia, virtual=virtual, fin_added_mass=fin_added, M_fins=M_fins, M=M, drag_coefficient=drag,
        fin_lift_slope=cl_alpha, params=params,
    )


def _mass_properties(spec, a, b, helium_mass, thrusters):
    """Total mass, first moment and inertia about the CV of the components plus the helium."""
    mass = helium_mass
    first = np.zeros(3)
    inertia = helium_mass * np.diag([2 * b * b, a * a + b * b, a * a + b * b]) / 5.0  # solid ellipsoid
    for comp in spec.mass.component:
        m = comp.mass.value
        if comp.shape == "shell":
            mass += m
            inertia += spheroidal_shell_inertia(m, a, b)
            continue
        points = thrusters if comp.shape == "thrusters" else np.array([comp.position.value])
        for r in points:
            mp = m / len(points)
            mass += mp
            first += mp * r
            inertia += mp * (np.dot(r, r) * np.eye(3) - np.outer(r, r))
    return mass, first, inertia


def _mass_matrix(m, c, J, virtual: VirtualMasses):
    """``M = M_RB + M_A`` at the centre of volume (physics.md section 1.3)."""
    C3 = np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
    M_RB = np.block([[m * np.eye(3), -m * C3], [m * C3, J]])
    M_A = np.diag([virtual.m_x, virtual.m_y, virtual.m_z, 0.0, virtual.J_y, virtual.J_z])
    return M_RB + M_A


def ellipsoid_section(a, b, xi):
    """Cross-section area ``A(xi) = pi b^2 (1 - xi^2 / a^2)`` (m^2) of the ellipsoid at station ``xi``."""
    return math.pi * b * b * (1.0 - (xi / a) ** 2)


def ellipsoid_volume_ahead(a, b, xi):
    """Volume ``V_f(xi) = int_xi^a A dxi`` (m^3) of the ellipsoid ahead of station ``xi``."""
    return math.pi * b * b * ((a - xi) - (a**3 - xi**3) / (3.0 * a * a))


def disc_added_mass(rho, area):
    """Added mass (kg) of a thin plate of ``area`` moving normal to itself, as the disc of equal
    area: ``8/3 rho R^3`` (Lamb, Hydrodynamics, section 108): the low-aspect-ratio fin estimate."""
    return 8.0 / 3.0 * rho * (area / math.pi) ** 1.5


def fin_added_mass_matrix(m_f, positions, normals):
    """``sum m_f g g^T`` with ``g = [n; r x n]`` (6, 6): each fin's added mass ``m_f`` acts along
    its normal ``n`` at its centre ``r``, which couples heave and pitch, sway and yaw, and gives
    the roll added inertia a body of revolution lacks."""
    M = np.zeros((6, 6))
    for r, n in zip(positions, normals):
        g = np.concatenate([n, np.cross(r, n)])
        M += m_f * np.outer(g, g)
    return M


@lru_cache(maxsize=4)
def gauss_legendre(n: int):
    """Nodes and weights of the ``n``-point Gauss-Legendre rule on ``[-1, 1]``
    (``numpy.polynomial.legendre.leggauss``: computed once per process, read only)."""
    nodes, weights = np.polynomial.legendre.leggauss(n)
    nodes.flags.writeable = weights.flags.writeable = False
    return nodes, weights


def spheroidal_shell_inertia(m, a, b, n=64):
    """Inertia (3, 3) about its centre of a thin uniform prolate-spheroid shell of mass ``m``."""
    t, w = gauss_legendre(n)
    t = (t + 1) * math.pi / 2
    w = w * math.pi / 2
    x, r = a * np.cos(t), b * np.sin(t)
    dA = 2 * math.pi * r * np.sqrt((a * np.sin(t)) ** 2 + (b * np.cos(t)) ** 2) * w
    sigma = m / dA.sum()
    Ixx = sigma * np.sum(r * r * dA)
    Iyy = sigma * np.sum((r * r / 2 + x * x) * dA)
    return np.diag([Ixx, Iyy, Iyy])


def hull_moment(a, b, k, lower, upper, signed=False, n=64):
    """``int 2 r(xi) |xi|^k dxi`` (or ``xi^k`` if ``signed``) over ``[lower, upper]`` of the ellipsoid:
    ``k = 0`` the plan area J1, ``k = 1`` its first moment J2, ``k = 3`` the arm of rotational drag J3."""
    xi, w = gauss_legendre(n)
    half = 0.5 * (upper - lower)
    xi, w = lower + half * (xi + 1), w * half
    power = xi**k if signed else np.abs(xi) ** k
    return float(np.sum(2 * b * np.sqrt(1 - (xi / a) ** 2) * power * w))


def hoerner_hull_drag(fineness, reynolds_volume):
    """Volume-referenced zero-lift hull drag ``C_DV`` (Hoerner; physics.md 1.4(c))."""
    f = fineness
    return (0.172 * f ** (1 / 3) + 0.252 * f ** -1.2 + 1.032 * f ** -2.7) / reynolds_volume ** (1 / 6)


def helmbold_lift_slope(aspect_ratio):
    """Lift-curve slope per rad of a low-aspect-ratio surface (Helmbold; physics.md 1.4(c))."""
    return 2 * math.pi * aspect_ratio / (2 + math.sqrt(aspect_ratio**2 + 4))


__all__ = ["Airship", "PlantParams", "load_airship", "lamb_factors", "ACTUATOR_NAMES", "WRENCH_NAMES"]

"""The simulations behind every figure and claim of section IV (results.tex).

A case is a bundled scenario, a controller and overrides; ``quick`` shortens the runs (for CI)
without dropping any of them.  A *draw* is what is flown together: the deterministic cases (no
turbulence) once, and each turbulent group (every controller of one scenario) once per seed, the
same seed for every controller so that their comparison is paired, and calm (no turbulence) with
each seed's sensor noise.
"""

from dataclasses import dataclass, field
from functools import cache

CONTROLLERS = ("bs", "smc", "bsmc")
EXTRA = "bsmc1"  # BSMC type 1, an extra column where cheap
BASELINES = ("pid", "lqr")  # drawn beside the paper's laws where its figures compare controllers, never in a claim
BASELINE_GROUPS = ("actual", "windshift", "mission")
FIGURE_ONLY = (EXTRA, *BASELINES)  # flown in the median-seed draws only
EPSILONS = (0.1, 0.5, 1.0)
INCREASED_LAMBDA1 = [0.25, 0.25, 0.25, 0.2, 0.2, 0.2, 0.2]

QUICK_DURATION = {"positioning-ideal": 40.0, "positioning-actual": 60.0, "windshift": 60.0, "mission-3d": 200.0}


@dataclass(frozen=True)
class Case:
    name: str  # unique, also the file name of its result
    group: str  # what it reproduces: ideal, epsilon, gains-a, gains-b, actual, windshift, mission
    scenario: str
    controller: str
    overrides: dict = field(default_factory=dict)
    label: str = ""  # what distinguishes it inside its group (epsilon = 0.5, ...)

    def with_overrides(self, extra: dict) -> "Case":
        return Case(self.name, self.group, self.scenario, self.controller, {**self.overrides, **extra}, self.label)


def all_cases(quick: bool = False) -> list[Case]:
    """Every case; ``quick`` shortens the runs.  The paper's velocity tracking is that of its 3-D
    mission (IV.C): the bundled ``velocity-tracking`` scenario feeds none of its figures or claims,
    and is not flown here."""
    cases = []
    for c in CONTROLLERS + (EXTRA,):
        cases.append(Case(f"ideal-{c}", "ideal", "positioning-ideal", c))
        cases.append(Case(f"actual-{c}", "actual", "positioning-actual", c))
        cases.append(Case(f"windshift-{c}", "windshift", "windshift", c))
        cases.append(Case(f"mission-{c}", "mission", "mission-3d", c))
    scenarios = {"actual": "positioning-actual", "windshift": "windshift", "mission": "mission-3d"}
    for group in BASELINE_GROUPS:
        cases += [Case(f"{group}-{b}", group, scenarios[group], b) for b in BASELINES]
    for c in ("smc", "bsmc"):
        for eps in EPSILONS:
            cases.append(Case(f"epsilon-{c}-{eps:g}", "epsilon", "positioning-ideal", c,
                              {"configuration.switching": "sat", "controller.epsilon": eps}, f"epsilon = {eps:g}"))
    for c in CONTROLLERS:
        cases.append(Case(f"gains-a-{c}", "gains-a", "positioning-ideal", c, {"controller.K1": 2.0},
                          "K1 = 2.0 I, default Lambda1"))
        cases.append(Case(f"gains-b-{c}", "gains-b", "positioning-ideal", c,
                          {"controller.K1": 2.0, "controller.Lambda1": INCREASED_LAMBDA1},
                          "K1 = 2.0 I, Lambda1 = diag(0.25 x3, 0.2 x4)"))
    return [case.with_overrides(_quick(case.scenario) if quick else {}) for case in cases]


def _quick(scenario: str) -> dict:
    """The shortened run of ``--quick`` (a 3-D mission flown only in part says so)."""
    partial = {"mission.partial": True} if scenario == "mission-3d" else {}
    return {"simulation.duration": QUICK_DURATION[scenario], **partial}


DETERMINISTIC = "ideal"  # the draw of every case without turbulence


@dataclass(frozen=True)
class Draw:
    group: str  # DETERMINISTIC or the group of a turbulent scenario
    seed: int | None = None  # the turbulence and noise seed (None: deterministic)
    calm: bool = False  # turbulence off
    figure: bool = False  # also the extra controller, and keep the run files

    @property
    def label(self) -> str:
        if self.seed is None:
            return "deterministic"
        return f"calm, seed {self.seed}" if self.calm else f"seed {self.seed}"


@cache
def is_turbulent(scenario: str) -> bool:
    from airshipsim.sim.scenario import load_scenario

    turbulence = load_scenario(scenario).wind.turbulence
    return turbulence is not None and turbulence.sigma > 0


def draw_group(case: Case) -> str:
    return case.group if is_turbulent(case.scenario) else DETERMINISTIC


def turbulent_groups(cases: list[Case]) -> list[str]:
    return sorted({draw_group(c) for c in cases} - {DETERMINISTIC})


def draw_cases(cases: list[Case], draw: Draw, overrides: dict | None = None) -> list[Case]:
    """The cases of ``draw`` with its seed or calm wind (and ``overrides``, a sensitivity's: the keys
    of ``overrides["*"]`` for every scenario, of ``overrides[name]`` for the scenario ``name`` and of
    ``overrides["name/controller"]`` for one controller of it)."""
    chosen = [c for c in cases if draw_group(c) == draw.group and (draw.figure or c.controller not in FIGURE_ONLY
                                                                   or draw.group == DETERMINISTIC)]
    extra = {}
    if draw.seed is not None:
        extra["simulation.seed"] = draw.seed
    if draw.calm:
        extra["wind.turbulence.sigma"] = 0.0
    overrides = overrides or {}
    return [c.with_overrides({**_not_its_own(c, {**overrides.get("*", {}), **overrides.get(c.scenario, {}),
                                                 **overrides.get(f"{c.scenario}/{c.controller}", {})}), **extra})
            for c in chosen]


def _not_its_own(case: Case, overrides: dict) -> dict:
    """``overrides`` less the keys ``case`` sets itself (a ``--quick`` run's shortened duration wins
    over a sensitivity's whole 3-D mission)."""
    return {key: value for key, value in overrides.items() if key not in case.overrides}

"""The simulations behind every figure and claim of section IV (results.tex).

A case is a bundled scenario, a controller and overrides; ``quick`` shortens the runs (for CI)
without dropping any of them.
"""

from dataclasses import dataclass, field

CONTROLLERS = ("bs", "smc", "bsmc")
EXTRA = "bsmc1"  # BSMC type 1, an extra column where cheap
EPSILONS = (0.1, 0.5, 1.0)
INCREASED_LAMBDA1 = [0.25, 0.25, 0.25, 0.2, 0.2, 0.2, 0.2]

QUICK_DURATION = {"positioning-ideal": 40.0, "positioning-actual": 60.0, "windshift": 60.0, "mission-3d": 200.0,
                  "velocity-tracking": 30.0}


@dataclass(frozen=True)
class Case:
    name: str  # unique, also the file name of its result
    group: str  # what it reproduces: ideal, epsilon, gains-a, gains-b, actual, windshift, mission, velocity
    scenario: str
    controller: str
    overrides: dict = field(default_factory=dict)
    label: str = ""  # what distinguishes it inside its group (epsilon = 0.5, ...)

    def with_overrides(self, extra: dict) -> "Case":
        return Case(self.name, self.group, self.scenario, self.controller, {**self.overrides, **extra}, self.label)


def all_cases(quick: bool = False, seed: int | None = None) -> list[Case]:
    """Every case; ``quick`` shortens the runs, ``seed`` replaces the scenarios' seeds."""
    cases = []
    for c in CONTROLLERS + (EXTRA,):
        cases.append(Case(f"ideal-{c}", "ideal", "positioning-ideal", c))
        cases.append(Case(f"actual-{c}", "actual", "positioning-actual", c))
        cases.append(Case(f"windshift-{c}", "windshift", "windshift", c))
        cases.append(Case(f"mission-{c}", "mission", "mission-3d", c))
        cases.append(Case(f"velocity-{c}", "velocity", "velocity-tracking", c))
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
    extra = {"simulation.seed": seed} if seed is not None else {}
    return [case.with_overrides({**extra, **({"simulation.duration": QUICK_DURATION[case.scenario]} if quick else {})})
            for case in cases]

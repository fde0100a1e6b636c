"""Every controller by name: the paper's laws and the baselines, one line each.

The command line's choices, the plots' colours and labels, the sweep specification's names, the
scenario's gains tables (``[controller.NAME]``, a controller's ``table``) and
``airshipsim.simulate``'s dispatch are all read from ``CONTROLLERS``.  A law of the
unified framework (``factory`` None) is flown by the compiled loop itself; any other is a
``module:function`` factory ``law(scenario)`` returning a law of the contract
(``airshipsim.control.law_contract``), imported only when flown, so that the loop does not depend
on what a baseline uses (the linearisation, python-control).  ``register`` adds one from
outside the package (a test file, a user's module).
"""

from typing import NamedTuple

from airshipsim.plugin import import_named


class Controller(NamedTuple):
    """One controller of the registry."""

    label: str  # how figures and tables name it
    colour: str  # its colour in every figure (matplotlib's tab10)
    description: str  # one line for the command line's help and the docs
    factory: str | None = None  # "module:function" of law(scenario); None: a law of the unified framework
    table: str | None = None  # "module:Class" of its gains table, a scenario's [controller.NAME] (None: none)


CONTROLLERS: dict[str, Controller] = {
    "bs": Controller("BS", "#1f77b4", "backstepping (Table 2 with Lambda_s = 0)"),
    "smc": Controller("SMC", "#d62728", "sliding mode (Table 2 without the Lambda_1 z_1 term)"),
    "bsmc": Controller("BSMC", "#2ca02c", "backstepping sliding mode, type 2 (Table 2, the paper's)"),
    "bsmc1": Controller("BSMC-1", "#9467bd", "backstepping sliding mode, type 1 (sigma = K1 z1 + z2)"),
    "pid": Controller("PID", "#7f7f7f", "cascaded PID baseline (position, velocity, attitude)",
                      "airshipsim.baselines.pid:law", "airshipsim.baselines.tables:PIDGains"),
    "lqr": Controller("LQR", "#ff7f0e", "LQR baseline, gain-scheduled on the airspeed", "airshipsim.baselines.lqr:law",
                      "airshipsim.baselines.tables:LQRWeights"),
}


def register(name: str, controller: Controller):
    """Add ``controller`` (with a ``factory``) under ``name``: flown by ``airshipsim.simulate``,
    drawn in its colour, accepted by a sweep (the command line offers the built-in ones), its
    ``table`` (if any) a scenario's ``[controller.NAME]`` (read with ``Controller.gains_of``)."""
    if name in CONTROLLERS:
        raise ValueError(f"a controller named {name!r} is already registered")
    if controller.factory is None or ":" not in controller.factory:
        raise ValueError(f"controller {name!r}: factory must be 'module:function', got {controller.factory!r}")
    if controller.table is not None and ":" not in controller.table:
        raise ValueError(f"controller {name!r}: table must be 'module:Class', got {controller.table!r}")
    CONTROLLERS[name] = controller


def is_framework_law(name) -> bool:
    """Whether ``name`` (a controller as simulate takes it) names a law of the unified framework,
    flown by the compiled loop itself."""
    return isinstance(name, str) and name in CONTROLLERS and CONTROLLERS[name].factory is None


def law_of(controller, scenario):
    """The law of ``controller`` for ``scenario`` when it is not a law of the unified framework: a
    registered controller's (its factory's, imported now), a law named ``module:function`` (a
    sweep's), or ``controller`` itself (a law of the contract: a callable or a ``CompiledLaw``)."""
    from airshipsim.control.law_contract import CompiledLaw

    if isinstance(controller, str):
        if controller in CONTROLLERS:
            return import_named(CONTROLLERS[controller].factory)(scenario)
        if ":" not in controller:
            raise ValueError(f"controller {controller!r}: expected one of {', '.join(CONTROLLERS)} or a law "
                             "'module:function'")
        controller = import_named(controller)
    if not callable(controller) and not isinstance(controller, CompiledLaw):
        raise TypeError(f"controller: expected a name ({', '.join(CONTROLLERS)}), 'module:function' or a law "
                        f"law(t, m) or CompiledLaw; got a {type(controller).__name__}")
    return controller

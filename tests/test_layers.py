"""The house plan of ../shared/DESIGN.md and docs/architecture.md: a room imports only rooms on its
own floor or lower ones, and no files import each other, however indirectly.  Every import
counts: at the top of a file or inside a function (a lazy one), and the names a file gives
``import_module`` or a registry as ``"module:function"`` strings (a registry's upward names are
allowed on the floors, it being how a lower room reaches a higher one, but not in a cycle)."""

import ast
import re
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "airshipsim"

FLOORS = [  # lowest first
    {"io", "jit", "memory", "normals", "version", "parallel", "plugin", "interrupts", "callbacks"},
    {"model", "wind", "guidance"},
    {"control", "sensors", "estimators"},
    {"sim"},
    {"analysis", "metrics", "plots"},
    {"baselines", "envs", "studies", "examples"},
    {"reproduce"},
    {"cli", "__main__"},
]
FLOOR = {room: i for i, rooms in enumerate(FLOORS) for room in rooms}
NAMED = re.compile(r"""["'](airshipsim(?:\.\w+)+)(?::\w+)?["']""")  # "airshipsim.x.y" or "airshipsim.x.y:function"


def _room(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if parts[0] == "airshipsim" and len(parts) > 1 else None


def _statements(path: Path):
    """The modules ``path`` imports in statements, anywhere in it (``from a import b`` as ``a.b``
    too: ``b`` may be a module)."""
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module
            yield from (f"{node.module}.{alias.name}" for alias in node.names)
        elif isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)


def _named(path: Path):
    """The modules ``path`` names in strings: ``import_module("...")`` and registry lines."""
    yield from NAMED.findall(path.read_text())


def _file(module: str) -> Path | None:
    """The package's file of ``module`` (None: not a module of the package)."""
    if not module.startswith("airshipsim"):
        return None
    relative = Path(*module.split(".")[1:])
    for candidate in (PACKAGE / relative.with_suffix(".py"), PACKAGE / relative / "__init__.py"):
        if candidate.is_file() and str(relative) != ".":
            return candidate
    return None


def _modules():
    return [p for p in sorted(PACKAGE.rglob("*.py")) if p != PACKAGE / "__init__.py"]


def _room_of(path: Path) -> str:
    relative = path.relative_to(PACKAGE).with_suffix("")
    return relative.parts[0] if len(relative.parts) > 1 else relative.name


def test_every_room_has_a_floor_and_imports_downwards():
    upward = []
    for path in _modules():
        room = _room_of(path)
        assert room in FLOOR, f"{path.relative_to(PACKAGE)}: a room without a floor (DESIGN.md's house plan)"
        for module in _statements(path):
            target = _room(module)
            if target in FLOOR and FLOOR[target] > FLOOR[room]:
                upward.append(f"{path.relative_to(PACKAGE)} imports {module}")
    assert not upward, upward


def _graph() -> dict:
    graph = {}
    for path in _modules():
        targets = {_file(m) for m in (*_statements(path), *_named(path))}
        graph[path] = {t for t in targets if t is not None and t != path}
    return graph


def _cycles(graph: dict) -> list[list[Path]]:
    """The strongly connected components of more than one file (Tarjan)."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(component)

    for v in graph:
        if v not in index:
            visit(v)
    return found


def test_no_files_import_each_other():
    cycles = [sorted(str(p.relative_to(PACKAGE)) for p in c) for c in _cycles(_graph())]
    assert not cycles, cycles


def test_the_cycle_check_finds_a_cycle_through_a_lazy_import_or_a_name():
    a, b, c = Path("a.py"), Path("b.py"), Path("c.py")
    assert _cycles({a: {b}, b: {c}, c: set()}) == []
    assert sorted(_cycles({a: {b}, b: {c}, c: {a}})[0]) == [a, b, c]
    source = "def f():\n    from airshipsim.sim import build\nREGISTRY = {'x': 'airshipsim.baselines.pid:law'}\n"
    probe = PACKAGE.parent / "probe_layers.py"
    try:
        probe.write_text(source)
        assert {_file(m) for m in _statements(probe)} >= {PACKAGE / "sim" / "build.py"}
        assert _file(next(_named(probe))) == PACKAGE / "baselines" / "pid.py"
    finally:
        probe.unlink()


def test_the_sweep_engine_knows_nothing_of_the_paper():
    for path in sorted((PACKAGE / "studies").glob("*.py")):
        paper = {m for m in (*_statements(path), *_named(path)) if _room(m) == "reproduce"}
        assert not paper, (path.name, paper)


def test_the_compiled_aerodynamics_does_not_import_the_file_loaders():
    loaders = {"airshipsim.io.errors", "airshipsim.model.schema", "airshipsim.sim.scenario", "pydantic"}
    for name in ("aerodynamics", "dynamics", "kinodynamics", "frames", "propulsion"):
        imported = set(_statements(PACKAGE / "model" / f"{name}.py"))
        assert not imported & loaders, (name, imported & loaders)


def test_no_module_imports_the_package_init():
    """The package's ``__init__`` is the users' door, lazily importing everything: a module that
    imported it would pull the whole package in (and cycle)."""
    offenders = [str(p.relative_to(PACKAGE)) for p in _modules() if "airshipsim" in set(_statements(p))]
    assert not offenders, offenders


def test_the_analysis_takes_its_plant_functions_from_the_model():
    """Trim, linearisation and the python-control system use the plant's own functions (model),
    not the simulation's integrators or loop."""
    for path in sorted((PACKAGE / "analysis").glob("*.py")):
        loops = {m for m in _statements(path) if m.startswith("airshipsim.sim")}
        assert not loops, (path.name, loops)

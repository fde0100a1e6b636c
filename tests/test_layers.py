"""Rooms import downwards only: a module imports modules of its own layer or of lower ones."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "airshipsim"

# Lowest first; a module may import its own layer and those before it.
LAYERS = [
    {"io", "jit", "memory", "normals", "version"},
    {"model"},
    {"wind", "guidance"},
    {"control"},
    {"sim"},
    {"analysis"},
    {"baselines"},
    {"plots"},
    {"reproduce"},
    {"studies", "envs"},
    {"cli", "examples", "__main__"},
]
LAYER = {room: i for i, rooms in enumerate(LAYERS) for room in rooms}


def _room(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if parts[0] == "airshipsim" and len(parts) > 1 else None


def _imports(path: Path):
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module
        elif isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)


def test_every_module_imports_downwards():
    upward = []
    for path in sorted(PACKAGE.rglob("*.py")):
        relative = path.relative_to(PACKAGE).with_suffix("")
        room = relative.parts[0] if len(relative.parts) > 1 else relative.name
        if room == "__init__":
            continue
        assert room in LAYER, f"{relative}: a room without a layer"
        for module in _imports(path):
            target = _room(module)
            if target is not None and target in LAYER and LAYER[target] > LAYER[room]:
                upward.append(f"{relative} imports {module}")
    assert not upward, upward


def test_the_compiled_aerodynamics_does_not_import_the_file_loaders():
    loaders = {"airshipsim.io.errors", "airshipsim.model.schema", "airshipsim.sim.scenario", "pydantic"}
    for name in ("aerodynamics", "dynamics", "kinodynamics", "frames", "propulsion"):
        imported = set(_imports(PACKAGE / "model" / f"{name}.py"))
        assert not imported & loaders, (name, imported & loaders)


def test_no_module_imports_the_package_init():
    """The package's ``__init__`` is the users' door, lazily importing everything: a module that
    imported it would pull the whole package in (and cycle)."""
    offenders = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module == "airshipsim" and node.level == 0:
                offenders.append(str(path.relative_to(PACKAGE)))
            elif isinstance(node, ast.Import) and any(a.name == "airshipsim" for a in node.names):
                offenders.append(str(path.relative_to(PACKAGE)))
    assert not offenders, offenders


def test_the_analysis_takes_its_plant_functions_from_the_model():
    """Trim, linearisation and the python-control system use the plant's own functions (model),
    not the simulation's integrators or loop."""
    for path in sorted((PACKAGE / "analysis").glob("*.py")):
        loops = {m for m in _imports(path) if m.startswith("airshipsim.sim")}
        assert not loops, (path.name, loops)

"""The public API's docstrings are numpydoc (Parameters, Returns) and the package's docstrings
carry no Sphinx roles, which the docs site (mkdocstrings, numpy style) would show raw."""

import inspect
import re
from pathlib import Path

import pytest

import airshipsim

PACKAGE = Path(airshipsim.__file__).resolve().parent
ROLE = re.compile(r":(class|func|data|mod|meth|attr|obj|exc):`")
PUBLIC = [name for name in airshipsim.__all__ if name not in ("__version__", "CONTROLLERS")]


def _documented(obj) -> list:
    """``(callable, docstring)`` pairs that document ``obj``'s parameters: a function itself, a
    class by its own docstring (its constructor's parameters) and its public methods."""
    if inspect.isclass(obj):
        pairs = [(obj, inspect.getdoc(obj))]
        for name, member in vars(obj).items():
            if inspect.isfunction(member) and not name.startswith("_"):
                pairs.append((member, inspect.getdoc(member)))
        return pairs
    return [(obj, inspect.getdoc(obj))]


def _parameters(function) -> list[str]:
    try:
        signature = inspect.signature(function)
    except (TypeError, ValueError):
        return []
    return [p.name for p in signature.parameters.values() if p.name not in ("self", "cls")
            and p.kind is not p.VAR_KEYWORD]


def _names(doc: str, names) -> list[str]:
    """The ``names`` that no entry of the docstring's sections lists (``name : type`` or a
    comma-separated group of names)."""
    return [n for n in names if not re.search(rf"^(\w+, )*{re.escape(n)}\b", doc, re.M)]


@pytest.mark.parametrize("name", PUBLIC)
def test_each_public_name_has_numpydoc_parameters_and_returns(name):
    obj = getattr(airshipsim, name)
    if inspect.isclass(obj) and (hasattr(obj, "_fields") or hasattr(obj, "__dataclass_fields__")):
        doc = inspect.getdoc(obj)  # a record of values: its fields as Attributes
        fields = getattr(obj, "_fields", None) or list(obj.__dataclass_fields__)
        assert "Attributes\n----------" in doc and not _names(doc, fields), (name, _names(doc, fields))
        return
    for function, doc in _documented(obj):
        parameters = _parameters(function)
        if parameters:
            assert "Parameters\n----------" in doc and not _names(doc, parameters), (function.__qualname__,
                                                                                     _names(doc, parameters))
        returns = inspect.signature(function).return_annotation if inspect.isfunction(function) else None
        if inspect.isfunction(function) and returns not in (None, "None"):
            assert "Returns\n-------" in doc, function.__qualname__


def test_no_docstring_carries_a_sphinx_role():
    found = [f"{path.relative_to(PACKAGE)}:{i}" for path in sorted(PACKAGE.rglob("*.py"))
             for i, line in enumerate(path.read_text().splitlines(), 1) if ROLE.search(line)]
    assert not found, found


def test_every_public_function_is_annotated():
    """Each parameter (but ``**overrides``) and the return of every function ``airshipsim``
    exports carries a type hint, which editors and the API page show."""
    import inspect

    import airshipsim

    bare = []
    for name in airshipsim.__all__:
        obj = getattr(airshipsim, name)
        if not inspect.isfunction(obj):
            continue
        signature = inspect.signature(obj)
        bare += [f"{name}({p})" for p, v in signature.parameters.items()
                 if v.annotation is inspect.Parameter.empty and v.kind not in (v.VAR_KEYWORD, v.VAR_POSITIONAL)]
        bare += [f"{name} -> ?"] if signature.return_annotation is inspect.Signature.empty else []
    assert not bare, bare

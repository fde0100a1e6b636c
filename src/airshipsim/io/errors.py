"""Errors a user can act on: they name the file, the key and what was expected."""

import tomllib
from pathlib import Path

import pydantic


class InputError(Exception):
    """Bad user input; the command line prints the message and exits non-zero."""


def read_toml(path: Path) -> dict:
    """Parse a TOML file, turning syntax errors into an :class:`InputError` naming the file."""
    try:
        with open(path, "rb") as handle:
            return tomllib.load(handle)
    except FileNotFoundError:
        raise InputError(f"{path}: file not found") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not valid TOML: {exc}") from None


def validate(model: type[pydantic.BaseModel], data: dict, path: Path | str):
    """Validate ``data`` against ``model``; errors list each offending dotted key."""
    try:
        return model.model_validate(data)
    except pydantic.ValidationError as exc:
        lines = []
        for err in exc.errors():
            key = ".".join(str(part) for part in err["loc"]) or "(top level)"
            lines.append(f"{path}: key '{key}': {err['msg']} (got {err.get('input')!r})")
        raise InputError("\n".join(lines)) from None

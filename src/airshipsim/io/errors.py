"""Errors a user can act on: they name the file, the key and what was expected."""

import difflib
import os
import stat
import tomllib
import typing
from pathlib import Path

import pydantic


class InputError(Exception):
    """Bad user input; the command line prints the message and exits non-zero."""


class WriteError(Exception):
    """An output that could not be written (a full disk, a file too large, an I/O error): nothing
    was written under its name; the command line prints the message and exits 1."""


MAX_TOML_BYTES = 1024**2  # a scenario or sweep is a few kB, the bundled airship file 20 kB: 1 MB is no input of ours


def check_input_file(path: Path, what: str, max_bytes: int | None = None) -> int:
    """The size (bytes) of the input ``path``, a regular file (or a link to one) of at most
    ``max_bytes``; else an ``InputError`` naming it: a FIFO or a device (``/dev/urandom``,
    ``/dev/zero``) would hang the reader or fill the memory, a directory is not a file."""
    try:
        status = os.stat(path)
    except FileNotFoundError:
        raise InputError(f"{path}: file not found") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    if stat.S_ISDIR(status.st_mode):
        raise InputError(f"{path}: is a directory; expected {what}") from None
    if not stat.S_ISREG(status.st_mode):
        raise InputError(f"{path}: not a regular file (a FIFO, a socket or a device); expected {what}")
    if max_bytes is not None and status.st_size > max_bytes:
        raise InputError(f"{path}: {status.st_size / 1024**2:.1f} MB; expected {what} of at most "
                         f"{max_bytes / 1024**2:.0f} MB")
    return status.st_size


def read_toml(path: Path) -> dict:
    """Parse a TOML file, turning syntax errors into an ``InputError`` naming the file (a regular
    file of at most ``MAX_TOML_BYTES``, ``check_input_file``)."""
    check_input_file(path, "a TOML file", MAX_TOML_BYTES)
    try:
        with open(path, "rb") as handle:
            text = handle.read(MAX_TOML_BYTES + 1)  # the file may have grown since it was checked
        if len(text) > MAX_TOML_BYTES:
            raise InputError(f"{path}: grew beyond {MAX_TOML_BYTES / 1024**2:.0f} MB while read")
        return tomllib.loads(text.decode("utf-8"))
    except FileNotFoundError:
        raise InputError(f"{path}: file not found") from None
    except PermissionError:
        raise InputError(f"{path}: cannot be read (permission denied)") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text file (expected UTF-8 TOML)") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not valid TOML: {exc}") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot be read ({exc.strerror or exc})") from None


def validate(model: type[pydantic.BaseModel], data: dict, path: Path | str, overrides: dict | None = None):
    """Validate ``data`` against ``model``; errors list each offending dotted key, and name the
    ``--set KEY=VALUE`` that gave it where the key came from ``overrides``."""
    try:
        return model.model_validate(data)
    except pydantic.ValidationError as exc:
        grouped = {}  # the entries of one list with the same error make one line
        for err in exc.errors():
            loc = err["loc"]
            entry = loc[-1] if loc and isinstance(loc[-1], int) else None
            key = ".".join(str(part) for part in (loc[:-1] if entry is not None else loc)) or "(top level)"
            msg = err["msg"].removeprefix("Value error, ") + (_did_you_mean(model, loc) if err["type"] == "extra_forbidden"
                                                              else "")
            grouped.setdefault((key, msg), []).append((entry, err.get("input")))
        lines = []
        for (key, msg), entries in grouped.items():
            given = next((k for k in (overrides or {}) if key == k or key.startswith(k + ".") or k.startswith(key + ".")),
                         None)
            source = f"--set {given}={overrides[given]!r} (over {path})" if given else str(path)
            where = f" (entries {', '.join(str(e) for e, _ in entries)})" if entries[0][0] is not None else ""
            lines.append(f"{source}: key '{key}'{where}: {msg} (got {entries[0][1]!r})")
        raise InputError("\n".join(lines)) from None


def _did_you_mean(model: type[pydantic.BaseModel], loc: tuple) -> str:
    """``" (did you mean 'KEY'?)"`` for the unknown key at ``loc``, if a key of its table is close,
    or why it is gone if the table names it among its ``removed_keys``."""
    table = model
    for part in loc[:-1]:
        field = table.model_fields.get(part) if isinstance(part, str) else None
        added = getattr(table, "added_tables", dict)()  # a block added from outside: its own table
        if field is None and part in added:
            table = added[part]
            continue
        if field is None:
            return ""
        nested = [t for t in (field.annotation, *typing.get_args(field.annotation))
                  if isinstance(t, type) and issubclass(t, pydantic.BaseModel)]
        if not nested:
            return ""
        table = nested[0]
    removed = getattr(table, "removed_keys", {}).get(str(loc[-1]))
    if removed:
        return f" (removed: {removed})"
    close = difflib.get_close_matches(str(loc[-1]), list(table.model_fields), n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""

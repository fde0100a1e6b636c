"""The base of every input table (a scenario's, a block's, a sweep's, an airship file's): unknown
keys, non-finite numbers and values of another type refused, and each key declared with its unit
and meaning.

Types are strict: a number is a TOML number (an integer where a float is asked is one), never a
string (``"0.3"``) or a boolean (``true``); a boolean is ``true`` or ``false``, never a number or
``"no"``; an integer never a float or a boolean; a string holds no NUL and nothing UTF-8 cannot
encode (it goes into the result's attributes).  The message names the key and the type asked."""

import difflib
from typing import Annotated, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator
from pydantic_core import PydanticCustomError


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, strict=True)

    @field_validator("*", mode="after")
    @classmethod
    def _writable_text(cls, value):
        """A string is text every output holds (a result's attributes, a table's cells, a file
        name): no NUL character, nothing UTF-8 cannot encode (a lone surrogate from Python)."""
        if isinstance(value, str):
            try:
                value.encode("utf-8")
            except UnicodeEncodeError:
                raise ValueError("expected text that UTF-8 can encode (it holds a lone surrogate)") from None
            if "\x00" in value:
                raise ValueError("expected text without a NUL character")
        return value


class WithAdded(Strict):
    """A table that may also hold the tables of blocks added from outside the package, each under
    its registered name (``[sensors.NAME]``, ``[wind.NAME]``): ``added_tables`` gives each name's
    table, by which its keys are checked; any other key is refused, as a ``Strict`` table's are.
    ``added`` holds them, validated, in the order of their names."""

    model_config = ConfigDict(extra="allow", allow_inf_nan=False, strict=True)
    added_what: ClassVar[str] = "block"  # what the added tables are, for the message of an unknown key
    registered_by: ClassVar[str] = ""  # the function that registers one

    @classmethod
    def added_tables(cls) -> dict[str, type[BaseModel]]:
        """The table of each name registered for this table (none here)."""
        return {}

    @model_validator(mode="after")
    def _added_are_registered(self):
        tables = self.added_tables()
        for name, value in list((self.__pydantic_extra__ or {}).items()):
            if name not in tables:
                raise key_error(name, value, self._unknown(name, tables))
            try:
                self.__pydantic_extra__[name] = tables[name].model_validate(value)
            except ValidationError as exc:
                raise ValidationError.from_exception_data(exc.title, [
                    {"type": e["type"], "loc": (name, *e["loc"]), "input": e.get("input"),
                     **({"ctx": e["ctx"]} if "ctx" in e else {})} for e in exc.errors()]) from None
        return self

    @classmethod
    def _unknown(cls, name: str, tables: dict) -> str:
        """Why the key ``name`` is refused: it was removed (``removed_keys``: what replaced it),
        or it names neither a key nor a registered block (the closest of them, if any is close)."""
        removed = getattr(cls, "removed_keys", {}).get(name)
        if removed:
            return f"not a key of this table (removed: {removed})"
        close = difflib.get_close_matches(name, [*cls.model_fields, *tables], n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        names = ", ".join(repr(t) for t in tables) or "none yet"
        return f"not a key of this table, nor a {cls.added_what} added with {cls.registered_by} (registered: {names}){hint}"

    @property
    def added(self) -> dict[str, BaseModel]:
        """The added blocks' tables, by name, in the order of the names."""
        return dict(sorted((self.__pydantic_extra__ or {}).items()))


def key_error(name: str, value, message: str) -> ValidationError:
    """A validation error of the key ``name`` (given ``value``) of the table being validated: raised
    inside a validator, pydantic places it under the table's own key."""
    return ValidationError.from_exception_data("table", [
        {"type": PydanticCustomError("key_error", message), "loc": (name,), "input": value}])


def key(default=..., unit: str = "", meaning: str = "", **constraints):
    """A key with its unit and meaning (``docs/scenarios.md`` is generated from them); a list
    default is copied for each table."""
    extra = {"json_schema_extra": {"unit": unit}, "description": meaning}
    if isinstance(default, (list, tuple)):
        values = list(default)
        return Field(default_factory=lambda: list(values), **extra, **constraints)
    return Field(default=default, **extra, **constraints)


def within(low: float, high: float):
    """A number in ``[low, high]``: the type of a list's entries (``list[within(0, 30)]``)."""
    return Annotated[float, Field(ge=low, le=high)]


def plain(value):
    """A value given from Python as its TOML type: a NumPy scalar (a pandas cell, a seed from
    ``numpy.arange``) as the Python number or boolean it holds, a NumPy array as a list; anything
    else as it is (a string stays a string, and is refused where a number is asked)."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value


def integer(what: str, value, low: int = 0) -> int:
    """``value`` as an ``int`` if it is an integer of at least ``low`` (a Python or NumPy integer,
    never a float such as 2.7 or a boolean), else a ``TypeError`` or ``ValueError`` naming ``what``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{what}: expected an integer, got {value!r} ({type(value).__name__})")
    if value < low:
        raise ValueError(f"{what}: expected an integer of at least {low}, got {value}")
    return int(value)

"""The base of every input table (a scenario's, a block's, a sweep's): unknown keys and
non-finite numbers refused, and each key declared with its unit and meaning."""

from pydantic import BaseModel, ConfigDict, Field


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


def key(default=..., unit: str = "", meaning: str = "", **constraints):
    """A key with its unit and meaning (``docs/scenarios.md`` is generated from them); a list
    default is copied for each table."""
    extra = {"json_schema_extra": {"unit": unit}, "description": meaning}
    if isinstance(default, (list, tuple)):
        values = list(default)
        return Field(default_factory=lambda: list(values), **extra, **constraints)
    return Field(default=default, **extra, **constraints)

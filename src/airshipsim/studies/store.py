"""A sweep's folder, written so that nothing finished is lost.

``DIR/spec.toml`` is the resolved sweep; each finished chunk of runs is one Parquet part
``DIR/parts/chunk-NNNNN.parquet``, written to a temporary name, flushed to the disk and renamed
(a part is whole or absent, whatever kills the process); at the end the parts are compacted into
``DIR/runs.parquet`` (the same way) and removed.  A folder is resumed only by the same sweep.
"""

import os
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from airshipsim.interrupts import finish_first
from airshipsim.io.errors import InputError
from airshipsim.io.outputs import partial_path
from airshipsim.sim.scenario import dump_toml

FIXED_FIRST = ("run_id", "sample", "controller")
AFTER_VALUES = ("status", "message")


def flattened(data: dict, prefix: str = "") -> dict:
    """``{dotted key: value}`` of nested tables."""
    flat = {}
    for key, value in data.items():
        if isinstance(value, dict) and value:
            flat.update(flattened(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def differences(old: dict, new: dict) -> list[str]:
    """What differs between two resolved sweeps, one line per dotted key."""
    a, b = flattened(old), flattened(new)
    return [f"{key}: {a.get(key, '(absent)')!r} -> {b.get(key, '(absent)')!r}"
            for key in sorted(set(a) | set(b)) if a.get(key) != b.get(key)]


def _fsync_folder(folder: Path):
    descriptor = os.open(folder, os.O_RDONLY)
    try:
        os.fsync(descriptor)
    finally:
        os.close(descriptor)


def write_durably(path: Path, write) -> Path:
    """``write(temporary_path)``, then flush it to the disk and rename it over ``path``."""
    tmp = partial_path(path)
    tmp.unlink(missing_ok=True)
    with finish_first():  # an interrupt meanwhile stops the sweep once the file is in place
        try:
            write(tmp)
            with open(tmp, "rb+") as handle:
                os.fsync(handle.fileno())
            os.replace(tmp, path)
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise
        _fsync_folder(path.parent)
    return path


class SweepFolder:
    """The output folder of one sweep (see the module docstring)."""

    def __init__(self, folder: Path):
        self.folder = Path(folder)
        self.parts = self.folder / "parts"
        self.spec = self.folder / "spec.toml"
        self.runs = self.folder / "runs.parquet"
        self.series = self.folder / "series"

    def open(self, resolved: dict, resume: bool, force: bool) -> None:
        """Start the sweep ``resolved`` here, or resume it: a folder holding another sweep is
        refused (naming what differs) unless ``force``, which clears it."""
        import tomllib

        if self.spec.exists():
            old = tomllib.loads(self.spec.read_text())
            changed = differences(old, resolved)
            if changed and not force:
                raise InputError(f"{self.spec}: this folder holds another sweep; what differs:\n  "
                                 + "\n  ".join(changed) + "\n(use another --out, or --force to discard its runs)")
            if changed:
                self.clear()
        elif resume:
            raise InputError(f"{self.spec}: nothing to resume (no sweep was started in {self.folder})")
        self.parts.mkdir(parents=True, exist_ok=True)
        if not self.spec.exists():
            write_durably(self.spec, lambda tmp: tmp.write_text(dump_toml(resolved)))

    def clear(self) -> None:
        for path in [*self.parts.glob("*"), *self.series.glob("*"), self.runs, self.spec]:
            path.unlink(missing_ok=True)

    def series_path(self, chunk: int) -> Path:
        self.series.mkdir(exist_ok=True)
        return self.series / f"chunk-{chunk:05d}.nc"

    def part_path(self, chunk: int) -> Path:
        return self.parts / f"chunk-{chunk:05d}.parquet"

    def finished_chunks(self) -> set[int]:
        """The chunks whose part is on the disk (a temporary left by a killed writer is not one)."""
        return {int(p.stem.split("-")[1]) for p in self.parts.glob("chunk-*.parquet")}

    def write_part(self, chunk: int, rows: list[dict]) -> None:
        table = pa.Table.from_pandas(pd.DataFrame(rows), preserve_index=False)
        write_durably(self.part_path(chunk), lambda tmp: pq.write_table(table, tmp))

    def compact(self, chunks: int, varied: list[str]) -> pd.DataFrame:
        """The runs table from every part (sorted by ``run_id``), written as ``runs.parquet``;
        the parts are then removed."""
        if self.runs.exists() and not any(self.parts.glob("chunk-*.parquet")):
            return pd.read_parquet(self.runs)
        missing = sorted(set(range(chunks)) - self.finished_chunks())
        if missing:
            raise RuntimeError(f"{self.parts}: chunks {missing[:5]} are missing")
        frames = [pd.read_parquet(self.part_path(i)) for i in range(chunks)]
        table = pd.concat(frames, ignore_index=True).sort_values("run_id", kind="stable").reset_index(drop=True)
        metrics = [c for c in table.columns if c not in (*FIXED_FIRST, *varied, *AFTER_VALUES)]
        table = table[[*FIXED_FIRST, *[v for v in varied if v in table.columns], *AFTER_VALUES, *metrics]]
        write_durably(self.runs, lambda tmp: table.to_parquet(tmp, index=False))
        for path in self.parts.glob("chunk-*.parquet"):
            path.unlink()
        return table

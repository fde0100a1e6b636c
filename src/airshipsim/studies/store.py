"""A sweep's folder, written so that nothing finished is lost.

``DIR/spec.toml`` is the resolved sweep; each finished chunk of runs is one Parquet part
``DIR/parts/chunk-NNNNN.parquet``, written to a temporary name, flushed to the disk and renamed
(a part is whole or absent, whatever kills the process); at the end the parts are compacted into
``DIR/runs.parquet`` (the same way) and removed.  A folder is resumed only by the same sweep,
and only one sweep runs into it at a time (``DIR/.sweep.lock``, there while it runs).
"""

import os
from contextlib import contextmanager
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from airshipsim.io.errors import InputError, read_toml
from airshipsim.io.outputs import atomic_output
from airshipsim.sim.scenario import dump_toml

FIXED_FIRST = ("run_id", "sample", "controller")
LOCK = ".sweep.lock"  # held by the sweep running into the folder (``SweepFolder.locked``)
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


def _still_named(handle, path: Path) -> bool:
    """Whether the open file ``handle`` is still the file named ``path`` (not removed meanwhile)."""
    try:
        return os.fstat(handle.fileno()).st_ino == os.stat(path).st_ino
    except FileNotFoundError:
        return False


def write_durably(path: Path, write) -> Path:
    """``write(temporary_path)``, then flush it to the disk and rename it over ``path``
    (``atomic_output(durable=True)``: a full disk is one line, and the parts written before stay
    for the sweep to resume from)."""
    with atomic_output(path, durable=True) as tmp:
        write(tmp)
    return path


class SweepFolder:
    """The output folder of one sweep (see the module docstring)."""

    def __init__(self, folder: Path):
        self.folder = Path(folder)
        self.parts = self.folder / "parts"
        self.spec = self.folder / "spec.toml"
        self.runs = self.folder / "runs.parquet"
        self.series = self.folder / "series"

    @contextmanager
    def locked(self):
        """Hold the folder's lock (``LOCK``, an advisory ``flock`` the system releases when the
        process ends, however it ends) while the sweep runs: a second sweep into the same folder is
        refused, naming the process that holds it.  The lock file is removed on leaving (a lock
        taken on a file another process removed meanwhile is taken again, on the new one)."""
        path = self.folder / LOCK
        while True:
            handle = self._lock_file(path)
            if _still_named(handle, path):
                break
            handle.close()
        try:
            handle.seek(0)
            handle.truncate()
            handle.write(str(os.getpid()))
            handle.flush()
            yield self
        finally:
            path.unlink(missing_ok=True)
            handle.close()

    def _lock_file(self, path: Path):
        """``path`` opened and locked, or an ``InputError`` naming who holds it."""
        import fcntl

        try:
            handle = open(path, "a+")
        except OSError as exc:
            raise InputError(f"{path}: cannot open the sweep folder's lock ({exc.strerror or exc}); "
                             "remove it, or give another --out") from None
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.seek(0)
            holder = handle.read().strip() or "unknown"
            handle.close()
            raise InputError(f"{self.folder}: another sweep is running into this folder (process {holder}); "
                             "wait for it to end, or give another --out") from None
        return handle

    def open(self, resolved: dict, resume: bool, force: bool) -> None:
        """Start the sweep ``resolved`` here, or resume it: a folder holding another sweep (or one
        whose ``spec.toml`` cannot be read) is refused, naming what differs, unless ``force``,
        which clears it.  What this class would not have written is refused, naming it
        (``check_contents``)."""
        self.check_contents()
        if self.spec.exists():
            try:
                changed = differences(read_toml(self.spec), resolved)
            except InputError as exc:
                changed = [f"its spec.toml cannot be read ({exc})"]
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

    def check_contents(self) -> None:
        """Refuse, naming it, what a sweep does not write: a folder where its file goes
        (``spec.toml``, ``runs.parquet``) or a file where its folder goes (``parts``,
        ``series``), and a Parquet file that is not whole (the table, a part: they are written
        whole or not at all, so another program wrote or damaged it)."""
        for path, folder in ((self.spec, False), (self.runs, False), (self.parts, True), (self.series, True)):
            if os.path.lexists(path) and (path.is_symlink() or path.is_dir() != folder):
                found = "a symbolic link" if path.is_symlink() else "a folder" if path.is_dir() else "a file"
                raise InputError(f"{path}: is {found}, where a sweep keeps its {'folder' if folder else 'file'} of "
                                 f"that name; remove it, or give another --out")
        for path in [self.runs, *self.parts.glob("chunk-*.parquet")] if self.parts.is_dir() else [self.runs]:
            if path.exists():
                try:
                    pq.read_metadata(path)
                except (OSError, pa.ArrowException) as exc:
                    raise InputError(f"{path}: not a whole Parquet table ({exc}); remove it (the sweep flies "
                                     "its runs again), or give another --out") from None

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

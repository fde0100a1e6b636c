"""Outputs written whole or not at all, to paths checked before any work is done."""

import os
import re
import stat
from contextlib import contextmanager
from pathlib import Path

from airshipsim.interrupts import finish_first
from airshipsim.io.errors import InputError

PARTIAL = ".partial"  # the temporary name of an output is ``.NAME.partial.SUFFIX`` beside it


def partial_path(target: Path) -> Path:
    """The temporary file beside ``target`` (same suffix, so writers that infer the format work)."""
    return target.with_name(f".{target.stem}{PARTIAL}{target.suffix}")


@contextmanager
def atomic_output(target):
    """Yield a temporary path beside ``target``; on success it is renamed over ``target`` (an
    atomic replace: a reader sees the old file or the new one, never a part), on any failure it is
    removed.  A Ctrl-C or SIGTERM meanwhile stops the command once the file is in place
    (``airshipsim.interrupts.finish_first``).  A temporary left by a killed process is removed first."""
    target = Path(target)
    refuse_non_regular(target, "output")
    tmp = partial_path(target)
    tmp.unlink(missing_ok=True)
    with finish_first():
        try:
            yield tmp
            os.replace(tmp, target)
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise


def refuse_non_regular(path: Path, what: str) -> None:
    """Refuse a target that exists and is not a regular file: a directory, a symbolic link (even
    to a regular file), a device, a FIFO or a socket.  An output replaces its file whole
    (``atomic_output``), so it would replace the link or the device node itself."""
    if not os.path.lexists(path):
        return
    mode = os.lstat(path).st_mode
    if stat.S_ISREG(mode):
        return
    kind = ("a directory" if stat.S_ISDIR(mode) else "a symbolic link" if stat.S_ISLNK(mode) else
            "a device" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) else "a FIFO" if stat.S_ISFIFO(mode) else
            "a socket")
    raise InputError(f"{path}: is {kind}, not a regular file; expected the name of the {what} (a new file or "
                     "one to replace)")


def check_output_file(path, what: str = "output file", inputs=()) -> Path:
    """Refuse, before any flight, an output path that cannot be written or must not be: one that
    exists and is not a regular file (``refuse_non_regular``), one of the command's
    ``inputs`` (paths; the same file by any name), a folder under a regular file, or a folder
    without write permission.  Creates the folder."""
    path = Path(path)
    refuse_non_regular(path, what)
    for source in inputs:
        if source is not None and _same_file(path, Path(source)):
            raise InputError(f"{path}: is this command's input {source}; writing the {what} there would destroy "
                             "it (give another --out)")
    check_output_folder(path.parent, what, named=path)
    return path


def _same_file(a: Path, b: Path) -> bool:
    """Whether ``a`` and ``b`` name one file (hard links and other spellings included)."""
    if a.exists() and b.exists():
        return os.path.samefile(a, b)
    return a.resolve() == b.resolve()


def check_output_folder(folder, what: str = "output folder", named=None) -> Path:
    """Create ``folder`` if needed and check that a file can be written in it (``named``: the
    file the message names instead of the folder)."""
    folder = Path(folder)
    blocking = next((p for p in [folder, *folder.parents] if p.exists() and not p.is_dir()), None)
    if blocking is not None:
        raise InputError(f"{named or folder}: cannot write the {what} there ({blocking} is a file, not a folder)")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".airshipsim-write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except (OSError, ValueError) as exc:
        reason = exc.strerror or str(exc) if isinstance(exc, OSError) else str(exc)
        raise InputError(f"{named or folder}: cannot write the {what} there ({reason})") from None
    return folder


def safe_file_name(name: str, fallback: str = "scenario") -> str:
    """``name`` reduced to letters, digits, ``.``, ``_`` and ``-`` (no folder, no leading dot)."""
    cleaned = re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("._")
    return cleaned or fallback


def write_csv(path, rows: list[dict], columns: list[str] | None = None) -> Path:
    """Write ``rows`` (dicts) as CSV, whole or not at all."""
    import csv

    with atomic_output(path) as tmp, open(tmp, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns or list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)
    return Path(path)


def save_figure(fig, path, **kw) -> Path:
    """``fig.savefig`` whole or not at all (the format from the suffix)."""
    with atomic_output(path) as tmp:
        fig.savefig(tmp, **kw)
    return Path(path)

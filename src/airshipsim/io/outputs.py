"""Outputs written whole or not at all, to paths checked before any work is done."""

import os
import re
import shutil
import stat
from contextlib import contextmanager
from pathlib import Path

from airshipsim.interrupts import finish_first
from airshipsim.io.errors import InputError, WriteError

PARTIAL = ".partial"  # the temporary name of an output is ``.NAME.partial.SUFFIX`` beside it


def partial_path(target: Path) -> Path:
    """The temporary file beside ``target`` (same suffix, so writers that infer the format work)."""
    return target.with_name(f".{target.stem}{PARTIAL}{target.suffix}")


@contextmanager
def atomic_output(target, durable: bool = False):
    """Yield a temporary path beside ``target``; on success it is renamed over ``target`` (an
    atomic replace: a reader sees the old file or the new one, never a part), on any failure it is
    removed, and an ``OSError`` (a full disk) becomes a one-line ``WriteError``.  ``durable``:
    the file is flushed to the disk before the rename and the folder after it, so that a power
    loss too leaves the old file or the new one (a sweep's parts).  A Ctrl-C or SIGTERM meanwhile
    stops the command once the file is in place (``airshipsim.interrupts.finish_first``).  A
    temporary left by a killed process is removed first."""
    target = Path(target)
    refuse_non_regular(target, "output")
    tmp = partial_path(target)
    tmp.unlink(missing_ok=True)
    with finish_first():
        try:
            yield tmp
            if durable:
                _fsync(tmp)
            os.replace(tmp, target)
            if durable:
                _fsync(target.parent)
        except OSError as exc:
            tmp.unlink(missing_ok=True)
            raise write_error(target, exc) from None
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise


def _fsync(path: Path) -> None:
    """Flush the file or folder ``path`` to the disk."""
    descriptor = os.open(path, os.O_RDONLY)
    try:
        os.fsync(descriptor)
    finally:
        os.close(descriptor)


def write_error(target: Path, exc: OSError) -> WriteError:
    """The one-line ``WriteError`` of ``exc`` raised while ``target`` was written."""
    code = exc.errno or next(map(int, re.findall(r"\[errno (\d+)\]", str(exc))), None)  # Arrow names it in its text
    reason = os.strerror(code) if code else exc.strerror or str(exc).splitlines()[0]
    return WriteError(f"{target}: cannot be written ({reason}); nothing was written under that name")


def write_bytes(target, data: bytes) -> Path:
    """Write ``data`` whole or not at all (``atomic_output``), after checking that the disk has
    room for it: a writer that fills the disk may fail in ways a library does not survive (HDF5
    crashed on a full disk), so files are built in memory and written here."""
    target = Path(target)
    free = shutil.disk_usage(target.parent).free
    if len(data) > free:
        raise WriteError(f"{target}: cannot be written (it takes {len(data) / 1024**2:.1f} MB and the disk has "
                         f"{free / 1024**2:.1f} MB free); nothing was written under that name")
    with atomic_output(target) as tmp:
        tmp.write_bytes(data)
    return target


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


def check_output_file(path, what: str = "output file", inputs=(), suffixes=None) -> Path:
    """Refuse, before any flight, an output path that cannot be written or must not be: a name
    holding a NUL byte or too long for the file system (its temporary's name counted), one
    without one of ``suffixes`` (the formats, lower case, with their dot) when given, one that
    exists and is not a regular file (``refuse_non_regular``), one of the command's ``inputs``
    (paths; the same file by any name), a folder under a regular file, or a folder without write
    permission.  Creates the folder."""
    if "\x00" in str(path):
        raise InputError(f"{str(path)!r}: a file name cannot hold a NUL byte; expected the name of the {what}")
    path = Path(path)
    _check_name_length(path, what)
    refuse_non_regular(path, what)
    for source in inputs:
        if source is not None and _same_file(path, Path(source)):
            raise InputError(f"{path}: is this command's input {source}; writing the {what} there would destroy "
                             "it (give another --out)")
    if suffixes is not None:
        check_suffix(path, what, suffixes)
    check_output_folder(path.parent, what, named=path)
    return path


def check_suffix(path: Path, what: str, suffixes) -> None:
    """Refuse a ``path`` whose suffix (any case) is none of ``suffixes``: the format follows it."""
    if path.suffix.lower() not in suffixes:
        raise InputError(f"{path}: expected the name of the {what} ending in {_one_of(suffixes)}, got "
                         f"{path.suffix or 'no suffix'} (the format is the suffix's)")


def _one_of(suffixes) -> str:
    """``".png, .pdf or .svg"``."""
    return " or ".join([", ".join(suffixes[:-1]), suffixes[-1]] if len(suffixes) > 1 else suffixes)


NAME_MAX, PATH_MAX = 255, 4096  # bytes: Linux's limits, where the file system does not say its own


def _check_name_length(path: Path, what: str) -> None:
    """Refuse a name the file system cannot hold (the temporary's, the longer, counted)."""
    name = os.fsencode(partial_path(path).name)
    folder = next((p for p in [path.parent, *path.parent.parents] if p.exists()), Path("."))
    try:
        name_max = os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError):
        name_max = NAME_MAX
    if len(name) > name_max or len(os.fsencode(str(path.absolute()))) > PATH_MAX:
        raise InputError(f"{str(path)[:80]}...: a name too long for the file system ({len(name)} bytes with the "
                         f"temporary's prefix, at most {name_max}; a path at most {PATH_MAX}); expected a shorter "
                         f"name of the {what}")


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


FIGURE_FORMATS = (".png", ".pdf", ".svg")  # what save_figure writes (matplotlib's format from the suffix)


def save_figure(fig, path, **kw) -> Path:
    """``fig.savefig`` whole or not at all, as the format of its suffix (``FIGURE_FORMATS``),
    drawn in memory first (``write_bytes``)."""
    import io

    path = Path(path)
    check_suffix(path, "figure", FIGURE_FORMATS)
    buffer = io.BytesIO()
    fig.savefig(buffer, format=path.suffix[1:].lower(), **kw)
    return write_bytes(path, buffer.getvalue())

"""Atomic file output for the Python layer: write to a temporary file beside the target,
then rename, so a failed write never leaves a half file and never touches an input.

Temporary names carry the writer's process id (``.NAME.PID.RANDOM.tmp``): one left by a
process that was killed (``kill -9`` leaves no chance to clean up) is removed by the next
write beside the same target once that process is gone. Outputs get an ordinary new file's
mode (0666 less the umask), whichever way they were made."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any


def temp_beside(target: Path, suffix: str = ".tmp") -> Path:
    """A new empty file beside ``target`` to write and then ``os.replace`` onto it, with the
    mode an ordinary new file gets; stale ones of dead writers are removed first."""
    folder = target.parent if str(target.parent) else Path(".")
    _remove_stale(folder, target.name, suffix)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.{os.getpid()}.", suffix=suffix, dir=folder)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # as an ordinary new file would be, not mkstemp's 0600
    return Path(tmp)


def _remove_stale(folder: Path, name: str, suffix: str) -> None:
    import glob

    for old in folder.glob(f".{glob.escape(name)}.*{suffix}"):
        pid = old.name[len(name) + 2 :].split(".", 1)[0]
        if pid.isdigit() and not alive(int(pid)):
            old.unlink(missing_ok=True)


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # another user's process
    return True


def write_atomic(path: str | os.PathLike[str], data: str | bytes) -> Path:
    target = Path(path)
    tmp = temp_beside(target)
    try:
        with open(tmp, "wb" if isinstance(data, bytes) else "w") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return target


def read_json(path: str | os.PathLike[str]) -> Any:
    """A JSON file's value; a file that cannot be read is a FileError, bad JSON a ParseError
    naming file:line:column."""
    from ._core import FileError

    try:
        return loads_json(Path(path).read_bytes(), str(path))
    except OSError as e:
        raise FileError(f"{path}: {e.strerror}") from None


def loads_json(data: bytes | str, origin: str) -> Any:
    """JSON text's value; bad JSON, bytes that are not UTF-8 and nesting deeper than Python's
    reader goes (about a thousand levels; the core's own readers stop at 128) are each a
    ParseError naming ``origin``."""
    import json

    from ._core import ParseError

    try:
        text = data.decode("utf-8") if isinstance(data, bytes) else data
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise ParseError(f"{origin}:{line}: not UTF-8 text (byte {e.start} is 0x{data[e.start]:02x})") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise ParseError(f"{origin}:{e.lineno}:{e.colno}: not JSON: {e.msg}") from None
    except RecursionError:
        raise ParseError(f"{origin}: nested more than Python's JSON reader allows") from None

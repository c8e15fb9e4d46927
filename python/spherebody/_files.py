"""Atomic file output for the Python layer: write to a temporary file beside the target,
then rename, so a failed write never leaves a half file and never touches an input."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

MAX_JSON_DEPTH = 128  # the core's limit (crates/spherebody-core/src/limits.rs), serde_json's own


def write_atomic(path: str | os.PathLike[str], data: str | bytes) -> Path:
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    mode = "wb" if isinstance(data, bytes) else "w"
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # as an ordinary new file would be, not mkstemp's 0600
    try:
        with os.fdopen(fd, mode) as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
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
    """JSON text's value; bad JSON, bytes that are not UTF-8 and nesting deeper than the core
    accepts (``MAX_JSON_DEPTH``, serde_json's limit) are each a ParseError naming ``origin``."""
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
        raise ParseError(f"{origin}: nested more than {MAX_JSON_DEPTH} levels deep") from None

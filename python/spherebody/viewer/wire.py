"""The viewer's wire format: one binary container for a scene (or a one-frame patch) that the
page decodes without copying. ``wire_format.json`` beside this file is the single source of
truth: this module encodes and checks by it, and the page's TypeScript types
(``viewer/src/wire_types.ts``) are generated from it (``python -m spherebody.viewer.wire``;
a test requires the committed file to equal a fresh generation).
"""

from __future__ import annotations

import json
import struct
import sys
from importlib import resources

import numpy as np

SPEC = json.loads(resources.files(__package__).joinpath("wire_format.json").read_text())
MAGIC = SPEC["magic"].encode()
ALIGN = SPEC["alignment"]


class WireError(ValueError):
    pass


def _pad(n: int) -> int:
    return (-n) % ALIGN


def encode(header: dict, arrays: list[tuple[str, int, np.ndarray]]) -> bytes:
    """`header` (the Header fields but `arrays`) and `(name, body or -1, array)` triples, each
    converted to the dtype the spec gives its name."""
    entries, blobs, offset = [], [], 0
    for name, body, a in arrays:
        spec = SPEC["arrays"].get(name)
        if spec is None:
            raise WireError(f"array '{name}' is not in wire_format.json")
        a = np.ascontiguousarray(a, dtype=np.dtype(spec["dtype"]).newbyteorder("<"))
        if a.ndim != len(spec["shape"]):
            raise WireError(f"array '{name}': {a.ndim} dimensions, the spec has {len(spec['shape'])}")
        entries.append({"name": name, "body": body, "dtype": spec["dtype"], "shape": list(a.shape), "offset": offset})
        data = a.tobytes()
        blobs += [data, b"\0" * _pad(len(data))]
        offset += len(data) + _pad(len(data))
    head = dict(header, format=SPEC["format"], version=SPEC["version"], arrays=entries)
    text = json.dumps(head, separators=(",", ":"), allow_nan=False).encode()
    text += b" " * _pad(len(text))
    return b"".join([MAGIC, struct.pack("<I", len(text)), text, *blobs])


def decode(data: bytes) -> tuple[dict, dict[tuple[str, int], np.ndarray]]:
    """The inverse of `encode` (for tests and tools): the header and `{(name, body): array}`."""
    if data[:4] != MAGIC:
        raise WireError("not a spherebody view: bad magic")
    (n,) = struct.unpack_from("<I", data, 4)
    head = json.loads(data[8 : 8 + n])
    base = 8 + n
    out = {}
    for e in head["arrays"]:
        dt = np.dtype(e["dtype"]).newbyteorder("<")
        count = int(np.prod(e["shape"])) if e["shape"] else 1
        out[(e["name"], e["body"])] = np.frombuffer(data, dt, count, base + e["offset"]).reshape(e["shape"])
    return head, out


_TS_ARRAY = {"float32": "Float32Array", "uint32": "Uint32Array", "uint16": "Uint16Array", "int16": "Int16Array", "uint8": "Uint8Array", "int8": "Int8Array"}


def typescript() -> str:
    """The TypeScript module the page imports: types and constants of the spec."""
    lines = [
        "// Generated from python/spherebody/viewer/wire_format.json by `python -m spherebody.viewer.wire`.",
        "// Do not edit: change the JSON and regenerate (a test checks this file is current).",
        "",
        f"export const MAGIC = {json.dumps(SPEC['magic'])};",
        f"export const VERSION = {SPEC['version']};",
        f"export const FORMAT = {json.dumps(SPEC['format'])};",
        f"export const ALIGNMENT = {ALIGN};",
        "",
        "export type DType = " + " | ".join(json.dumps(d) for d in SPEC["dtypes"]) + ";",
        "export type ArrayName = " + " | ".join(json.dumps(a) for a in SPEC["arrays"]) + ";",
        "",
        "export const DTYPE_BYTES: Record<DType, number> = " + json.dumps(SPEC["dtypes"]) + ";",
        "",
        "export const TYPED_ARRAYS = {",
        *[f"  {d}: {t}," for d, t in _TS_ARRAY.items()],
        "} as const;",
        "",
        "/** Each array's element type and symbolic shape, as the spec gives them. */",
        "export const ARRAYS: Record<ArrayName, { dtype: DType; shape: (string | number)[] }> = {",
        *[f"  {json.dumps(a)}: {{ dtype: {json.dumps(s['dtype'])}, shape: {json.dumps(s['shape'])} }}," for a, s in SPEC["arrays"].items()],
        "};",
    ]
    for name, fields in SPEC["types"].items():
        lines += ["", f"export interface {name} {{", *[f"  {k}: {t};" for k, t in fields.items()], "}"]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.stdout.write(typescript())

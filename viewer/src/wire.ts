// Decoding the wire format (python/spherebody/viewer/wire_format.json, via wire_types.ts):
// typed-array views onto the received buffer, checked against the spec, no copies.

import { ALIGNMENT, ARRAYS, FORMAT, MAGIC, TYPED_ARRAYS, VERSION } from "./wire_types";
import type { ArrayName, Header } from "./wire_types";

export type Typed = Float32Array | Uint32Array | Uint16Array | Int16Array | Uint8Array | Int8Array;

export class WireError extends Error {}

export interface Decoded {
  header: Header;
  arrays: Map<string, { data: Typed; shape: number[] }>;
}

function key(name: ArrayName, body: number): string {
  return `${name}#${body}`;
}

export function decode(buffer: ArrayBuffer): Decoded {
  if (buffer.byteLength < 8) throw new WireError("view data: shorter than its 8-byte preamble");
  const magic = new TextDecoder().decode(new Uint8Array(buffer, 0, 4));
  if (magic !== MAGIC) throw new WireError(`view data: magic ${JSON.stringify(magic)}, expected ${MAGIC}`);
  const headerLength = new DataView(buffer).getUint32(4, true);
  if (8 + headerLength > buffer.byteLength) throw new WireError(`view data: header of ${headerLength} bytes overruns the buffer`);
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 8, headerLength))) as Header;
  if (header.format !== FORMAT || header.version !== VERSION)
    throw new WireError(`view data: format ${header.format} v${header.version}, expected ${FORMAT} v${VERSION}`);
  const base = 8 + headerLength;
  if (base % ALIGNMENT !== 0) throw new WireError("view data: header length is not a multiple of the alignment");
  const arrays = new Map<string, { data: Typed; shape: number[] }>();
  for (const [i, e] of header.arrays.entries()) {
    const spec = ARRAYS[e.name];
    const where = `arrays[${i}] (${e.name})`;
    if (!spec) throw new WireError(`view data: ${where}: not in the wire format`);
    if (spec.dtype !== e.dtype) throw new WireError(`view data: ${where}: dtype ${e.dtype}, expected ${spec.dtype}`);
    if (spec.shape.length !== e.shape.length) throw new WireError(`view data: ${where}: ${e.shape.length} dimensions, expected ${spec.shape.length}`);
    spec.shape.forEach((s, d) => {
      if (typeof s === "number" && e.shape[d] !== s) throw new WireError(`view data: ${where}: dimension ${d} is ${e.shape[d]}, expected ${s}`);
    });
    const count = e.shape.reduce((a, b) => a * b, 1);
    const Ctor = TYPED_ARRAYS[e.dtype];
    const start = base + e.offset;
    if (e.offset % ALIGNMENT !== 0 || start + count * Ctor.BYTES_PER_ELEMENT > buffer.byteLength)
      throw new WireError(`view data: ${where}: ${count} elements at offset ${e.offset} overrun the buffer`);
    arrays.set(key(e.name, e.body), { data: new Ctor(buffer, start, count), shape: e.shape });
  }
  return { header, arrays };
}

/** The array `name` of `body` (−1 for scene-level arrays); throws naming what is missing. */
export function get<T extends Typed = Typed>(d: Decoded, name: ArrayName, body = -1): T {
  const a = d.arrays.get(key(name, body));
  if (!a) throw new WireError(`view data: no array ${name}${body >= 0 ? ` for body ${body}` : ""}`);
  return a.data as T;
}

/** Rows of frame `f` in a CSR index (`frame_start`): [start, stop). */
export function rowsOf(frameStart: Uint32Array, f: number): [number, number] {
  return [frameStart[f], frameStart[f + 1]];
}

/** Replaces frame `f`'s rows of a CSR table by `add` rows (patch), returning new arrays. */
export function spliceRows<T extends Typed>(
  frameStart: Uint32Array,
  column: T,
  f: number,
  add: T,
): { frameStart: Uint32Array; column: T } {
  const [a, b] = rowsOf(frameStart, f);
  const Ctor = column.constructor as new (n: number) => T;
  const out = new Ctor(column.length - (b - a) + add.length);
  out.set(column.subarray(0, a) as ArrayLike<number>, 0);
  out.set(add as ArrayLike<number>, a);
  out.set(column.subarray(b) as ArrayLike<number>, a + add.length);
  const starts = new Uint32Array(frameStart);
  const delta = add.length - (b - a);
  for (let k = f + 1; k < starts.length; k++) starts[k] += delta;
  return { frameStart: starts, column: out };
}

// Which sphere a ray hits first, and what the core calls that point: the local directions
// whose cosine to the outward normal (in the segment's frame) is within the core's threshold
// (header.direction_cos, best first, at least one) and the sphere's subpart when the normal
// is on its side. The tables come from the core; the page only looks them up.

export interface Hit {
  sphere: number; // numbered across bodies
  t: number;
  point: [number, number, number];
}

/** First hit of the ray o + t d (d need not be unit) among visible spheres. */
export function raycast(
  origin: ArrayLike<number>,
  dir: ArrayLike<number>,
  centers: Float32Array,
  radius: Float32Array,
  visible: (i: number) => boolean,
): Hit | null {
  const [ox, oy, oz] = [origin[0], origin[1], origin[2]];
  const [dx, dy, dz] = [dir[0], dir[1], dir[2]];
  const dd = dx * dx + dy * dy + dz * dz;
  let best: Hit | null = null;
  for (let i = 0; i < radius.length; i++) {
    if (!visible(i)) continue;
    const cx = ox - centers[3 * i], cy = oy - centers[3 * i + 1], cz = oz - centers[3 * i + 2];
    const b = cx * dx + cy * dy + cz * dz;
    const c = cx * cx + cy * cy + cz * cz - radius[i] * radius[i];
    const h = b * b - dd * c;
    if (h < 0) continue;
    const t = (-b - Math.sqrt(h)) / dd;
    if (t > 0 && (!best || t < best.t)) best = { sphere: i, t, point: [ox + t * dx, oy + t * dy, oz + t * dz] };
  }
  return best;
}

/** Rotates v by the inverse of unit quaternion q = (w, x, y, z). */
export function rotateInverse(q: ArrayLike<number>, v: [number, number, number]): [number, number, number] {
  const [w, x, y, z] = [q[0], -q[1], -q[2], -q[3]];
  // v' = v + 2 w (u × v) + 2 u × (u × v), u = (x, y, z)
  const tx = 2 * (y * v[2] - z * v[1]), ty = 2 * (z * v[0] - x * v[2]), tz = 2 * (x * v[1] - y * v[0]);
  return [v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz), v[2] + w * tz + (x * ty - y * tx)];
}

/** Named directions (best first) of a normal in the segment's frame. */
export function nameDirections(
  normalLocal: [number, number, number],
  table: number[][], // the segment's six direction vectors, in directionNames order
  directionNames: string[],
  cosLimit: number,
): string[] {
  const n = Math.hypot(...normalLocal) || 1;
  const scored = table.map((d, k) => ({ k, c: (d[0] * normalLocal[0] + d[1] * normalLocal[1] + d[2] * normalLocal[2]) / n }));
  scored.sort((a, b) => b.c - a.c || a.k - b.k);
  const best = scored[0].c;
  return scored.filter((s) => s.c >= cosLimit || s.c === best).map((s) => directionNames[s.k]);
}

/** The sphere's subpart, if any, when the normal is on the subpart's named side. */
export function nameSubpart(
  normalLocal: [number, number, number],
  subpart: number,
  subpartDirection: number,
  table: number[][],
  subparts: string[],
): string | null {
  if (subpart < 0) return null;
  if (subpartDirection >= 0) {
    const d = table[subpartDirection];
    if (d[0] * normalLocal[0] + d[1] * normalLocal[1] + d[2] * normalLocal[2] <= 0) return null;
  }
  return subparts[subpart];
}

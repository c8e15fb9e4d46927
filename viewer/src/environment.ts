// The environment's named planar polygons (convex or concave) as Lambert-shaded meshes,
// triangulated by three.js's earcut in each polygon's own plane.

import * as THREE from "three";

export function environmentMeshes(vertices: Float32Array, starts: Uint32Array, colors: Uint8Array, names: string[]): THREE.Group {
  const group = new THREE.Group();
  for (let p = 0; p + 1 < starts.length; p++) {
    const pts: THREE.Vector3[] = [];
    for (let k = starts[p]; k < starts[p + 1]; k++) pts.push(new THREE.Vector3(vertices[3 * k], vertices[3 * k + 1], vertices[3 * k + 2]));
    if (pts.length < 3) continue;
    // Newell's normal, then 2D coordinates in the plane.
    const n = new THREE.Vector3();
    for (let i = 0; i < pts.length; i++) {
      const a = pts[i], b = pts[(i + 1) % pts.length];
      n.x += (a.y - b.y) * (a.z + b.z);
      n.y += (a.z - b.z) * (a.x + b.x);
      n.z += (a.x - b.x) * (a.y + b.y);
    }
    if (n.lengthSq() === 0) continue;
    n.normalize();
    const u = new THREE.Vector3().crossVectors(Math.abs(n.z) < 0.9 ? new THREE.Vector3(0, 0, 1) : new THREE.Vector3(1, 0, 0), n).normalize();
    const v = new THREE.Vector3().crossVectors(n, u);
    const flat = pts.map((q) => new THREE.Vector2(q.dot(u), q.dot(v)));
    const triangles = THREE.ShapeUtils.triangulateShape(flat, []);
    const positions = new Float32Array(pts.flatMap((q) => [q.x, q.y, q.z]));
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.BufferAttribute(positions, 3));
    g.setIndex(triangles.flat());
    g.computeVertexNormals();
    const color = new THREE.Color(colors[3 * p] / 255, colors[3 * p + 1] / 255, colors[3 * p + 2] / 255);
    const mesh = new THREE.Mesh(g, new THREE.MeshLambertMaterial({ color, side: THREE.DoubleSide }));
    mesh.name = names[p] ?? `polygon ${p}`;
    group.add(mesh);
  }
  return group;
}

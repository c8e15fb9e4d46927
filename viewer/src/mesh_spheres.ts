// The alternative the issue allows: each sphere as an instance of a triangulated sphere
// (three.js InstancedMesh, Lambert). Polygonal, not exactly round; kept to measure against
// the impostors (`?spheres=mesh`, bench/viewer_bench.py), shaded look only.

import * as THREE from "three";
import { HIGHLIGHT, SELECTED, VISIBLE } from "./spheres";

export class MeshSphereLayer {
  readonly mesh: THREE.InstancedMesh;
  readonly centers: Float32Array;
  readonly states: Float32Array;
  private readonly base: THREE.Color[];
  private readonly m = new THREE.Matrix4();
  private readonly c = new THREE.Color();

  constructor(
    readonly radius: Float32Array,
    colors: Uint8Array,
    detail = 3,
  ) {
    const n = radius.length;
    this.mesh = new THREE.InstancedMesh(new THREE.IcosahedronGeometry(1, detail), new THREE.MeshLambertMaterial(), n);
    this.mesh.frustumCulled = false;
    this.centers = new Float32Array(3 * n);
    this.states = new Float32Array(n).fill(VISIBLE);
    this.base = Array.from({ length: n }, (_, i) => new THREE.Color(colors[3 * i] / 255, colors[3 * i + 1] / 255, colors[3 * i + 2] / 255));
  }

  setLook(): void {}

  setCamera(): void {}

  commit(): void {
    for (let i = 0; i < this.radius.length; i++) {
      const r = this.states[i] & VISIBLE ? this.radius[i] : 0;
      this.m.makeScale(r, r, r).setPosition(this.centers[3 * i], this.centers[3 * i + 1], this.centers[3 * i + 2]);
      this.mesh.setMatrixAt(i, this.m);
      const s = this.states[i];
      this.mesh.setColorAt(i, s & SELECTED ? this.c.setRGB(1, 0.85, 0.2) : s & HIGHLIGHT ? this.c.setRGB(1, 0.25, 0.15) : this.base[i]);
    }
    this.mesh.instanceMatrix.needsUpdate = true;
    if (this.mesh.instanceColor) this.mesh.instanceColor.needsUpdate = true;
  }
}

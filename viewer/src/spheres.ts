// Every sphere of every body as one camera-facing quad (all in one draw call) whose fragments are
// resolved by an exact ray–sphere test (orthographic or perspective), writing the true depth
// of the sphere surface: exactly round, correct where spheres interpenetrate, one draw call.

import * as THREE from "three";

export type Look = "shaded" | "disks" | "circles";
const LOOKS: Record<Look, number> = { shaded: 0, disks: 1, circles: 2 };

// Per-instance state bits.
export const VISIBLE = 1, HIGHLIGHT = 2, SELECTED = 4;

const vertexShader = /* glsl */ `
in vec3 center;
in float radius;
in vec3 color;
in float state;
uniform bool orthographic;
flat out vec3 vCenter;
flat out float vRadius;
flat out vec3 vColor;
flat out float vState;
out vec3 vPos;
void main() {
  vState = state;
  if (mod(state, 2.0) < 0.5) { gl_Position = vec4(2.0, 2.0, 2.0, 1.0); return; }
  vec4 c = modelViewMatrix * vec4(center, 1.0);
  vCenter = c.xyz; vRadius = radius; vColor = color;
  vec3 p;
  if (orthographic) {
    p = c.xyz + vec3(position.xy * radius, radius);
  } else {
    float d = length(c.xyz);
    if (d <= radius * 1.0001) { gl_Position = vec4(2.0, 2.0, 2.0, 1.0); return; }
    vec3 w = -c.xyz / d;
    vec3 a = abs(w.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    vec3 u = normalize(cross(a, w));
    vec3 v = cross(w, u);
    // The plane through the centre across the line of sight cuts the tangent cone in a
    // circle of radius d tan(asin(r / d)): a quad of that half-size covers the outline.
    float s = d * radius / sqrt(d * d - radius * radius);
    p = c.xyz + (u * position.x + v * position.y) * s;
  }
  vPos = p;
  gl_Position = projectionMatrix * vec4(p, 1.0);
}`;

const fragmentShader = /* glsl */ `
uniform mat4 projectionMatrix;
uniform bool orthographic;
uniform int look;
uniform vec2 cue; // view-space distances at which depth cueing is brightest and dimmest
uniform vec3 highlightColor;
uniform vec3 selectedColor;
uniform vec3 lightDir; // view space, towards the light
flat in vec3 vCenter;
flat in float vRadius;
flat in vec3 vColor;
flat in float vState;
in vec3 vPos;
out vec4 outColor;
float cueAt(float dist) { return mix(1.0, 0.35, clamp((dist - cue.x) / max(cue.y - cue.x, 1e-6), 0.0, 1.0)); }
void main() {
  vec3 ro = orthographic ? vec3(vPos.xy, 0.0) : vec3(0.0);
  vec3 rd = orthographic ? vec3(0.0, 0.0, -1.0) : normalize(vPos);
  vec3 oc = ro - vCenter;
  float b = dot(oc, rd);
  float c = dot(oc, oc) - vRadius * vRadius;
  float h = b * b - c;
  if (h < 0.0) discard;
  float t = -b - sqrt(h);
  vec3 hit = ro + t * rd;
  vec3 n = (hit - vCenter) / vRadius;
  // Window depth of the hit from the projection's z and w rows (no full matrix product).
  float cz = projectionMatrix[2][2] * hit.z + projectionMatrix[3][2];
  float cw = projectionMatrix[2][3] * hit.z + projectionMatrix[3][3];
  gl_FragDepth = 0.5 * (cz / cw) + 0.5;
  bool highlighted = mod(floor(vState / 2.0), 2.0) > 0.5;
  bool selected = mod(floor(vState / 4.0), 2.0) > 0.5;
  vec3 base = selected ? selectedColor : highlighted ? highlightColor : vColor;
  if (look == 2) {
    // circles: the outline only, no hidden-surface removal (the seed's line drawing)
    float miss = sqrt(max(dot(oc, oc) - b * b, 0.0)); // ray's closest approach to the centre
    float w = fwidth(miss) * 1.5;
    if (vRadius - miss > w) discard;
    float k = cueAt(length(vCenter));
    outColor = vec4((highlighted || selected ? base : vec3(1.0)) * k, 1.0);
    return;
  }
  float k = cueAt(length(hit));
  if (look == 1) {
    outColor = vec4(highlighted || selected ? base * k : vec3(k), 1.0);
    return;
  }
  float diffuse = max(dot(n, lightDir), 0.0);
  vec3 hv = normalize(lightDir - rd);
  float sp = max(dot(n, hv), 0.0);
  sp *= sp; sp *= sp; sp *= sp; sp *= sp; sp *= sp; // ^32, by squaring (cheaper than pow)
  float spec = sp * 0.25;
  outColor = vec4(base * (0.28 + 0.72 * diffuse) + vec3(spec), 1.0);
}`;

export class SphereLayer {
  readonly mesh: THREE.Mesh;
  /** Sphere centres (3 per sphere) and states (1 per sphere): write, then `commit()`. */
  readonly centers: Float32Array;
  readonly states: Float32Array;
  private readonly material: THREE.ShaderMaterial;
  private readonly centerAttr: THREE.BufferAttribute;
  private readonly stateAttr: THREE.BufferAttribute;

  // One quad of 4 vertices per sphere in a single plain (not instanced) draw: SwiftShader,
  // the CPU WebGL of GPU-less machines, spends far more per instance than per vertex
  // (measured: 3,090 spheres 62 ms instanced, see bench/viewer_bench.py for the result).
  constructor(
    readonly radius: Float32Array,
    colors: Uint8Array,
  ) {
    const n = radius.length;
    const corner = new Float32Array(4 * 3 * n);
    const r4 = new Float32Array(4 * n);
    const c4 = new Uint8Array(4 * 3 * n);
    const index = new Uint32Array(6 * n);
    const corners = [-1, -1, 1, -1, 1, 1, -1, 1];
    for (let i = 0; i < n; i++) {
      for (let k = 0; k < 4; k++) {
        const v = 4 * i + k;
        corner.set([corners[2 * k], corners[2 * k + 1], 0], 3 * v);
        r4[v] = radius[i];
        c4.set(colors.subarray(3 * i, 3 * i + 3), 3 * v);
      }
      index.set([4 * i, 4 * i + 1, 4 * i + 2, 4 * i, 4 * i + 2, 4 * i + 3], 6 * i);
    }
    const g = new THREE.BufferGeometry();
    g.setIndex(new THREE.BufferAttribute(index, 1));
    g.setAttribute("position", new THREE.BufferAttribute(corner, 3));
    this.centers = new Float32Array(3 * n);
    this.states = new Float32Array(n).fill(VISIBLE);
    this.centerAttr = new THREE.BufferAttribute(new Float32Array(12 * n), 3).setUsage(THREE.DynamicDrawUsage);
    this.stateAttr = new THREE.BufferAttribute(new Float32Array(4 * n), 1).setUsage(THREE.DynamicDrawUsage);
    g.setAttribute("center", this.centerAttr);
    g.setAttribute("radius", new THREE.BufferAttribute(r4, 1));
    g.setAttribute("color", new THREE.BufferAttribute(c4, 3, true));
    g.setAttribute("state", this.stateAttr);
    this.material = new THREE.ShaderMaterial({
      glslVersion: THREE.GLSL3,
      vertexShader,
      fragmentShader,
      uniforms: {
        orthographic: { value: false },
        look: { value: 0 },
        cue: { value: new THREE.Vector2(1, 5) },
        highlightColor: { value: new THREE.Color(1.0, 0.25, 0.15) },
        selectedColor: { value: new THREE.Color(1.0, 0.85, 0.2) },
        lightDir: { value: new THREE.Vector3(0.4, 0.6, 0.7).normalize() },
      },
    });
    this.mesh = new THREE.Mesh(g, this.material);
    this.mesh.frustumCulled = false;
  }

  setLook(look: Look): void {
    this.material.uniforms.look.value = LOOKS[look];
    const lines = look === "circles";
    this.material.depthTest = !lines;
    this.material.depthWrite = !lines;
    this.material.blending = lines ? THREE.AdditiveBlending : THREE.NormalBlending;
    this.material.transparent = lines;
    this.material.needsUpdate = true;
  }

  setCamera(camera: THREE.Camera, cueNear: number, cueFar: number): void {
    this.material.uniforms.orthographic.value = (camera as THREE.OrthographicCamera).isOrthographicCamera === true;
    this.material.uniforms.cue.value.set(cueNear, cueFar);
  }

  /** Marks the sphere data changed (after writing `centers` / `states`). */
  commit(): void {
    const c = this.centerAttr.array as Float32Array, st = this.stateAttr.array as Float32Array;
    const src = this.centers, states = this.states;
    for (let i = 0, n = states.length; i < n; i++) {
      const x = src[3 * i], y = src[3 * i + 1], z = src[3 * i + 2], s = states[i];
      for (let k = 0; k < 4; k++) {
        const v = 4 * i + k;
        c[3 * v] = x;
        c[3 * v + 1] = y;
        c[3 * v + 2] = z;
        st[v] = s;
      }
    }
    this.centerAttr.needsUpdate = true;
    this.stateAttr.needsUpdate = true;
  }
}

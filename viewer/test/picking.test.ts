import { describe, expect, it } from "vitest";
import { nameDirections, nameSubpart, raycast, rotateInverse } from "../src/picking";

const NAMES = ["front", "back", "left", "right", "top", "bottom"];
const TABLE = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]];
const COS50 = 0.6427876096865393;

describe("raycast", () => {
  const centers = new Float32Array([0, 0, 0, 0, 0, -3, 5, 5, 5]);
  const radius = new Float32Array([1, 1, 0.5]);
  it("finds the nearest hit and its surface point", () => {
    const hit = raycast([0, 0, 10], [0, 0, -1], centers, radius, () => true)!;
    expect(hit.sphere).toBe(0);
    expect(hit.point[2]).toBeCloseTo(1, 6);
  });
  it("skips hidden spheres and misses", () => {
    expect(raycast([0, 0, 10], [0, 0, -1], centers, radius, (i) => i !== 0)!.sphere).toBe(1);
    expect(raycast([3, 0, 10], [0, 0, -1], centers, radius, () => true)).toBeNull();
    expect(raycast([0, 0, 10], [0, 0, 1], centers, radius, () => true)).toBeNull(); // behind
  });
});

describe("naming", () => {
  it("names the directions within 50 degrees, best first", () => {
    expect(nameDirections([1, 0, 0], TABLE, NAMES, COS50)).toEqual(["front"]);
    expect(nameDirections([1, 1, 0], TABLE, NAMES, COS50)).toEqual(["front", "left"]);
    expect(nameDirections([1, 1, 1], TABLE, NAMES, COS50)).toEqual(["front", "left", "top"]); // 54.7 deg from each: the three tie for best
  });
  it("names the subpart only on its side", () => {
    expect(nameSubpart([0, 0, 1], 0, 4, TABLE, ["nail"])).toBe("nail");
    expect(nameSubpart([0, 0, -1], 0, 4, TABLE, ["nail"])).toBeNull();
    expect(nameSubpart([0, 0, -1], 0, -1, TABLE, ["nail"])).toBe("nail");
    expect(nameSubpart([0, 0, 1], -1, -1, TABLE, ["nail"])).toBeNull();
  });
  it("rotates into the segment frame by the inverse rotation", () => {
    const s = Math.SQRT1_2; // 90 deg about z: local x is world y
    const v = rotateInverse([s, 0, 0, s], [0, 1, 0]);
    expect(v[0]).toBeCloseTo(1, 12);
    expect(v[1]).toBeCloseTo(0, 12);
  });
});

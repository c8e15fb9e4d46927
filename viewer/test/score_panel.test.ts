import { describe, expect, it } from "vitest";
import { playheadY } from "../src/score_panel";

describe("the score's playhead", () => {
  it("climbs the staff a beat's pixels per beat from beat 0", () => {
    expect(playheadY(500, 28, 0.2, 0)).toBe(500);
    expect(playheadY(500, 28, 0.2, 1.0)).toBeCloseTo(500 - 5 * 28);
    expect(playheadY(500, 28, 0.2, 0.1)).toBeCloseTo(486);
  });
});

import { describe, expect, it } from "vitest";
import { Timeline } from "../src/timeline";

describe("Timeline", () => {
  it("plays at the take's rate times the speed", () => {
    const t = new Timeline(121, 1 / 120);
    t.toggle();
    expect(t.advance(0.5)).toBe(60);
    t.speed = 0.5;
    expect(t.advance(0.5)).toBe(90);
  });

  it("clamps speed to 0.1x..4x", () => {
    const t = new Timeline(10, 0.1);
    t.speed = 100;
    expect(t.speed).toBe(4);
    t.speed = 0;
    expect(t.speed).toBe(0.1);
    t.speed = Number.NaN;
    expect(t.speed).toBe(1);
  });

  it("loops, or stops at the end without loop", () => {
    const t = new Timeline(10, 0.1);
    t.toggle();
    expect(t.advance(1.25)).toBe(2); // 12.5 frames into a 10-frame loop
    t.loop = false;
    t.seek(8);
    t.toggle();
    t.toggle();
    expect(t.advance(5)).toBe(9);
    expect(t.playing).toBe(false);
    t.toggle(); // play again from the end restarts
    expect(t.frame).toBe(0);
  });

  it("steps, seeks and jumps home and end within bounds", () => {
    const t = new Timeline(300, 1 / 120);
    expect(t.step(-1)).toBe(0);
    expect(t.step(t.framesPerSecond)).toBe(120);
    expect(t.seek(1e9)).toBe(299);
    expect(t.seek(Number.NaN)).toBe(0);
    expect(t.end()).toBe(299);
    expect(t.home()).toBe(0);
    expect(t.seek(12.6)).toBe(13);
  });

  it("does not move while paused or for non-positive time", () => {
    const t = new Timeline(50, 0.02);
    expect(t.advance(1)).toBe(0);
    t.toggle();
    expect(t.advance(-1)).toBe(0);
    expect(t.label()).toBe("0.000 s  1/50");
  });

  it("refuses an empty take", () => {
    expect(() => new Timeline(0, 0.1)).toThrow(/0 frames/);
  });
});

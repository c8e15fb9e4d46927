// Time control: which frame is shown, given play/pause, speed, loop and steps.

export const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4];

export class Timeline {
  frame = 0;
  playing = false;
  loop = true;
  private speedValue = 1;
  private position = 0; // fractional frame while playing

  constructor(
    readonly nFrames: number,
    readonly frameTimeS: number,
  ) {
    if (!(nFrames >= 1) || !(frameTimeS > 0)) throw new Error(`timeline: ${nFrames} frames of ${frameTimeS} s`);
  }

  get speed(): number {
    return this.speedValue;
  }

  set speed(v: number) {
    this.speedValue = Math.min(4, Math.max(0.1, Number.isFinite(v) ? v : 1));
  }

  get durationS(): number {
    return (this.nFrames - 1) * this.frameTimeS;
  }

  get timeS(): number {
    return this.frame * this.frameTimeS;
  }

  /** Frames in one second of the take (for Shift+arrow). */
  get framesPerSecond(): number {
    return Math.max(1, Math.round(1 / this.frameTimeS));
  }

  seek(f: number): number {
    const last = this.nFrames - 1;
    this.frame = Math.min(last, Math.max(0, Math.round(Number.isFinite(f) ? f : 0)));
    this.position = this.frame;
    return this.frame;
  }

  step(n: number): number {
    this.playing = false;
    return this.seek(this.frame + n);
  }

  home(): number {
    return this.seek(0);
  }

  end(): number {
    return this.seek(this.nFrames - 1);
  }

  toggle(): boolean {
    if (!this.playing && this.frame >= this.nFrames - 1 && !this.loop) this.seek(0);
    this.playing = !this.playing;
    return this.playing;
  }

  /** Advances by `dtS` seconds of wall time while playing; returns the frame to show. */
  advance(dtS: number): number {
    if (!this.playing || !(dtS > 0)) return this.frame;
    const last = this.nFrames - 1;
    this.position += (dtS * this.speedValue) / this.frameTimeS;
    if (this.position > last) {
      if (this.loop && last > 0) this.position %= last + 1;
      else {
        this.position = last;
        this.playing = false;
      }
    }
    this.frame = Math.min(last, Math.floor(this.position));
    return this.frame;
  }

  label(): string {
    return `${this.timeS.toFixed(3)} s  ${this.frame + 1}/${this.nFrames}`;
  }
}

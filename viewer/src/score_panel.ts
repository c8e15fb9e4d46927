// The Labanotation staff beside the figure (the scene's `score_svg`, drawn by the core's
// Score.svg()), with a playhead at the frame's time. The staff reads from the bottom up;
// its SVG says where beat 0 is and how many pixels a beat takes (data-origin-y,
// data-beat-px, data-beat-s), so the playhead's height is computed, not guessed.

const SVG_NS = "http://www.w3.org/2000/svg";

/** The playhead's y in the staff's pixels at time `t` seconds. */
export function playheadY(originY: number, beatPx: number, beatS: number, t: number): number {
  return originY - (t / beatS) * beatPx;
}

export class ScorePanel {
  private readonly svg: SVGSVGElement;
  private readonly head: SVGLineElement;
  private readonly origin: number;
  private readonly beatPx: number;
  private readonly beatS: number;

  constructor(readonly host: HTMLElement, text: string) {
    const doc = new DOMParser().parseFromString(text, "image/svg+xml");
    const root = doc.documentElement;
    if (root.nodeName !== "svg") throw new Error("the scene's score is not an SVG document");
    this.svg = document.importNode(root, true) as unknown as SVGSVGElement;
    this.origin = Number(this.svg.dataset.originY);
    this.beatPx = Number(this.svg.dataset.beatPx);
    this.beatS = Number(this.svg.dataset.beatS);
    this.head = document.createElementNS(SVG_NS, "line");
    this.head.setAttribute("id", "playhead");
    this.head.setAttribute("x1", "0");
    this.head.setAttribute("x2", this.svg.getAttribute("width") ?? "0");
    this.head.setAttribute("stroke", "#e03030");
    this.head.setAttribute("stroke-width", "2");
    this.svg.appendChild(this.head);
    host.replaceChildren(this.svg);
    host.hidden = false;
    // the figure's view starts where the staff ends
    const view = document.getElementById("view");
    if (view) view.style.left = `${host.offsetWidth}px`;
    window.dispatchEvent(new Event("resize"));
  }

  /** Moves the playhead to time `t` (seconds) and keeps it in view. */
  show(t: number): number {
    const y = playheadY(this.origin, this.beatPx, this.beatS, t);
    this.head.setAttribute("y1", y.toFixed(1));
    this.head.setAttribute("y2", y.toFixed(1));
    const h = this.host.clientHeight;
    if (h > 0 && (y < this.host.scrollTop + h * 0.2 || y > this.host.scrollTop + h * 0.8)) this.host.scrollTop = y - h / 2;
    return y;
  }
}

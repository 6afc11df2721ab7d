// Drawing as animators draw: the pen's stroke (Pointer Events, with pressure where the
// device has it) becomes typed points fitted by the server's core, by the same fitting the
// SVG import uses: the fewest points within the tolerance, corners where the pen turned
// sharply. The error reached is shown; the stroke is then an ordinary part of the key.
// Line weight: where the device reads pressure, the stroke's width follows it along the
// stroke: the server carries the pen's pressure to each typed point by where the ink passed
// it, and the row ends with its width factor, twice the pressure there ([x, y, kind,
// factor]: 0.5, a mouse's or a light pen's, keeps the style's width), the scene model's
// line weight, drawn by every renderer and blended between keys like the points.

import { ApiError, post } from "./api.js";
import { say } from "./messages.js";
import { ensureTarget } from "./reader.js";
import { store } from "./store.js";

/** Whether the device read pressure for these samples (a mouse: 0.5 pressed, 0 hovering). */
export function pressed(samples) {
  const ps = samples.map((s) => s[2]).filter((p) => p > 0);
  return ps.length > 0 && !ps.every((p) => p === 0.5);
}

class Pen {
  constructor() {
    this.tolerance = 1.5; // scene pixels
    this.ink = null; // [[x, y, pressure]…] of the stroke being drawn
    this.last = null; // the server's answer for the last stroke
    this.lastInk = null; // and its samples, [x, y, pressure]
    this.strokes = 0; // strokes fitted (read by the tests)
    this.listeners = [];
  }

  onChange(fn) {
    this.listeners.push(fn);
  }

  begin(x, y, pressure) {
    this.ink = [[x, y, pressure]];
  }

  add(x, y, pressure) {
    if (!this.ink) return;
    const [px, py] = this.ink.at(-1);
    if (x !== px || y !== py) this.ink.push([x, y, pressure]);
  }

  cancel() {
    this.ink = null;
  }

  /** The pen lifted: fit the stroke and add it to the key (or make it the motion path). */
  async finish() {
    const samples = this.ink;
    if (!samples || samples.length < 2) {
      this.ink = null;
      return;
    }
    const method = store.targetMethod();
    const path = store.sel.target?.type === "path";
    this.lastInk = samples;
    let r;
    try {
      const body = { points: samples.map(([x, y]) => [x, y]), tolerance: this.tolerance, method };
      if (!path && pressed(samples)) body.pressures = samples.map((s) => Math.max(0, Math.min(1, s[2])));
      r = await post("/api/fit", body);
    } catch (e) {
      this.ink = null;
      if (e instanceof ApiError) say("pen", { level: "warn", text: `The stroke was not kept: ${e.message}` });
      return;
    }
    this.ink = null;
    store.change(path ? "draw the motion path" : "draw a freehand stroke", (doc) => {
      const t = ensureTarget(doc);
      if (path) {
        t.points = r.points;
      } else {
        const before = t.points.filter((p) => p[2] === "start").length;
        t.points.push(...r.points);
        if (r.closed) t.closed = [...(t.closed || []), before];
      }
      store.sel.point = t.points.length - 1;
    });
    this.last = r;
    this.strokes++;
    for (const fn of this.listeners) fn(r);
    store.emit("sel");
  }

  /** What the last stroke became, for the bar. */
  summary() {
    const r = this.last;
    if (!r) return "";
    const corners = r.corners ? ` · ${r.corners} corner${r.corners > 1 ? "s" : ""}` : "";
    return `${r.points.length} points${corners} · error ${r.error.toFixed(2)} px (tolerance ${r.tolerance})`;
  }
}

export const pen = new Pen();

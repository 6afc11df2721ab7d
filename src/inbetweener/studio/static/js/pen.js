// Drawing as animators draw: the pen's stroke (Pointer Events, with pressure where the
// device has it) becomes typed points fitted by the server's core, by the same fitting the
// SVG import uses: the fewest points within the tolerance, corners where the pen turned
// sharply. The error reached is shown; the stroke is then an ordinary part of the key.
// Line weight: where the device reads pressure, the stroke's width follows the pen's mean
// pressure (a style of that width, named for the stroke: the scene's styles are per
// stroke, so every renderer draws it; a width along the stroke is not in the scene model).

import { ApiError, post } from "./api.js";
import { say } from "./messages.js";
import { ensureTarget } from "./reader.js";
import { store } from "./store.js";

const DEFAULT_WIDTH = 2; // the scene's default line width (style.py)

/** The width a stroke drawn at these pressures gets, from the width it would have had:
 * the mean pressure times two (0.5, a mouse's or a light pen's, keeps it), to a quarter
 * pixel. Null where the device read no pressure (a mouse: 0.5 pressed, 0 hovering). */
export function weightOf(samples, width) {
  const ps = samples.map((s) => s[2]).filter((p) => p > 0);
  if (!ps.length || ps.every((p) => p === 0.5)) return null;
  const mean = ps.reduce((a, b) => a + b, 0) / ps.length;
  return Math.min(1000, Math.max(0.25, Math.round(8 * width * mean) / 4));
}

/** The style of `base` (a style name or null) at `width`: an existing one, or a new one. */
function weightStyle(doc, base, width) {
  doc.styles = doc.styles || {};
  const st = (base && doc.styles[base]) || {};
  const name = `${(base || "pen").slice(0, 80)} ${width}px`;
  const want = { ...st, width };
  const same = (o) => o && JSON.stringify(Object.entries(o).sort()) === JSON.stringify(Object.entries(want).sort());
  if (same(doc.styles[name])) return name;
  const fresh = store.freshName(name, "styles");
  doc.styles[fresh] = want;
  return fresh;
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
    this.lastInk = samples;
    let r;
    try {
      r = await post("/api/fit", { points: samples.map(([x, y]) => [x, y]), tolerance: this.tolerance, method });
    } catch (e) {
      this.ink = null;
      if (e instanceof ApiError) say("pen", { level: "warn", text: `The stroke was not kept: ${e.message}` });
      return;
    }
    this.ink = null;
    const path = store.sel.target?.type === "path";
    store.change(path ? "draw the motion path" : "draw a freehand stroke", (doc) => {
      const t = ensureTarget(doc);
      if (path) {
        t.points = r.points;
      } else {
        const before = t.points.filter((p) => p[2] === "start").length;
        t.points.push(...r.points);
        if (r.closed) t.closed = [...(t.closed || []), before];
        const base = t.stroke_styles?.[String(before)] || t.style || null;
        const w = weightOf(samples, doc.styles?.[base]?.width ?? DEFAULT_WIDTH);
        if (w !== null) t.stroke_styles = { ...(t.stroke_styles || {}), [String(before)]: weightStyle(doc, base, w) };
        this.lastWidth = w;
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

// Select and transform: points chosen by a rubber band, a click (Shift adds or removes),
// a double click (the whole stroke) or Ctrl+A (the whole key); moved, rotated, scaled and
// flipped by the box's handles or by keys; copied and pasted within and between keys.
// Every transform is one undoable edit of the key's points.

import { say } from "./messages.js";
import { strokeOf } from "./reader.js";
import { store } from "./store.js";
import { round2 } from "./util.js";

const HANDLE = 7; // screen pixels
const ROTATE_ARM = 26; // the rotation handle, above the box

/** The selected indices of the target's points (sorted, existing). */
export function selected() {
  const pts = store.targetPoints() || [];
  return (store.sel.points || []).filter((i) => i < pts.length);
}

export function setSelection(indices) {
  const list = [...new Set(indices)].sort((a, b) => a - b);
  store.select({ points: list, point: list.length ? list.at(-1) : store.sel.point });
}

export function selectAll() {
  setSelection((store.targetPoints() || []).map((_, i) => i));
}

/** The points of the stroke holding point i. */
export function strokePoints(i) {
  const pts = store.targetPoints() || [];
  const s = strokeOf(pts, i);
  return pts.map((_, k) => k).filter((k) => strokeOf(pts, k) === s);
}

/** The selection's box in scene units: {x0, y0, x1, y1, cx, cy}, or null. */
export function box() {
  const pts = store.targetPoints() || [];
  const sel = selected();
  if (sel.length < 2) return null;
  const xs = sel.map((i) => pts[i][0]);
  const ys = sel.map((i) => pts[i][1]);
  const b = { x0: Math.min(...xs), y0: Math.min(...ys), x1: Math.max(...xs), y1: Math.max(...ys) };
  return { ...b, cx: (b.x0 + b.x1) / 2, cy: (b.y0 + b.y1) / 2 };
}

/** The handles of the box, in screen units: corners (scale) and the rotation handle. */
export function handles(view) {
  const b = box();
  if (!b) return [];
  const [ax, ay] = view.toScreen(b.x0, b.y0);
  const [bx, by] = view.toScreen(b.x1, b.y1);
  return [
    { name: "nw", sx: ax, sy: ay, ox: b.x1, oy: b.y1 },
    { name: "ne", sx: bx, sy: ay, ox: b.x0, oy: b.y1 },
    { name: "sw", sx: ax, sy: by, ox: b.x1, oy: b.y0 },
    { name: "se", sx: bx, sy: by, ox: b.x0, oy: b.y0 },
    { name: "rotate", sx: (ax + bx) / 2, sy: ay - ROTATE_ARM },
  ];
}

export function hitHandle(view, sx, sy) {
  return handles(view).find((h) => Math.abs(h.sx - sx) <= HANDLE && Math.abs(h.sy - sy) <= HANDLE) || null;
}

/** Apply `fn([x, y]) -> [x, y]` to the selected points of `rows` from `orig` (a copy). */
function mapPoints(rows, orig, sel, fn) {
  for (const i of sel) {
    const [x, y] = fn(orig[i][0], orig[i][1]);
    rows[i][0] = round2(x);
    rows[i][1] = round2(y);
  }
}

export const rotation = (cx, cy, deg) => {
  const a = (deg * Math.PI) / 180;
  const c = Math.cos(a);
  const s = Math.sin(a);
  return (x, y) => [cx + (x - cx) * c - (y - cy) * s, cy + (x - cx) * s + (y - cy) * c];
};
export const scaling = (ox, oy, kx, ky) => (x, y) => [ox + (x - ox) * kx, oy + (y - oy) * ky];

/** One undoable transform of the selection (keys and buttons). */
export function transform(label, fnOf) {
  const b = box();
  const sel = selected();
  if (!b) return false;
  store.change(
    label,
    () => {
      const rows = store.targetPoints();
      mapPoints(rows, rows.map((r) => [...r]), sel, fnOf(b));
    },
    { pointsOnly: true },
  );
  return true;
}

export const rotateBy = (deg) => transform(`rotate ${deg}°`, (b) => rotation(b.cx, b.cy, deg));
export const scaleBy = (k) => transform(`scale ×${k}`, (b) => scaling(b.cx, b.cy, k, k));
export const flip = (horizontal) =>
  transform(horizontal ? "flip horizontally" : "flip vertically", (b) => scaling(b.cx, b.cy, horizontal ? -1 : 1, horizontal ? 1 : -1));
export const moveBy = (dx, dy) => transform("move the selection", () => (x, y) => [x + dx, y + dy]);

/** A drag of the selection, a corner handle or the rotation handle: one gesture. */
export class Drag {
  constructor(handle, wx, wy) {
    this.handle = handle; // {name, ox, oy} or {name: "move"}
    this.w0 = [wx, wy];
    this.b = box();
    this.sel = selected();
    this.orig = (store.targetPoints() || []).map((r) => [...r]);
    store.beginGesture(handle.name === "move" ? "move the selection" : handle.name === "rotate" ? "rotate the selection" : "scale the selection");
  }
  move(wx, wy, { uniform = false } = {}) {
    const [x0, y0] = this.w0;
    const h = this.handle;
    let fn;
    if (h.name === "move") fn = (x, y) => [x + wx - x0, y + wy - y0];
    else if (h.name === "rotate") {
      const { cx, cy } = this.b;
      const deg = ((Math.atan2(wy - cy, wx - cx) - Math.atan2(y0 - cy, x0 - cx)) * 180) / Math.PI;
      fn = rotation(cx, cy, deg);
    } else {
      const ratio = (w, o, c) => (Math.abs(c - o) < 1e-9 ? 1 : (w - o) / (c - o));
      let kx = ratio(wx, h.ox, x0);
      let ky = ratio(wy, h.oy, y0);
      if (uniform) kx = ky = Math.max(kx, ky);
      fn = scaling(h.ox, h.oy, kx, ky);
    }
    store.moveGesture(() => mapPoints(store.targetPoints(), this.orig, this.sel, fn));
  }
  end() {
    store.endGesture();
  }
}

// -- copy and paste ------------------------------------------------------------------
let clipboard = null; // {rows, closed (stroke indices within rows), from (drawing name)}

/** Copy the selection (or, with none, the whole key) as whole strokes: each run of
 * selected points of a stroke becomes a stroke of its own (a start, an end). */
export function copy() {
  const t = store.target();
  if (!t || store.sel.target?.type !== "drawing") return false;
  const pts = t.points;
  let sel = selected();
  if (sel.length < 2) sel = pts.map((_, i) => i);
  const closed = new Set(t.closed || []);
  const rows = [];
  const shut = [];
  let strokes = 0;
  for (let k = 0; k < sel.length; ) {
    const s = strokeOf(pts, sel[k]);
    let e = k;
    while (e + 1 < sel.length && sel[e + 1] === sel[e] + 1 && strokeOf(pts, sel[e + 1]) === s) e++;
    if (e > k) {
      const run = sel.slice(k, e + 1).map((i) => [...pts[i]]);
      run.forEach((r, j) => {
        if (j === 0) r[2] = "start";
        else if (j === run.length - 1) r[2] = "end";
        else if (r[2] === "start" || r[2] === "end") r[2] = "smooth";
      });
      const whole = pts.filter((_, i) => strokeOf(pts, i) === s).length === run.length;
      if (whole && closed.has(s)) shut.push(strokes);
      rows.push(...run);
      strokes++;
    }
    k = e + 1;
  }
  if (!rows.length) return false;
  clipboard = { rows, closed: shut, from: store.sel.target.name };
  say("clipboard", { level: "info", text: `Copied ${strokes} stroke${strokes > 1 ? "s" : ""} (${rows.length} points).` });
  return true;
}

/** Paste the copied strokes into the key being edited (offset when it is the same key),
 * selected. */
export function paste() {
  const t = store.target();
  if (!clipboard || !t || store.sel.target?.type !== "drawing") return false;
  const offset = clipboard.from === store.sel.target.name ? 10 : 0;
  let first = 0;
  store.change("paste strokes", () => {
    const before = t.points.filter((r) => r[2] === "start").length;
    first = t.points.length;
    t.points.push(...clipboard.rows.map(([x, y, k]) => [round2(x + offset), round2(y + offset), k]));
    if (clipboard.closed.length) t.closed = [...(t.closed || []), ...clipboard.closed.map((s) => s + before)];
  });
  setSelection(t.points.map((_, i) => i).filter((i) => i >= first));
  return true;
}

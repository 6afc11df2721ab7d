// Painting on a 2D canvas: the paper, the grid, polylines with their styles, and the read
// points marked by kind as in the paper's Figure 10 (start and end: dots, smooth: hollow
// circles, corner: squares). Geometry comes from the server; this only strokes it.

import { decodeF32, decodeLines, decodePoints } from "./util.js";
import { fillWeighted } from "./weight.js";

export const INK = "#1f2328";
export const ACCENT = "#d2553a";
const CODES = ["start", "smooth", "corner", "end"];

export function paper(ctx, w, h, colour) {
  ctx.save();
  ctx.shadowColor = "rgba(40, 30, 20, 0.18)";
  ctx.shadowBlur = 14;
  ctx.shadowOffsetY = 3;
  ctx.fillStyle = colour || "#ffffff";
  ctx.fillRect(0, 0, w, h);
  ctx.restore();
}

export function grid(ctx, w, h, scale, step = 20) {
  ctx.save();
  ctx.lineWidth = 1 / scale;
  for (let k = 0; k <= Math.max(w, h); k += step) {
    const major = k % (step * 5) === 0;
    ctx.strokeStyle = major ? "rgba(60, 90, 140, 0.22)" : "rgba(60, 90, 140, 0.09)";
    ctx.beginPath();
    if (k <= w) {
      ctx.moveTo(k, 0);
      ctx.lineTo(k, h);
    }
    if (k <= h) {
      ctx.moveTo(0, k);
      ctx.lineTo(w, k);
    }
    ctx.stroke();
  }
  ctx.restore();
}

// Each polyline's Path2D, made once: the curves of strokes that did not change are the same
// arrays from one picture to the next (curves.js), so a redraw only strokes them.
const paths = new WeakMap(); // Float32Array -> [open Path2D, closed Path2D]

function pathOf(line, closed) {
  let two = paths.get(line);
  if (!two) paths.set(line, (two = [null, null]));
  const k = closed ? 1 : 0;
  if (!two[k]) {
    const p = new Path2D();
    trace(p, line, closed);
    two[k] = p;
  }
  return two[k];
}

const boxes = new WeakMap(); // Float32Array -> [x0, y0, x1, y1]

/** A polyline's bounding box (world units), computed once. */
export function bboxOf(line) {
  let b = boxes.get(line);
  if (!b) {
    b = [Infinity, Infinity, -Infinity, -Infinity];
    for (let i = 0; i < line.length; i += 2) {
      if (line[i] < b[0]) b[0] = line[i];
      if (line[i] > b[2]) b[2] = line[i];
      if (line[i + 1] < b[1]) b[1] = line[i + 1];
      if (line[i + 1] > b[3]) b[3] = line[i + 1];
    }
    boxes.set(line, b);
  }
  return b;
}

/** Whether box `b` meets `cull` (both [x0, y0, x1, y1]; no cull: everything does). */
export function meets(b, cull, pad = 0) {
  return !cull || (b[0] - pad <= cull[2] && b[2] + pad >= cull[0] && b[1] - pad <= cull[3] && b[3] + pad >= cull[1]);
}

function trace(ctx, line, closed) {
  ctx.moveTo(line[0], line[1]);
  for (let i = 2; i < line.length; i += 2) ctx.lineTo(line[i], line[i + 1]);
  if (closed) ctx.closePath();
}

/** Lines (Float32Array each) in one colour and width (world units); `cull`: only those
 * whose box meets that world rectangle (a redraw of part of the picture). */
export function lines(ctx, list, { color = INK, width = 2, closed = [], fill = null, dash = null, cull = null } = {}) {
  ctx.save();
  ctx.lineJoin = "round";
  ctx.lineCap = "round";
  if (dash) ctx.setLineDash(dash);
  list.forEach((line, s) => {
    if (line.length < 4 || !meets(bboxOf(line), cull, width)) return;
    const shut = closed.includes ? closed.includes(s) || closed[s] === true : false;
    const path = pathOf(line, shut);
    if (fill && shut) {
      ctx.fillStyle = fill;
      ctx.fill(path);
    }
    if (width > 0) {
      ctx.strokeStyle = color;
      ctx.lineWidth = width;
      ctx.stroke(path);
    }
  });
  ctx.restore();
}

/** A frame's layer from the server (styles, fills, opacity), or tinted for an onion skin. */
export function layer(ctx, enc, { tint = null, alpha = 1, minWidth = 0 } = {}) {
  const list = decodeLines(enc);
  ctx.save();
  ctx.globalAlpha = alpha * (enc.opacity ?? 1);
  ctx.lineJoin = "round";
  ctx.lineCap = "round";
  list.forEach((line, s) => {
    if (line.length < 4) return;
    const st = enc.styles[enc.stroke_style[s]];
    const shut = enc.closed[s];
    ctx.beginPath();
    trace(ctx, line, shut);
    if (shut && st.fill && !tint) {
      ctx.fillStyle = st.fill;
      ctx.fill();
    }
    const weights = enc.weights?.[String(s)];
    if (weights) {
      // A line weight along the stroke: the full width at every sample (the server's).
      ctx.fillStyle = tint || st.color;
      fillWeighted(ctx, line, decodeF32(weights));
    } else if (st.width > 0 || tint) {
      ctx.strokeStyle = tint || st.color;
      ctx.lineWidth = Math.max(st.width || 1, minWidth);
      ctx.stroke();
    }
  });
  ctx.restore();
}

/** One point mark at screen position (sx, sy) (the context in screen units). */
export function mark(ctx, sx, sy, kind, { color = INK, r = 4.5, selected = false } = {}) {
  ctx.save();
  if (selected) {
    ctx.beginPath();
    ctx.arc(sx, sy, r + 5, 0, 2 * Math.PI);
    ctx.fillStyle = "rgba(210, 85, 58, 0.25)";
    ctx.fill();
  }
  ctx.lineWidth = 1.6;
  ctx.strokeStyle = color;
  ctx.fillStyle = color;
  ctx.beginPath();
  if (kind === "corner") {
    ctx.rect(sx - r, sy - r, 2 * r, 2 * r);
    ctx.fillStyle = "#fff";
    ctx.fill();
    ctx.stroke();
  } else if (kind === "smooth") {
    ctx.arc(sx, sy, r, 0, 2 * Math.PI);
    ctx.fillStyle = "#fff";
    ctx.fill();
    ctx.stroke();
  } else {
    ctx.arc(sx, sy, r, 0, 2 * Math.PI);
    ctx.fill();
    if (kind === "start") {
      ctx.beginPath();
      ctx.arc(sx, sy, r + 3, 0, 2 * Math.PI);
      ctx.stroke();
    }
  }
  ctx.restore();
}

/** Points of a drawing ([x, y, kind] rows) marked by kind, in screen units; `cull`: only
 * those within that screen rectangle (and a mark's size). */
export function points(ctx, view, rows, { color = INK, selected = -1, highlight = new Map(), cull = null } = {}) {
  rows.forEach(([x, y, kind], i) => {
    const [sx, sy] = view.toScreen(x, y);
    if (cull && !meets([sx, sy, sx, sy], cull, 12)) return;
    const hi = highlight.get(i);
    mark(ctx, sx, sy, kind, { color: hi?.color || color, selected: i === selected });
    if (hi?.label) tag(ctx, sx + 9, sy - 9, hi.label, hi.color);
  });
}

/** The typed points of a frame's layer (from the server), in screen units. */
export function framePoints(ctx, view, enc, { color = "rgba(31,35,40,0.55)" } = {}) {
  const { xy, codes } = decodePoints(enc);
  for (let i = 0; i < codes.length; i++) {
    const [sx, sy] = view.toScreen(xy[2 * i], xy[2 * i + 1]);
    mark(ctx, sx, sy, CODES[+codes[i]], { color, r: 3 });
  }
}

export function tag(ctx, sx, sy, text, color = ACCENT) {
  ctx.save();
  ctx.font = "600 11px system-ui, sans-serif";
  const w = ctx.measureText(text).width + 8;
  ctx.fillStyle = color;
  ctx.beginPath();
  ctx.roundRect(sx, sy - 8, w, 16, 4);
  ctx.fill();
  ctx.fillStyle = "#fff";
  ctx.textBaseline = "middle";
  ctx.fillText(text, sx + 4, sy);
  ctx.restore();
}

/** Spacing ticks: short strokes across the path at each frame's position. */
export function ticks(ctx, view, xy, { color = ACCENT } = {}) {
  const n = xy.length / 2;
  ctx.save();
  ctx.strokeStyle = color;
  ctx.lineWidth = 2;
  for (let i = 0; i < n; i++) {
    const [sx, sy] = view.toScreen(xy[2 * i], xy[2 * i + 1]);
    const a = Math.max(0, i - 1);
    const b = Math.min(n - 1, i + 1);
    let dx = xy[2 * b] - xy[2 * a];
    let dy = xy[2 * b + 1] - xy[2 * a + 1];
    const len = Math.hypot(dx, dy) || 1;
    dx /= len;
    dy /= len;
    const half = i === 0 || i === n - 1 ? 9 : 6;
    ctx.beginPath();
    ctx.moveTo(sx - dy * half, sy + dx * half);
    ctx.lineTo(sx + dy * half, sy - dx * half);
    ctx.stroke();
  }
  ctx.restore();
}

// The drawing area: the key drawing or motion path being edited, with its smoothed curve,
// or the preview of a frame; zoom, pan, the grid and a reference image to trace over.

import { smoothed, smoothedNow } from "./curves.js";
import { Emitter } from "./events.js";
import { onion } from "./onion.js";
import * as paint from "./paint.js";
import { pen } from "./pen.js";
import { fillWeighted, profiled, widthsAlong } from "./weight.js";
import { preview } from "./preview.js";
import * as reader from "./reader.js";
import * as select from "./select.js";
import { store } from "./store.js";
import { $, decodeF32, decodeLines } from "./util.js";
import { View } from "./view.js";

const HIT = 9; // screen pixels
const idOf = new WeakMap(); // object -> a number, for signatures
let lastId = 0;
const SAME = { same: true }; // dirtyPart: nothing changed since the last picture
const ONION_BEFORE = "rgba(200, 70, 60, 0.9)";
const ONION_AFTER = "rgba(40, 130, 90, 0.9)";
/** The [first, last] rows of every whole stroke of `rows`, in order. */
function strokeSpans(rows) {
  const out = [];
  let from = -1;
  for (let i = 0; i < rows.length; i++) {
    if (rows[i][2] === "start") from = i;
    else if (rows[i][2] === "end" && from >= 0) {
      out.push([from, i]);
      from = -1;
    }
  }
  return out;
}

const ONION_FIXED = "rgba(60, 90, 200, 0.9)"; // the fixed onion frames

class Stage {
  constructor() {
    this.view = new View();
    this.showGrid = true;
    this.showPoints = false; // in the preview: the typed points of each frame
    this.onionDrawn = []; // the onion skins of the last picture: [offset, name or frame, alpha]
    this.reference = null; // {image, opacity}
    this.hover = -1;
    this.errorPoint = null; // {target, index} named by the core's last error
    this.pending = false;
    this.drawn = 0;
    this.drawnFresh = -1; // the document version whose edited curves were last drawn
    this.drawnPart = 0; // pictures painted only in part (the changed strokes' rectangle)
    this.last = null; // what the last picture of the editor drew (see dirtyPart)
    this.cull = null; // while painting in part: {screen, world} rectangles
    this.events = new Emitter(); // "drawn" after every picture (see onDrawn)
    this.spaceDown = false; // the space bar is held: a drag pans (see holdPan)
  }

  mount(canvas, tip) {
    this.canvas = canvas;
    this.tip = tip;
    this.ctx = canvas.getContext("2d");
    new ResizeObserver(() => this.resize()).observe(canvas.parentElement);
    this.resize();
    this.bindPointer();
  }

  resize() {
    const box = this.canvas.parentElement.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    this.dpr = dpr;
    this.canvasKept = false; // a resized canvas is blank: paint all of it
    this.canvas.width = Math.max(1, Math.round(box.width * dpr));
    this.canvas.height = Math.max(1, Math.round(box.height * dpr));
    this.canvas.style.width = `${box.width}px`;
    this.canvas.style.height = `${box.height}px`;
    this.view.width = box.width;
    this.view.height = box.height;
    if (!this.view.fitted && store.doc) this.fit();
    this.drawNow();
  }

  fit() {
    const c = store.doc?.canvas || {};
    this.view.fit(c.width || 640, c.height || 480);
    this.invalidate();
  }

  invalidate() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.drawNow();
    });
  }

  /** Paint at once (the preview's latency is measured to the end of this). In the editor,
   * when only some strokes or points of the key changed since the last picture, only the
   * rectangle they cover (before and after) is painted again (see dirtyPart). */
  drawNow() {
    if (!this.ctx || !store.doc) return;
    const c = store.doc.canvas || {};
    const w = c.width || 640;
    const hgt = c.height || 480;
    let part = store.mode === "edit" ? this.dirtyPart() : (this.last = null);
    const same = part === SAME && this.canvasKept; // the picture on the canvas is this one
    if (part === SAME) part = null;
    if (!same) this.paint(part, w, hgt);
    else if (this.targetAnswer?.fresh) this.drawnFresh = store.version;
    this.drawn++;
    if (part || same) this.drawnPart++;
    this.events.emit("drawn");
  }

  /** Call `fn` after every picture painted (the status bar follows what is drawn).
   * @param {() => void} fn */
  onDrawn(fn) {
    this.events.on("drawn", fn);
  }

  /** What the stage shows besides the drawing: the grid, the frames' typed points.
   * @param {{grid?: boolean, points?: boolean}} show */
  setShown({ grid = this.showGrid, points = this.showPoints }) {
    this.showGrid = grid;
    this.showPoints = points;
    this.invalidate();
  }

  /** The space bar went down or up (keys.js): while it is held, a drag pans.
   * @param {boolean} held */
  holdPan(held) {
    this.spaceDown = held;
  }

  /** The point the core's last error names, marked on the canvas (null: none).
   * @param {{target: string, index: number} | null} at */
  markError(at) {
    this.errorPoint = at;
  }

  /** Paint the picture; `part`: only that rectangle of it (see dirtyPart). */
  paint(part, w, hgt) {
    const { ctx, dpr, view } = this;
    const c = store.doc.canvas || {};
    this.cull = part;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    if (part) {
      // Whole device pixels: the edges of the part are painted as a whole picture paints them.
      const [x0, y0] = part.screen.slice(0, 2).map((v) => Math.floor(v * dpr));
      const [x1, y1] = part.screen.slice(2).map((v) => Math.ceil(v * dpr));
      ctx.save();
      ctx.beginPath();
      ctx.rect(x0, y0, x1 - x0, y1 - y0);
      ctx.clip();
      ctx.clearRect(x0, y0, x1 - x0, y1 - y0);
    } else ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    view.apply(ctx, dpr);
    paint.paper(ctx, w, hgt, c.background);
    if (this.reference) this.drawReference(ctx, w, hgt);
    if (this.showGrid) paint.grid(ctx, w, hgt, view.scale);
    if (store.mode === "preview") this.drawPreview(ctx);
    else this.drawEdit(ctx);
    if (part) ctx.restore();
    this.cull = null;
    this.canvasKept = true;
  }

  /** What the picture shows besides the edited key's curves and points: when it is the
   * same as last time, only the key's changed strokes and points need painting again. */
  signature(t, obj) {
    const ids = (list) => list.map((x) => (x ? idOf.get(x) || (idOf.set(x, ++lastId), lastId) : 0));
    const onionAnswers = onion.on ? this.neighbours().map(([, name]) => smoothedNow(name)) : [];
    const sig = JSON.stringify([
      this.canvas.width, this.canvas.height, this.dpr, this.view.scale, this.view.ox, this.view.oy,
      t.name, store.sel.layer, store.sel.shot, store.sel.point, store.sel.points, this.hover, this.band,
      !!pen.ink, this.showGrid, ids([this.reference?.image]), this.reference?.opacity,
      onion.on, onion.range, onion.opacity, ids(onionAnswers), store.doc.styles, store.doc.canvas,
      onion.on ? this.fixedSkins(null).map(([f, enc]) => [f, ids([enc])]) : null,
      obj.style, obj.stroke_styles, obj.closed, [...this.highlights()], store.pick, this.errorPoint,
      store.sel.points?.length ? select.handles(this.view) : null,
    ]);
    return sig;
  }

  /** The part of the editor's picture to paint again, {screen, world} rectangles, or null
   * for all of it: what the key's strokes whose curves changed covered, before and after,
   * and the points that moved, their marks included. */
  dirtyPart() {
    const t = store.sel.target;
    const obj = store.target();
    if (!t || t.type !== "drawing" || !obj) return (this.last = null);
    const a = this.curvesOf(t.name, obj, store.targetMethod());
    this.targetAnswer = a;
    const lines = a?.lines ? decodeLines(a.lines) : [];
    const rows = obj.points;
    const xy = new Float64Array(2 * rows.length);
    let heaviest = 1; // the largest line weight factor (the ink's reach)
    for (let i = 0; i < rows.length; i++) {
      xy[2 * i] = rows[i][0];
      xy[2 * i + 1] = rows[i][1];
      if (rows[i].length > 3) heaviest = Math.max(heaviest, rows[i][3]);
    }
    const sig = this.signature(t, obj);
    const last = this.last;
    this.last = { sig, lines, xy };
    if (!last || last.sig !== sig || last.lines.length !== lines.length || last.xy.length !== xy.length) return null;
    const v = this.view;
    let box = null;
    const grow = (x0, y0, x1, y1) => {
      box = box ? [Math.min(box[0], x0), Math.min(box[1], y0), Math.max(box[2], x1), Math.max(box[3], y1)] : [x0, y0, x1, y1];
    };
    let widest = 0;
    lines.forEach((line, s) => {
      if (line === last.lines[s]) return;
      widest = Math.max(widest, this.styleOf(obj, s).width * heaviest);
      for (const b of [paint.bboxOf(line), paint.bboxOf(last.lines[s])]) {
        const [x0, y0] = v.toScreen(b[0], b[1]);
        const [x1, y1] = v.toScreen(b[2], b[3]);
        grow(x0, y0, x1, y1);
      }
    });
    if (box) {
      const pad = (widest * v.scale) / 2 + 2;
      box = [box[0] - pad, box[1] - pad, box[2] + pad, box[3] + pad];
    }
    const marked = this.highlights();
    for (let i = 0; i < rows.length; i++) {
      if (xy[2 * i] === last.xy[2 * i] && xy[2 * i + 1] === last.xy[2 * i + 1]) continue;
      if (marked.has(i)) return null; // its label reaches beyond the mark
      for (const k of [xy, last.xy]) {
        const [sx, sy] = v.toScreen(k[2 * i], k[2 * i + 1]);
        grow(sx - 16, sy - 16, sx + 16, sy + 16);
      }
    }
    if (!box) return SAME;
    if ((box[2] - box[0]) * (box[3] - box[1]) > 0.4 * v.width * v.height) return null;
    const [wx0, wy0] = v.toWorld(box[0], box[1]);
    const [wx1, wy1] = v.toWorld(box[2], box[3]);
    return { screen: box, world: [wx0, wy0, wx1, wy1] };
  }

  drawReference(ctx, w, hgt) {
    const { image, opacity } = this.reference;
    const k = Math.min(w / image.width, hgt / image.height);
    ctx.save();
    ctx.globalAlpha = opacity;
    ctx.drawImage(image, (w - image.width * k) / 2, (hgt - image.height * k) / 2, image.width * k, image.height * k);
    ctx.restore();
  }

  // -- editing ---------------------------------------------------------------------
  styleOf(drawing, s) {
    const doc = store.doc;
    const name = drawing.stroke_styles?.[String(s)] || drawing.style;
    const st = (name && doc.styles?.[name]) || {};
    return { color: st.color || paint.INK, width: st.width ?? 2, fill: st.fill || null, taper_start: st.taper_start || 0, taper_end: st.taper_end || 0 };
  }

  /** Ask for the edited drawing's curves at once: an edit's request for them goes before
   * the preview's (a whole scene to compile), which would otherwise delay them. */
  requestCurves() {
    const obj = store.target();
    if (obj && store.mode === "edit") this.curvesOf(store.sel.target.name, obj, store.targetMethod());
  }

  curvesOf(name, obj, method) {
    return smoothed(name, obj, method, () => this.invalidate());
  }

  /** The keys before and after the target in the selected shot, within the onion skin's
   * range: [offset, name, colour], nearest first. */
  neighbours() {
    const shot = store.shot;
    const t = store.sel.target;
    if (!shot || !t || t.type !== "drawing" || !shot.keys) return [];
    const k = shot.keys.indexOf(t.name);
    if (k < 0) return [];
    return onion
      .offsets()
      .map((d) => [d, shot.keys[k + d], d < 0 ? ONION_BEFORE : ONION_AFTER])
      .filter(([, n]) => n && n !== t.name && store.doc.drawings[n]);
  }

  /** The fixed onion frames to show besides frame `now` (null: none is on screen): [frame,
   * its encoded frame] for those fetched, not `now` itself. */
  fixedSkins(now) {
    return onion
      .fixed(store.path)
      .filter((f) => f !== now && f < (preview.count || Infinity))
      .map((f) => [f, preview.frameOrBefore(f)])
      .filter(([, enc]) => enc);
  }

  /** The fixed onion frames, under everything else (the key's strokes, the range's skins). */
  drawFixed(ctx, now) {
    for (const [f, enc] of this.fixedSkins(now)) {
      for (const layer of enc.layers) paint.layer(ctx, layer, { tint: ONION_FIXED, alpha: onion.opacity });
      this.onionDrawn.push(["fixed", f, onion.opacity]);
    }
  }

  drawEdit(ctx) {
    const doc = store.doc;
    const t = store.sel.target;
    const obj = store.target();
    const method = store.targetMethod();
    const shot = store.shot;
    if (t && t.type === "path" && shot) {
      for (const name of [shot.keys?.[0], shot.keys?.at(-1), shot.drawing].filter(Boolean)) {
        const d = doc.drawings[name];
        const a = d && this.curvesOf(name, d, method);
        if (a) paint.lines(ctx, decodeLines(a.lines), { color: "rgba(31,35,40,0.22)", width: 1.5 / this.view.scale + 1, closed: a.closed });
      }
    }
    this.onionDrawn = [];
    if (onion.on) {
      this.drawFixed(ctx, null);
      for (const [d, name, colour] of this.neighbours().reverse()) {
        const a = this.curvesOf(name, doc.drawings[name], method);
        if (!a?.lines) continue;
        // (Dashed keys are thinner than a frame's ink: twice the frames' opacity, at most 1.)
        const alpha = Math.min(1, 2 * onion.alpha(d));
        ctx.save();
        ctx.globalAlpha = alpha;
        paint.lines(ctx, decodeLines(a.lines), { color: colour, width: 1.5, closed: a.closed, dash: [6, 4], cull: this.cull?.world });
        ctx.restore();
        this.onionDrawn.push([d, name, alpha]);
      }
    }
    if (obj) {
      const a = this.curvesOf(t.name, obj, method);
      this.targetAnswer = a;
      if (a?.fresh) this.drawnFresh = store.version;
      if (a && a.lines) {
        const list = decodeLines(a.lines);
        if (t.type === "path") {
          paint.lines(ctx, list, { color: paint.ACCENT, width: 2 / this.view.scale + 1 });
        } else {
          const shut = new Set(a.closed);
          const rows = obj.points;
          const spans = strokeSpans(rows);
          list.forEach((line, s) => {
            const st = this.styleOf(obj, s);
            const span = spans.length === list.length ? spans[s] : null;
            if (span && profiled(rows, span[0], span[1], st) && line.length >= 4) {
              // A line weight along the stroke: its fill, then its outline.
              const { taper_start, taper_end, ...plain } = st;
              if (st.fill && shut.has(s)) paint.lines(ctx, [line], { ...plain, width: 0, closed: [0], cull: this.cull?.world });
              if (!paint.meets(paint.bboxOf(line), this.cull?.world, 4 * st.width)) return;
              ctx.save();
              ctx.fillStyle = st.color;
              fillWeighted(ctx, line, widthsAlong(line, rows, span[0], span[1], shut.has(s), st));
              ctx.restore();
              return;
            }
            paint.lines(ctx, [line], { ...st, closed: shut.has(s) ? [0] : [], cull: this.cull?.world });
          });
        }
      }
    }
    // Screen units from here: marks keep their size whatever the zoom.
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    if (t && t.type === "path") {
      for (const tk of preview.ticks) if (tk.path === t.name) paint.ticks(ctx, this.view, decodeF32(tk.xy));
    }
    if (obj) {
      paint.points(ctx, this.view, obj.points, {
        selected: store.sel.point,
        highlight: this.highlights(),
        cull: this.cull?.screen,
      });
    }
    if (pen.ink) this.drawInk(ctx, pen.ink);
    if (obj && (store.sel.points?.length || this.band)) this.drawSelection(ctx);
  }

  /** The select tool's press: a handle, a point (Shift: add or remove it), or a band. */
  selectDown(e, sx, sy) {
    const world = this.view.toWorld(sx, sy);
    const handle = select.hitHandle(this.view, sx, sy);
    if (handle) return { mode: "xform", xform: new select.Drag(handle, ...world) };
    const hit = this.hitTest(sx, sy);
    if (hit < 0) return { mode: "band", sx, sy, add: e.shiftKey, band: null };
    const sel = select.selected();
    if (e.shiftKey) {
      select.setSelection(sel.includes(hit) ? sel.filter((i) => i !== hit) : [...sel, hit]);
      return null;
    }
    if (!sel.includes(hit)) select.setSelection([hit]);
    return { mode: "xform", xform: new select.Drag({ name: "move" }, ...world) };
  }

  selectBand([ax, ay, bx, by], add) {
    const [x0, x1] = [Math.min(ax, bx), Math.max(ax, bx)];
    const [y0, y1] = [Math.min(ay, by), Math.max(ay, by)];
    const inside = [];
    (store.targetPoints() || []).forEach(([x, y], i) => {
      const [px, py] = this.view.toScreen(x, y);
      if (px >= x0 && px <= x1 && py >= y0 && py <= y1) inside.push(i);
    });
    select.setSelection(add ? [...select.selected(), ...inside] : inside);
  }

  /** The selection: rings round its points, its box with handles, the band being drawn. */
  drawSelection(ctx) {
    const pts = store.targetPoints() || [];
    ctx.save();
    ctx.strokeStyle = paint.ACCENT;
    ctx.lineWidth = 1.5;
    for (const i of select.selected()) {
      const [sx, sy] = this.view.toScreen(pts[i][0], pts[i][1]);
      ctx.beginPath();
      ctx.arc(sx, sy, 8, 0, 2 * Math.PI);
      ctx.stroke();
    }
    const hs = select.handles(this.view);
    if (hs.length) {
      const [nw, , , se, rot] = hs;
      ctx.setLineDash([4, 3]);
      ctx.strokeRect(nw.sx, nw.sy, se.sx - nw.sx, se.sy - nw.sy);
      ctx.setLineDash([]);
      ctx.beginPath();
      ctx.moveTo(rot.sx, nw.sy);
      ctx.lineTo(rot.sx, rot.sy);
      ctx.stroke();
      ctx.fillStyle = "#fff";
      for (const h of hs) {
        ctx.beginPath();
        if (h.name === "rotate") ctx.arc(h.sx, h.sy, 5, 0, 2 * Math.PI);
        else ctx.rect(h.sx - 4, h.sy - 4, 8, 8);
        ctx.fill();
        ctx.stroke();
      }
    }
    if (this.band) {
      const [ax, ay, bx, by] = this.band;
      ctx.fillStyle = "rgba(47, 111, 179, 0.08)";
      ctx.fillRect(ax, ay, bx - ax, by - ay);
      ctx.strokeRect(ax, ay, bx - ax, by - ay);
    }
    ctx.restore();
  }

  /** The stroke being drawn, as the pen laid it (wider where it pressed harder). */
  drawInk(ctx, ink) {
    ctx.save();
    ctx.strokeStyle = paint.INK;
    ctx.lineCap = "round";
    for (let i = 1; i < ink.length; i++) {
      const [ax, ay] = this.view.toScreen(ink[i - 1][0], ink[i - 1][1]);
      const [bx, by] = this.view.toScreen(ink[i][0], ink[i][1]);
      ctx.lineWidth = 1 + 3 * (ink[i][2] || 0.5);
      ctx.beginPath();
      ctx.moveTo(ax, ay);
      ctx.lineTo(bx, by);
      ctx.stroke();
    }
    ctx.restore();
  }

  /** Representative points of the selected shot's parts, the picked point, an error's point. */
  highlights() {
    const out = new Map();
    const shot = store.shot;
    const t = store.sel.target;
    if (shot && t && t.type === "drawing" && (shot.keys?.includes(t.name) || shot.drawing === t.name)) {
      (shot.parts || []).forEach((p, k) => {
        const tip = typeof p.tip === "number" ? p.tip : p.first;
        const base = typeof p.base === "number" ? p.base : p.last;
        const label = shot.parts.length > 1 ? String(k + 1) : "";
        if (typeof tip === "number") out.set(tip, { color: "#2f6fb3", label: `tip${label}` });
        if (typeof base === "number") out.set(base, { color: "#7a4bb0", label: `base${label}` });
      });
    }
    if (store.pick?.first !== undefined) out.set(store.pick.first, { color: paint.ACCENT, label: "first" });
    const e = this.errorPoint;
    if (e && t && e.target === t.name) out.set(e.index, { color: "#c0262d", label: `point ${e.index}?` });
    return out;
  }

  // -- preview ---------------------------------------------------------------------
  drawPreview(ctx) {
    const f = store.frame;
    const frame = preview.frame(f);
    this.onionDrawn = [];
    if (onion.on) {
      this.drawFixed(ctx, f);
      for (const d of onion.offsets().reverse()) {
        const other = preview.frameOrBefore(f + d);
        if (!other) continue;
        const alpha = onion.alpha(d);
        for (const enc of other.layers) paint.layer(ctx, enc, { tint: d < 0 ? ONION_BEFORE : ONION_AFTER, alpha });
        this.onionDrawn.push([d, f + d, alpha]);
      }
    }
    if (frame) for (const enc of frame.layers) paint.layer(ctx, enc);
    ctx.setTransform(this.dpr, 0, 0, this.dpr, 0, 0);
    if (frame && this.showPoints) for (const enc of frame.layers) paint.framePoints(ctx, this.view, enc);
    if (!frame) {
      ctx.fillStyle = "rgba(31,35,40,0.5)";
      ctx.font = "14px system-ui, sans-serif";
      ctx.fillText(preview.error ? "No preview: see the message above" : "Computing…", 16, 26);
    }
  }

  // -- pointer and pen -------------------------------------------------------------
  hitTest(sx, sy) {
    const pts = store.targetPoints();
    if (!pts || store.mode !== "edit") return -1;
    let best = -1;
    let bestD = HIT;
    pts.forEach(([x, y], i) => {
      const [px, py] = this.view.toScreen(x, y);
      const d = Math.hypot(px - sx, py - sy);
      if (d <= bestD) {
        best = i;
        bestD = d;
      }
    });
    return best;
  }

  local(e) {
    const r = this.canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  }

  bindPointer() {
    const cv = this.canvas;
    let drag = null;
    cv.addEventListener("pointerdown", (e) => {
      cv.focus();
      const [sx, sy] = this.local(e);
      const panning = e.button === 1 || (e.button === 0 && (this.spaceDown || e.altKey));
      if (e.button !== 0 && !panning) return;
      cv.setPointerCapture(e.pointerId);
      if (!panning && store.tool === "pen" && store.mode === "edit" && !store.pick) {
        const [x, y] = this.view.toWorld(sx, sy);
        pen.begin(x, y, e.pressure);
        drag = { mode: "pen" };
        return;
      }
      if (!panning && store.tool === "select" && store.mode === "edit" && !store.pick) {
        drag = this.selectDown(e, sx, sy);
        return;
      }
      const hit = panning ? -1 : this.hitTest(sx, sy);
      if (hit >= 0 && store.pick) {
        reader.pickPoint(hit);
        drag = null;
        return;
      }
      if (hit >= 0) {
        reader.beginMove(hit);
        drag = { mode: "point", index: hit, sx, sy };
      } else {
        drag = { mode: panning ? "pan" : "maybe-add", sx, sy, lx: sx, ly: sy };
      }
    });
    cv.addEventListener("pointermove", (e) => {
      const [sx, sy] = this.local(e);
      if (!drag) {
        this.setHover(this.hitTest(sx, sy), sx, sy);
        return;
      }
      if (drag.mode === "xform") {
        drag.xform.move(...this.view.toWorld(sx, sy), { uniform: e.shiftKey });
      } else if (drag.mode === "band") {
        drag.band = [drag.sx, drag.sy, sx, sy];
        this.band = drag.band;
        this.invalidate();
      } else if (drag.mode === "pen") {
        // Every sample the device gave since the last event, not only the last one.
        const r = this.canvas.getBoundingClientRect();
        for (const c of e.getCoalescedEvents?.() || [e]) {
          const [x, y] = this.view.toWorld(c.clientX - r.left, c.clientY - r.top);
          pen.add(x, y, c.pressure);
        }
        this.invalidate();
      } else if (drag.mode === "point") {
        const [x, y] = this.view.toWorld(sx, sy);
        reader.moveTo(drag.index, x, y);
        this.setHover(drag.index, sx, sy);
      } else {
        if (drag.mode === "maybe-add" && Math.hypot(sx - drag.sx, sy - drag.sy) > 4) drag.mode = "pan";
        if (drag.mode === "pan") {
          this.view.pan(sx - drag.lx, sy - drag.ly);
          this.invalidate();
        }
        drag.lx = sx;
        drag.ly = sy;
      }
    });
    const finish = (e) => {
      if (!drag) return;
      const d = drag;
      drag = null;
      if (d.mode === "xform") d.xform.end();
      else if (d.mode === "band") {
        this.band = null;
        if (d.band) this.selectBand(d.band, d.add);
        else if (!d.add) select.setSelection([]);
        this.invalidate();
      } else if (d.mode === "pen") {
        if (e.type === "pointerup") pen.finish().then(() => this.invalidate());
        else pen.cancel();
        this.invalidate();
      } else if (d.mode === "point") reader.endMove();
      else if (d.mode === "maybe-add" && e.type === "pointerup" && store.mode === "edit" && !store.pick) {
        const [x, y] = this.view.toWorld(d.sx, d.sy);
        reader.addPoint(x, y);
      }
    };
    cv.addEventListener("pointerup", finish);
    cv.addEventListener("pointercancel", finish);
    cv.addEventListener("pointerleave", () => this.setHover(-1));
    cv.addEventListener("dblclick", (e) => {
      if (store.tool !== "select" || store.mode !== "edit") return;
      const hit = this.hitTest(...this.local(e));
      if (hit >= 0) select.setSelection(select.strokePoints(hit)); // the whole stroke
    });
    cv.addEventListener(
      "wheel",
      (e) => {
        e.preventDefault();
        const [sx, sy] = this.local(e);
        this.view.zoomAt(Math.exp(-e.deltaY * 0.0015), sx, sy);
        this.invalidate();
      },
      { passive: false },
    );
  }

  setHover(i, sx, sy) {
    if (i !== this.hover) {
      this.hover = i;
      this.invalidate();
    }
    const pts = store.targetPoints();
    if (i < 0 || !pts || !pts[i]) {
      this.tip.hidden = true;
      return;
    }
    this.tip.hidden = false;
    this.tip.textContent = `point ${i} · ${pts[i][2]}`;
    this.tip.style.left = `${sx + 14}px`;
    this.tip.style.top = `${sy - 30}px`;
  }

  zoomBy(factor) {
    this.view.zoomAt(factor, this.view.width / 2, this.view.height / 2);
    this.invalidate();
  }
}

export const stage = new Stage();

export function loadReference(file) {
  const img = new Image();
  img.onload = () => {
    stage.reference = { image: img, opacity: Number($("#ref-opacity")?.value || 0.5) };
    stage.invalidate();
  };
  img.src = URL.createObjectURL(file);
}

// The exposure sheet (X-sheet): a row per frame, a column per layer, each cell saying what
// that layer exposes there: a key (its name), an inbetween (its number between two keys),
// a held drawing (a line down the column), a carried drawing or a figure's frame. Timing is
// edited in it: drag a key's cell up or down to retime the key (the transitions on either
// side change, so the keys after it stay where they are; the last key makes the shot longer
// or shorter), drag a hold's cell to make the hold longer or shorter. Edits go through the
// store (undoable); what the frames are is the scene's `frames` fields, nothing else.

import { preview } from "./preview.js";
import { store } from "./store.js";
import { timeline } from "./timeline.js";
import { $, h, setChildren } from "./util.js";

export const MAX_ROWS = 2000; // longer scenes show their first frames
const MIN_TRANSITION = 2; // frames of a transition, both keys included (the model's bound)

/** The transitions' frames of a type1 shot, as a list (an int means the same for each). */
export function transitions(shot) {
  const n = Math.max(0, (shot.keys?.length || 0) - 1);
  return Array.isArray(shot.frames) ? [...shot.frames] : Array(n).fill(shot.frames);
}

/** Frames a shot lasts, as the core counts them (chained keys share their frame). */
export function duration(shot) {
  if (shot.kind === "type1") return transitions(shot).reduce((a, f) => a + f - 1, 0) + 1;
  return Number(shot.frames) || 0;
}

/** What a shot exposes at its local frame j: {label, kind, title, key?}. */
function cell(shot, j) {
  if (shot.kind === "hold") return j === 0 ? { label: shot.drawing, kind: "key", title: `${shot.drawing}, held ${shot.frames} frames` } : { label: "", kind: "hold", title: `${shot.drawing} (held)` };
  if (shot.kind === "type1") {
    let o = 0;
    const fs = transitions(shot);
    for (let t = 0; t < fs.length; t++) {
      if (j === o) return { label: shot.keys[t], kind: "key", key: t, title: `key ${shot.keys[t]}` };
      if (j < o + fs[t] - 1) {
        const k = j - o;
        return { label: String(k), kind: "inbetween", title: `inbetween ${k} of ${fs[t] - 2}, ${shot.keys[t]} → ${shot.keys[t + 1]}` };
      }
      o += fs[t] - 1;
    }
    return { label: shot.keys.at(-1), kind: "key", key: fs.length, title: `key ${shot.keys.at(-1)}` };
  }
  if (shot.kind === "type2") return j === 0 ? { label: shot.drawing, kind: "key", title: `${shot.drawing}, carried along its paths` } : { label: `↝${j}`, kind: "inbetween", title: `${shot.drawing} carried, frame ${j}` };
  const what = shot.kind === "turn" ? `turn ${shot.features}` : `figure ${typeof shot.figure === "string" ? shot.figure : ""}`.trim();
  return j === 0 ? { label: what, kind: "key", title: what } : { label: String(j), kind: "inbetween", title: `${what}, frame ${j}` };
}

/** The sheet of a document: for each layer, a cell per frame of the scene (null: nothing
 * shown). `starts`: each layer's first frame (the server's, from the preview). */
export function exposure(doc, starts, count) {
  return (doc.layers || []).map((layer, li) => {
    const start = starts[li] ?? 0;
    const shots = layer.shots || [];
    const ends = [];
    let t = 0;
    for (const s of shots) ends.push((t += duration(s)));
    const cells = [];
    for (let g = 0; g < count; g++) {
      const u = Math.floor(g - start);
      if (u < 0) {
        cells.push(null);
        continue;
      }
      let k = ends.findIndex((e) => u < e);
      if (k < 0) {
        if (layer.after === "hide" || !shots.length) cells.push(null);
        else cells.push({ label: "", kind: "hold", title: "the last frame, held", shot: shots.length - 1, after: true });
        continue;
      }
      const j = u - (k ? ends[k - 1] : 0);
      cells.push({ ...cell(shots[k], j), shot: k, local: j });
    }
    return { name: layer.name, cells };
  });
}

/** The document's shot retimed: the cell (`shot`, local frame `local`) dragged by `by`
 * frames. Returns a function for store.change, or null when it changes nothing. */
export function retime(shot, c, by) {
  if (!by) return null;
  if (shot.kind === "hold") {
    const frames = Math.max(1, shot.frames + by);
    return frames === shot.frames ? null : () => (shot.frames = frames);
  }
  if (shot.kind !== "type1" || c.key === undefined || c.key === 0) return null;
  const fs = transitions(shot);
  const t = c.key; // the key between transitions t - 1 and t
  let d = Math.max(by, MIN_TRANSITION - fs[t - 1]);
  if (t < fs.length) d = Math.min(d, fs[t] - MIN_TRANSITION);
  if (!d) return null;
  fs[t - 1] += d;
  if (t < fs.length) fs[t] -= d;
  return () => (shot.frames = fs.every((f) => f === fs[0]) ? fs[0] : fs);
}

class XSheet {
  constructor() {
    this.drag = null;
    this.moves = 0; // retimes made by dragging (read by the tests)
  }

  mount() {
    this.body = $("#xsheet");
    if (!this.body) return;
    preview.onChange((what) => what !== "more" && this.render());
    store.on("doc", (d) => !d?.live && !d?.pointsOnly && this.render());
    store.on("frame", () => this.showNow());
    this.body.addEventListener("pointerdown", (e) => this.down(e));
    this.body.addEventListener("pointermove", (e) => this.move(e));
    this.body.addEventListener("pointerup", () => this.up());
    this.body.addEventListener("pointercancel", () => this.cancel());
  }

  render() {
    const doc = store.doc;
    const sum = preview.summary;
    if (!doc || !sum) return;
    const count = Math.min(sum.frame_count, MAX_ROWS);
    const starts = (sum.layers || []).map((l) => l.start);
    const sheet = exposure(doc, starts, count);
    this.sheet = sheet;
    const key = JSON.stringify([sheet, count, sum.frame_count, sum.keys]);
    if (key === this.shown) return this.showNow();
    this.shown = key;
    const keys = new Set(sum.keys);
    const head = h("tr", {}, h("th", {}, "frame"), ...sheet.map((l) => h("th", { title: l.name }, l.name)));
    const rows = [];
    for (let g = 0; g < count; g++) {
      const tds = sheet.map((l, li) => {
        const c = l.cells[g];
        if (!c) return h("td", { class: "empty" });
        const kind = doc.layers[li].shots[c.shot]?.kind;
        const movable = (kind === "hold" && !c.after) || (kind === "type1" && c.key > 0);
        return h("td", { class: `${c.kind}${movable ? " movable" : ""}`, title: c.title, dataset: { layer: li, shot: c.shot, local: c.local ?? "" } }, c.label);
      });
      rows.push(h("tr", { class: keys.has(g) ? "key-row" : "", dataset: { frame: g } }, h("th", {}, String(g + 1)), ...tds));
    }
    const more = sum.frame_count > count ? h("p", { class: "hint" }, `the first ${count} of ${sum.frame_count} frames`) : null;
    setChildren(this.body, key, h("table", { class: "xsheet" }, h("thead", {}, head), h("tbody", {}, ...rows)), more);
    this.showNow();
  }

  showNow() {
    if (!this.body) return;
    this.body.querySelector("tr.now")?.classList.remove("now");
    const row = this.body.querySelector(`tbody tr[data-frame="${store.frame}"]`);
    row?.classList.add("now");
  }

  rowAt(e) {
    const el = document.elementFromPoint(e.clientX, e.clientY)?.closest("tr[data-frame]");
    return el instanceof HTMLElement ? Number(el.dataset.frame) : null;
  }

  down(e) {
    const td = e.target.closest("td[data-layer]");
    const tr = e.target.closest("tr[data-frame]");
    if (!tr) return;
    const frame = Number(tr.dataset.frame);
    if (!td || !td.classList.contains("movable")) {
      timeline.go(frame);
      return;
    }
    const li = Number(td.dataset.layer);
    this.drag = { layer: li, frame, to: frame, cell: this.sheet[li].cells[frame] };
    this.body.setPointerCapture(e.pointerId);
    td.classList.add("dragged");
  }

  move(e) {
    if (!this.drag) return;
    const to = this.rowAt(e);
    if (to === null || to === this.drag.to) return;
    this.drag.to = to;
    this.body.querySelector("tr.drop")?.classList.remove("drop");
    this.body.querySelector(`tbody tr[data-frame="${to}"]`)?.classList.add("drop");
  }

  cancel() {
    this.drag = null;
    this.body.querySelector("tr.drop")?.classList.remove("drop");
    this.body.querySelector("td.dragged")?.classList.remove("dragged");
  }

  up() {
    const d = this.drag;
    this.cancel();
    if (!d) return;
    if (d.to === d.frame) return timeline.go(d.frame);
    const shot = store.doc.layers[d.layer].shots[d.cell.shot];
    const fn = retime(shot, d.cell, d.to - d.frame);
    if (!fn) return;
    const what = shot.kind === "hold" ? `hold ${shot.drawing}` : `key ${d.cell.label}`;
    store.change(`retime ${what}`, fn);
    this.moves++;
  }
}

export const xsheet = new XSheet();

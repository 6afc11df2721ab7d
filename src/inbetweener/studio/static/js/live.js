// The live panel: one slider per potentiometer of an analog figure (or yaw, pitch, roll of
// a turning head) redrawing it on a CRT-style screen while dragging, as the ALS-2000 did,
// and keyframing a slider's value at the current frame into the shot's tracks.
//
// When the pointer comes over a slider (or it gets the focus, or a drag begins) the page asks
// the server for the slider's sweep: the figure at every position of the slider, drawn by the
// core. While dragging, every display frame draws the position the slider is at from that
// table: no round trip. Until the table has that position (it is on its way; a head's is
// made in the background, position by position) the live socket is asked for it, and the
// frame draws its answer, or else the nearest position the table has.

import { ApiError, Latest, post, socket, unpack } from "./api.js";
import { preview } from "./preview.js";
import { store } from "./store.js";
import { $, decodeLines, h } from "./util.js";

const GLOW = "rgba(60, 255, 130, 0.28)";
const SWEEP_STEPS = 200; // a slider's positions (the server's sweep.SWEEP_STEPS)
/** @type {[number, number, string][]} */
const BEAM = [
  [-0.8, -0.8, GLOW],
  [0.8, 0.8, GLOW],
  [0, 0, "#b4ffd0"],
];

/** A slider's sweep: the figure at positions k = 0 … steps (value low + k·(high − low)/steps),
 * each {k, value, lines, closed}, as the server sends them (a few at a time for a head). */
class Sweep {
  constructor(key, head) {
    this.key = key;
    this.id = head.id;
    this.pot = head.pot;
    this.low = head.low;
    this.high = head.high;
    this.steps = head.steps;
    this.rows = new Array(head.steps + 1);
    this.count = 0;
    this.positions = head.positions;
    this.shared = [];
    this.next = 0;
    this.done = false;
  }

  merge(head, floats) {
    let at = 0;
    const take = (n) => floats.subarray(2 * at, 2 * (at += n));
    if (head.shared) this.shared = head.shared.counts.map((c) => (c === null ? null : take(c)));
    for (const r of head.rows) {
      const lines = r.counts.map((c, s) => (c === null ? this.shared[s] : take(c)));
      if (!this.rows[r.k]) this.count++;
      this.rows[r.k] = { k: r.k, pot: this.pot, value: this.value(r.k), lines, closed: r.closed, error: r.error };
    }
    this.next = head.next;
    this.done = head.done;
    this.error = head.error || null;
  }

  value(k) {
    return this.low + (k * (this.high - this.low)) / this.steps;
  }

  /** The row of the slider's value v, if v is one of the positions and the row is here. */
  exact(v) {
    const k = Math.round(((v - this.low) / (this.high - this.low)) * this.steps);
    if (!(k >= 0 && k <= this.steps) || Math.abs(this.value(k) - v) > 1e-6 * (this.high - this.low)) return undefined;
    return this.rows[k];
  }

  /** The row nearest to v among those here. */
  nearest(v) {
    const k0 = Math.max(0, Math.min(this.steps, Math.round(((v - this.low) / (this.high - this.low)) * this.steps)));
    for (let d = 0; d <= this.steps; d++) {
      if (this.rows[k0 - d]) return this.rows[k0 - d];
      if (this.rows[k0 + d]) return this.rows[k0 + d];
    }
    return undefined;
  }
}

class Live {
  constructor() {
    this.socket = socket;
    this.values = {};
    this.pots = [];
    this.kind = null;
    this.inFlight = 0;
    this.seq = 0;
    this.freshSeq = 0;
    this.sentKey = null;
    this.wantKey = null;
    this.fresh = null; // the newest live answer: {lines, closed, values, key}
    this.last = null; // what the screen shows
    this.shown = null; // {values, how}: what was drawn last, and from where
    this.sweeps = new Map(); // pot -> Sweep (for the sliders and the scene as they were)
    this.loading = new Map(); // pot -> the key of the sweep on its way
    this.redraws = 0;
    this.dragging = false;
    this.dragPot = null;
    this.dragStart = 0;
    this.dragRedraws = 0;
    this.trace = null; // while dragging: [time, slider value, drawn value, how] per frame
    this.rate = 0;
    this.loop = null;
    this.built = false;
    this.potsLane = new Latest((body) => post("/api/pots", body));
  }

  mount() {
    this.box = $("#live-panel");
    store.on("sel", () => this.refresh());
    store.on("doc", (d) => !d?.live && !d?.pointsOnly && this.refresh());
    store.on("frame", () => this.fromTracks());
    window.addEventListener("pointerup", () => this.endDrag());
  }

  /** Which shot, and where the current frame falls in it. */
  local() {
    const span = preview.summary?.layers?.[store.sel.layer];
    if (!span) return 0;
    const start = span.start + (span.offsets[store.sel.shot] || 0);
    return Math.max(0, Math.round(store.frame - start));
  }

  async refresh() {
    const shot = store.shot;
    const kind = shot && (shot.kind === "analog" || shot.kind === "turn") ? shot.kind : null;
    this.box.hidden = !kind;
    if (!kind) {
      this.kind = null;
      return;
    }
    const key = JSON.stringify([store.sel.layer, store.sel.shot, kind, shot.figure, shot.place, shot.features]);
    if (key !== this.shotKey) {
      this.shotKey = key;
      this.kind = kind;
      this.built = false;
      this.sweeps.clear();
    }
    this.fromTracks();
  }

  /** The sliders show the shot's tracks at the current frame, read by the core. */
  async fromTracks() {
    const shot = store.shot;
    if (!this.kind || !shot || this.dragging) return;
    const ask = { doc: store.doc, layer: store.sel.layer, shot: store.sel.shot, frame: this.local() };
    let answer;
    try {
      answer = await this.potsLane.run(ask);
    } catch (e) {
      this.box.replaceChildren(h("h2", {}, "Live"), h("p", { class: "error" }, e.message));
      this.built = false;
      return;
    }
    if (!answer || this.dragging) return;
    if (!this.built) {
      this.pots = answer.pots;
      this.values = Object.fromEntries(this.pots.map((p) => [p.name, p.default]));
      this.build();
      this.built = true;
    }
    Object.assign(this.values, answer.values);
    this.syncSliders();
    this.request();
  }

  build() {
    this.crt = h("canvas", { class: "crt", id: "crt", width: 280, height: 210, "aria-label": "CRT view" });
    requestAnimationFrame(() => this.fitCrt());
    this.rateLabel = h("span", { class: "rate", id: "redraw-rate" }, "drag a slider");
    const rows = this.pots.map((p) => {
      const step = (p.high - p.low) / SWEEP_STEPS || 0.001;
      const input = h("input", {
        type: "range",
        min: p.low,
        max: p.high,
        step,
        value: this.values[p.name],
        dataset: { pot: p.name },
        "aria-label": p.name,
      });
      const out = h("output", {}, fmt(this.values[p.name]));
      input.addEventListener("input", () => {
        this.values[p.name] = Number(input.value);
        out.textContent = fmt(input.value);
        this.moved(p.name);
      });
      // The sweep is asked for as soon as the slider may be dragged.
      input.addEventListener("pointerenter", () => this.prepare(p.name));
      input.addEventListener("focus", () => this.prepare(p.name));
      input.addEventListener("pointerdown", () => this.startDrag(p.name));
      const key = h("button", { title: `Key ${p.name} at this frame`, dataset: { keyPot: p.name }, onclick: () => this.keyframe(p.name) }, "◆");
      return h("div", { class: "pot", dataset: { potRow: p.name } }, h("span", { class: "name", title: `${p.name}: ${p.low} … ${p.high}` }, p.name), input, out, key);
    });
    this.box.replaceChildren(
      h("h2", {}, this.kind === "analog" ? "Potentiometers" : "Head", this.rateLabel),
      this.crt,
      h("div", { class: "form" }, rows),
      h("p", { class: "hint" }, "◆ keys the value at the current frame into the shot's track."),
    );
  }

  /** The screen's pixels: its size on the page times the device's pixel ratio. */
  fitCrt() {
    const w = Math.round(this.crt.clientWidth * (window.devicePixelRatio || 1));
    if (w > 0 && w !== this.crt.width) {
      this.crt.width = w;
      this.crt.height = Math.round((w * 3) / 4);
      if (this.last) this.settleScreen(4);
    }
  }

  syncSliders() {
    for (const input of this.box.querySelectorAll("input[data-pot]")) {
      const v = this.values[input.dataset.pot];
      if (document.activeElement !== input) input.value = v;
      input.nextElementSibling.textContent = fmt(v);
      const keys = store.shot?.tracks?.[input.dataset.pot]?.keys || [];
      input.parentElement.querySelector("button").classList.toggle("keyed", keys.some(([k]) => k === this.local()));
    }
  }

  keyframe(name) {
    const shot = store.shot;
    const f = this.local();
    const v = Math.round(this.values[name] * 10000) / 10000;
    store.change(`key ${name} at frame ${f}`, () => {
      shot.tracks = shot.tracks || {};
      const track = (shot.tracks[name] = shot.tracks[name] || { keys: [] });
      track.keys = track.keys.filter(([k]) => k !== f);
      track.keys.push([f, v]);
      track.keys.sort((a, b) => a[0] - b[0]);
      shot.frames = Math.max(shot.frames, f + 1);
    });
  }

  // -- sweeps -------------------------------------------------------------------------
  /** What a sweep of `pot` depends on: the scene, the shot, the other sliders (and for a
   * head, the frame: its other tracks). */
  sweepKey(pot) {
    const others = Object.entries(this.values).filter(([n]) => n !== pot);
    others.sort((a, b) => (a[0] < b[0] ? -1 : 1));
    const frame = this.kind === "turn" ? this.local() : 0;
    return JSON.stringify([store.version, store.sel.layer, store.sel.shot, this.kind, pot, others, frame]);
  }

  /** The sweep of `pot` for the sliders as they are now, if the page has it. */
  sweep(pot) {
    const s = this.sweeps.get(pot);
    return s && s.key === this.sweepKey(pot) ? s : null;
  }

  /** Ask for the sweep of `pot` (once), and for a head's the rest as it is made. */
  async prepare(pot) {
    if (!this.kind || !this.built) return;
    const key = this.sweepKey(pot);
    if (this.sweep(pot) || this.loading.get(pot) === key) return;
    this.loading.set(pot, key);
    const body = { doc: store.doc, layer: store.sel.layer, shot: store.sel.shot, pot, values: { ...this.values, frame: this.local() } };
    try {
      let { head, floats } = unpack(await (await post("/api/sweep", body)).arrayBuffer());
      if (key !== this.sweepKey(pot)) return; // the scene or another slider changed meanwhile
      const sweep = new Sweep(key, head);
      sweep.merge(head, floats);
      this.sweeps.set(pot, sweep);
      while (!sweep.done && this.sweeps.get(pot) === sweep && key === this.sweepKey(pot) && !this.box.hidden) {
        const more = { sweep: sweep.id, since: sweep.next, at: this.values[pot] }; // made near `at` first
        ({ head, floats } = unpack(await (await post("/api/sweep", more)).arrayBuffer()));
        sweep.merge(head, floats);
      }
    } catch (e) {
      if (!(e instanceof ApiError)) throw e;
      if (this.sweeps.get(pot)?.key === key) this.sweeps.delete(pot);
      if (this.rateLabel && e.status !== 410) this.rateLabel.textContent = e.message;
    } finally {
      if (this.loading.get(pot) === key) this.loading.delete(pot);
    }
  }

  // -- the redraw loop ----------------------------------------------------------------
  /** A slider moved: while dragging, the next display frame draws it; otherwise now, from
   * the sweep if it has the position. Without it, the live socket is asked. */
  moved(pot) {
    const row = this.sweep(pot)?.exact(this.values[pot]);
    if (row) {
      if (!this.dragging) this.paint(row, "sweep");
      return;
    }
    this.request();
  }

  request() {
    this.wantKey = JSON.stringify(this.values);
    this.pump();
  }

  /** Up to two requests in flight (the server answers them in parallel); the newest
   * answer is kept for the display frames, an older one arriving late is dropped. */
  async pump() {
    if (this.inFlight >= 2 || !this.kind || this.wantKey === this.sentKey) return;
    this.inFlight++;
    this.sentKey = this.wantKey;
    const seq = ++this.seq;
    const asked = { ...this.values };
    /** @type {Record<string, unknown>} */
    const values = { ...asked, frame: this.local() };
    if (this.dragging && this.dragPot) values.sweep = this.dragPot; // a head's: from its sweep
    try {
      const enc = await this.socket.request(this.kind, store.doc, store.version, store.sel.layer, store.sel.shot, values);
      if (seq > this.freshSeq) {
        this.fresh = { lines: decodeLines(enc), closed: enc.closed, values: asked, key: JSON.stringify(asked) };
        this.freshSeq = seq;
        if (!this.dragging) this.paint(this.fresh, "live");
      }
    } catch (e) {
      this.rateLabel.textContent = e.message;
    } finally {
      this.inFlight--;
      this.pump();
    }
  }

  startDrag(pot = null) {
    this.dragging = true;
    this.dragPot = pot;
    this.dragStart = performance.now();
    this.dragRedraws = 0;
    this.trace = [];
    if (pot) this.prepare(pot);
    cancelAnimationFrame(this.loop);
    const frame = (now) => {
      this.displayFrame(now);
      if (this.dragging) this.loop = requestAnimationFrame(frame);
    };
    this.loop = requestAnimationFrame(frame);
  }

  /** One display frame of a drag: the slider's position, from the sweep; else the live
   * answer for it; else the sweep's nearest position, or the latest answer. */
  displayFrame(now) {
    const pot = this.dragPot;
    const v = this.values[pot];
    const key = JSON.stringify(this.values);
    const sweep = pot ? this.sweep(pot) : null;
    let pic = sweep?.exact(v);
    let how = "sweep";
    if (!pic && this.fresh?.key === key) [pic, how] = [this.fresh, "live"];
    if (!pic && sweep) [pic, how] = [sweep.nearest(v), "near"];
    if (!pic && this.fresh) [pic, how] = [this.fresh, "late"];
    if (!pic) return;
    this.paint(pic, how);
    this.dragRedraws++;
    this.trace?.push([now, v, pic.value ?? pic.values[pot], how]);
    const secs = (now - this.dragStart) / 1000;
    if (secs > 0.25) {
      this.rate = this.dragRedraws / secs;
      this.rateLabel.textContent = `${this.rate.toFixed(0)} redraws/s`;
    }
  }

  endDrag() {
    if (!this.dragging) return;
    this.dragging = false;
    cancelAnimationFrame(this.loop);
    const pot = this.dragPot;
    const row = pot ? this.sweep(pot)?.exact(this.values[pot]) : null;
    if (row) this.paint(row, "sweep");
    else if (this.fresh?.key === JSON.stringify(this.values)) this.paint(this.fresh, "live");
    else this.request(); // the exact position, drawn when it arrives
  }

  /** Draw a figure ({lines, closed}) on the screen, the phosphor of the last ones fading. */
  paint(pic, how = "live") {
    if (!pic || !this.crt) return;
    this.last = pic;
    // What the drawn lines were made for: a live answer's values, or a sweep's position.
    const values = pic.values ? { ...pic.values } : { ...this.values, [pic.pot]: pic.value };
    this.shown = { values, slider: { ...this.values }, how, error: pic.error || null };
    this.redraws++;
    const ctx = this.crt.getContext("2d");
    const c = store.doc.canvas || {};
    const w = c.width || 640;
    const hgt = c.height || 480;
    const k = Math.min(this.crt.width / w, this.crt.height / hgt);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = "rgba(4, 10, 6, 0.55)"; // the phosphor fades: the last redraws glow on
    ctx.fillRect(0, 0, this.crt.width, this.crt.height);
    if (!pic.path) {
      const path = new Path2D();
      pic.lines.forEach((line, s) => {
        if (line.length < 4) return;
        path.moveTo(line[0], line[1]);
        for (let i = 2; i < line.length; i += 2) path.lineTo(line[i], line[i + 1]);
        if (pic.closed[s]) path.closePath();
      });
      Object.defineProperty(pic, "path", { value: path, enumerable: false });
    }
    // The beam as hairlines (one device pixel: the fast way to stroke thousands of points),
    // its glow as fainter hairlines beside it.
    const x0 = (this.crt.width - w * k) / 2;
    const y0 = (this.crt.height - hgt * k) / 2;
    ctx.lineWidth = 1 / k;
    for (const [dx, dy, colour] of BEAM) {
      ctx.setTransform(k, 0, 0, k, x0 + dx, y0 + dy);
      ctx.strokeStyle = colour;
      ctx.stroke(pic.path);
    }
  }

  /** The lines on the screen, as plain arrays (for the tests: the core drew them). */
  shownLines() {
    return this.last ? this.last.lines.map((line) => Array.from(line)) : null;
  }
}

/** Redraw the last figure until the phosphor's afterglow has settled (for still pictures). */
Live.prototype.settleScreen = function (times = 12) {
  const shown = this.shown;
  for (let k = 0; k < times && this.last; k++) this.paint(this.last, shown?.how);
};

function fmt(v) {
  return Number(v).toFixed(Math.abs(v) >= 100 ? 0 : 2);
}

export const live = new Live();

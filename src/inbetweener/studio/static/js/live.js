// The live panel: one slider per potentiometer of an analog figure (or yaw, pitch, roll of
// a turning head) redrawing it on a CRT-style screen while dragging, as the ALS-2000 did,
// and keyframing a slider's value at the current frame into the shot's tracks.
// The figure is drawn by the core over the live socket; at most one request is in flight,
// and each display frame shows the newest answer.

import { Latest, LiveSocket, post } from "./api.js";
import { preview } from "./preview.js";
import { store } from "./store.js";
import { $, clamp, decodeLines, h } from "./util.js";

const GLOW = "rgba(60, 255, 130, 0.28)";
const SWEEP_STEPS = 200; // the slider's positions (the server sweeps them all at once)
const BEAM = [
  [-0.8, -0.8, GLOW],
  [0.8, 0.8, GLOW],
  [0, 0, "#b4ffd0"],
];

class Live {
  constructor() {
    this.socket = new LiveSocket();
    this.values = {};
    this.pots = [];
    this.kind = null;
    this.inFlight = 0;
    this.seq = 0;
    this.freshSeq = 0;
    this.sentKey = null;
    this.wantKey = null;
    this.fresh = null; // the newest answer, not drawn yet
    this.redraws = 0;
    this.dragging = false;
    this.dragStart = 0;
    this.dragRedraws = 0;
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
        this.request();
      });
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

  // -- the redraw loop ----------------------------------------------------------------
  request() {
    this.wantKey = JSON.stringify(this.values);
    this.pump();
  }

  /** Up to two requests in flight (the server answers them in parallel); the newest
   * answer is drawn at the next display frame, an older one arriving late is dropped. */
  async pump() {
    if (this.inFlight >= 2 || !this.kind || this.wantKey === this.sentKey) return;
    this.inFlight++;
    this.sentKey = this.wantKey;
    const seq = ++this.seq;
    const values = { ...this.values, frame: this.local() };
    if (this.dragging && this.dragPot) values.sweep = this.dragPot;
    try {
      const enc = await this.socket.request(this.kind, store.doc, store.version, store.sel.layer, store.sel.shot, values);
      if (seq > this.freshSeq) {
        this.fresh = enc;
        this.freshSeq = seq;
        if (!this.dragging) this.draw();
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
    const frame = () => {
      if (this.fresh) {
        this.draw();
        this.dragRedraws++;
        const secs = (performance.now() - this.dragStart) / 1000;
        if (secs > 0.25) {
          this.rate = this.dragRedraws / secs;
          this.rateLabel.textContent = `${this.rate.toFixed(0)} redraws/s`;
        }
      }
      if (this.dragging) this.loop = requestAnimationFrame(frame);
    };
    this.loop = requestAnimationFrame(frame);
  }

  endDrag() {
    if (!this.dragging) return;
    this.dragging = false;
    cancelAnimationFrame(this.loop);
  }

  draw() {
    const enc = this.fresh;
    if (!enc || !this.crt) return;
    this.fresh = null;
    this.last = enc;
    this.redraws++;
    const ctx = this.crt.getContext("2d");
    const c = store.doc.canvas || {};
    const w = c.width || 640;
    const hgt = c.height || 480;
    const k = Math.min(this.crt.width / w, this.crt.height / hgt);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = "rgba(4, 10, 6, 0.55)"; // the phosphor fades: the last redraws glow on
    ctx.fillRect(0, 0, this.crt.width, this.crt.height);
    const path = new Path2D();
    decodeLines(enc).forEach((line, s) => {
      if (line.length < 4) return;
      path.moveTo(line[0], line[1]);
      for (let i = 2; i < line.length; i += 2) path.lineTo(line[i], line[i + 1]);
      if (enc.closed[s]) path.closePath();
    });
    // The beam as hairlines (one device pixel: the fast way to stroke thousands of points),
    // its glow as fainter hairlines beside it.
    const x0 = (this.crt.width - w * k) / 2;
    const y0 = (this.crt.height - hgt * k) / 2;
    ctx.lineWidth = 1 / k;
    for (const [dx, dy, colour] of BEAM) {
      ctx.setTransform(k, 0, 0, k, x0 + dx, y0 + dy);
      ctx.strokeStyle = colour;
      ctx.stroke(path);
    }
  }
}

/** Redraw the last figure until the phosphor's afterglow has settled (for still pictures). */
Live.prototype.settleScreen = function (times = 12) {
  for (let k = 0; k < times && this.last; k++) {
    this.fresh = this.last;
    this.draw();
  }
};

function fmt(v) {
  return Number(v).toFixed(Math.abs(v) >= 100 ? 0 : 2);
}

export const live = new Live();

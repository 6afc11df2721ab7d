// The timeline: every frame of the scene as a cell (keys marked), the selected layer's
// shots beneath; scrub by clicking or dragging, play at the scene's frame rate, loop, step.

import { post } from "./api.js";
import { say } from "./messages.js";
import { onion } from "./onion.js";
import { player } from "./playback.js";
import { preview } from "./preview.js";
import { stage } from "./stage.js";
import { store } from "./store.js";
import { $, h, setChildren, setText } from "./util.js";

class Timeline {
  constructor() {
    this.playing = false;
    this.shown = 0; // frames shown while playing (the tests count them)
    this.player = player; // the clock and the frames fetched ahead (playback.js)
  }

  mount() {
    this.ruler = $("#ruler");
    $("#play").onclick = () => this.toggle();
    $("#step").onclick = () => this.step(1);
    $("#step-back").onclick = () => this.step(-1);
    $("#first").onclick = () => this.go(0);
    $("#sheet").onclick = () => this.sheet();
    let scrubbing = false;
    const at = (e) => {
      const r = this.ruler.getBoundingClientRect();
      const n = Math.max(1, preview.count);
      return Math.max(0, Math.min(n - 1, Math.floor(((e.clientX - r.left) / r.width) * n)));
    };
    this.ruler.addEventListener("pointerdown", (e) => {
      scrubbing = true;
      this.ruler.setPointerCapture(e.pointerId);
      this.go(at(e));
    });
    this.ruler.addEventListener("pointermove", (e) => scrubbing && this.go(at(e)));
    this.ruler.addEventListener("pointerup", () => (scrubbing = false));
    preview.onChange(() => this.render());
    store.on("frame", () => this.render());
    store.on("sel", () => this.render());
  }

  /** Show frame i in the preview. */
  go(i) {
    if (store.mode !== "preview") store.setMode("preview");
    store.setFrame(i);
    preview.ensure();
    stage.invalidate();
  }

  step(by) {
    const n = preview.count;
    if (!n) return;
    let i = store.frame + by;
    if ($("#loop").checked) i = (i + n) % n;
    this.go(Math.max(0, Math.min(n - 1, i)));
  }

  toggle() {
    if (this.playing) this.stop();
    else this.play();
  }

  play() {
    if (!preview.count) return;
    store.setMode("preview");
    this.playing = true;
    this.shown = 0;
    $("#play").textContent = "⏸";
    // At the scene's own rate, the frames ahead fetched before they are due (playback.js).
    player.start({
      loop: () => $("#loop").checked,
      show: (i) => {
        store.setFrame(i);
        this.shown++;
        stage.invalidate();
      },
      end: () => this.stop(),
    });
  }

  stop() {
    this.playing = false;
    player.stop();
    $("#play").textContent = "▶︎";
  }

  render() {
    const n = preview.count;
    const f = store.frame;
    setText(
      $("#frame-label"),
      n
        ? `frame ${f + 1} / ${n}${preview.isKey(f) ? " · key" : ""} · ${(preview.summary.fps || 12).toFixed(4).replace(/\.?0+$/, "")} fps`
        : "frame – / –",
    );
    if (!n) return setChildren(this.ruler, "");
    const keys = new Set(preview.summary.keys);
    const fixed = new Set(onion.on ? onion.fixed(store.path) : []); // fixed onion frames
    const cls = (i) => `cell${keys.has(i) ? " key" : ""}${i === f ? " now" : ""}${preview.frames.has(i) ? " ready" : ""}${fixed.has(i) ? " fixed" : ""}`;
    const span = preview.summary.layers?.[store.sel.layer];
    const shape = JSON.stringify([n, preview.summary.keys, span, store.sel.shot, store.shot?.tracks]);
    if (this.ruler.dataset.shows === shape) {
      // The same ruler: only which frame is shown and which are fetched changed.
      for (const el of this.ruler.children) {
        if (el.dataset.frame === undefined) continue;
        const c = cls(+el.dataset.frame);
        if (el.className !== c) el.className = c;
      }
      return;
    }
    const w = 100 / n;
    const cells = [];
    for (let i = 0; i < n; i++) {
      cells.push(
        h("div", {
          class: cls(i),
          style: `left:${i * w}%;width:${w}%`,
          dataset: { frame: i },
          title: `frame ${i + 1}${keys.has(i) ? " (key)" : ""}`,
        }),
      );
    }
    if (span) {
      span.offsets.slice(0, -1).forEach((o, k) => {
        const start = span.start + o;
        const len = span.offsets[k + 1] - o;
        cells.push(
          h("div", { class: `shot-band${k === store.sel.shot ? " selected" : ""}`, style: `left:${(start / n) * 100}%;width:${(len / n) * 100}%` }, `shot ${k + 1}`),
        );
      });
      const shot = store.shot;
      const base = span.start + (span.offsets[store.sel.shot] || 0);
      for (const track of Object.values(shot?.tracks || {}))
        for (const [frame] of track.keys || []) cells.push(h("div", { class: "track-key", style: `left:${((base + frame + 0.5) / n) * 100}%` }));
    }
    setChildren(this.ruler, shape, ...cells);
  }

  /** The contact sheet, drawn by the renderer. */
  async sheet() {
    const body = $("#sheet-body");
    body.replaceChildren(h("p", { class: "hint" }, "Drawing the contact sheet…"));
    $("#sheet-dialog").showModal();
    try {
      const res = await post("/api/sheet", { doc: store.doc });
      const url = URL.createObjectURL(await res.blob());
      body.replaceChildren(h("img", { src: url, alt: "contact sheet", id: "sheet-image" }));
    } catch (e) {
      body.replaceChildren(h("p", { class: "error" }, e.message));
      say("core", { text: e.message });
    }
  }
}

export const timeline = new Timeline();

// The preview: the document compiled by the server, its frames fetched as they are needed
// (the current one first, then the rest for playing), the spacing ticks of the selected
// shot, and the core's located error when it refuses the scene.

import { ApiError, Latest, post, socket } from "./api.js";
import { Emitter } from "./events.js";
import { onion } from "./onion.js";
import { store } from "./store.js";

const CHUNK = 8;
const QUIET = 300; // ms without edits before the other frames are fetched (edits come first)

class Preview {
  constructor() {
    this.token = null;
    this.summary = null; // {frame_count, fps, keys, layers, width, height}
    this.frames = new Map(); // index -> encoded frame (for this.token)
    this.before = null; // the frames of the previous token (onion skins until the new come)
    this.ticks = [];
    this.ticksFor = null; // the shot whose ticks were asked for last
    this.error = null;
    this.editStarted = 0; // performance.now() of the edit being previewed
    this.lastLatency = null; // ms from an edit to its preview drawn
    this.lane = new Latest((body) => this.ask(body));
    this.onionLane = new Latest((body) => post("/api/frames", body));
    this.fetching = false;
    this.lastEdit = 0;
    this.quietTimer = null;
    this.events = new Emitter();
  }

  /** @param {(what?: string) => void} fn called with what changed */
  onChange(fn) {
    this.events.on("change", fn);
  }

  _emit(what) {
    this.events.emit("change", what);
  }

  wanted() {
    const f = store.frame;
    const out = [f];
    if (onion.on) out.push(...onion.offsets().map((d) => f + d), ...onion.fixed(store.path));
    return out.filter((i) => i >= 0);
  }

  /** The preview of the document on the live socket (HTTP if the socket fails). */
  async ask({ version, ...body }) {
    try {
      return await socket.preview(store.json(), version, body); // serialised once per edit
    } catch (e) {
      if (!(e instanceof ApiError) || e.status !== 0) throw e;
      return post("/api/preview", { doc: store.doc, ...body });
    }
  }

  /** The document changed: compile it and fetch the frame on screen; the onion skin's
   * frames follow in a second request (their previous drawings are shown meanwhile). */
  /** @param {number} [started] performance.now() of the edit (default: now) */
  async update(started = performance.now()) {
    this.lastEdit = started;
    const version = store.version;
    this.ticksFor = this.shotKey();
    const body = { version, frames: [store.frame], ticks: [store.sel.layer, store.sel.shot] };
    let answer;
    try {
      answer = await this.lane.run(body);
    } catch (e) {
      if (e instanceof ApiError && e.status === 0) return; // asked again when it answers
      if (e instanceof ApiError) {
        this.error = e.error;
        this._emit("error");
      }
      return;
    }
    if (!answer) return; // superseded by a newer edit
    this.editStarted = started;
    this._apply(answer, version);
  }

  _apply(answer, version) {
    if (answer.token !== this.token) {
      this.token = answer.token;
      if (this.frames.size) this.before = this.frames;
      this.frames = new Map();
    }
    this.error = answer.error || null;
    if (answer.frame_count !== undefined) {
      this.summary = answer;
      this.ticks = answer.ticks || [];
      for (const [k, v] of Object.entries(answer.frames || {})) this.frames.set(+k, v);
      if (store.frame >= answer.frame_count) store.setFrame(answer.frame_count - 1);
    }
    this.version = version;
    this._emit("frames");
    clearTimeout(this.quietTimer);
    if (!this.error) {
      if (onion.on) this.onionFrames();
      this.quietTimer = setTimeout(() => this.prefetch(), QUIET);
    }
  }

  /** Frames around `index` and then the whole scene, a chunk at a time. */
  async prefetch() {
    if (this.fetching || !this.summary) return;
    this.fetching = true;
    try {
      while (this.summary) {
        const token = this.token;
        if (performance.now() - this.lastEdit < QUIET) break; // an edit is being previewed
        const missing = [];
        const n = this.summary.frame_count;
        for (let d = 0; d < n && missing.length < CHUNK; d++) {
          const i = (store.frame + d) % n;
          if (!this.frames.has(i)) missing.push(i);
        }
        if (!missing.length) break;
        let answer;
        try {
          answer = await post("/api/frames", { token, frames: missing });
        } catch (e) {
          if (e instanceof ApiError && e.status === 410) this.update();
          break;
        }
        if (token !== this.token) continue;
        for (const [k, v] of Object.entries(answer.frames || {})) this.frames.set(+k, v);
        if (answer.error) {
          this.error = answer.error;
          this._emit("error");
          break;
        }
        this._emit("more");
      }
    } finally {
      this.fetching = false;
    }
  }

  /** The onion skin's frames of the document just previewed (none while the preview of a
   * newer edit is on its way: they would be stale on arrival). */
  async onionFrames() {
    const token = this.token;
    const missing = this.wanted().filter((i) => !this.frames.has(i));
    if (!missing.length || !token || this.lane.busy) return;
    let answer;
    try {
      answer = await this.onionLane.run({ token, frames: missing });
    } catch (e) {
      return; // the next edit or scrub asks again
    }
    if (!answer || token !== this.token) return;
    for (const [k, v] of Object.entries(answer.frames || {})) this.frames.set(+k, v);
    this._emit("frames");
  }

  /** Ask for the frames on screen now (after scrubbing to a frame not fetched yet). */
  async ensure() {
    const missing = this.wanted().filter((i) => !this.frames.has(i));
    if (!missing.length || !this.token) return;
    const token = this.token;
    try {
      const answer = await post("/api/frames", { token, frames: missing });
      if (token !== this.token) return;
      for (const [k, v] of Object.entries(answer.frames || {})) this.frames.set(+k, v);
      this._emit("frames");
    } catch (e) {
      if (e instanceof ApiError && e.status === 410) this.update();
    }
  }

  /** The selected shot, whose spacing ticks the preview asks for. */
  shotKey() {
    return `${store.sel.layer}/${store.sel.shot}`;
  }

  get count() {
    return this.summary ? this.summary.frame_count : 0;
  }

  frame(i) {
    return this.frames.get(i);
  }

  /** The edit being previewed is on screen: its latency, from the edit to now. */
  editShown() {
    if (!this.editStarted) return;
    this.lastLatency = performance.now() - this.editStarted;
    this.editStarted = 0;
  }

  /** Frames fetched by another module (playback.js) for the current token. */
  add(frames) {
    for (const [k, v] of Object.entries(frames)) this.frames.set(+k, v);
    this._emit("more");
  }

  /** Frame i, or while it is being recomputed after an edit, its drawing before the edit
   * (for the onion skin, which follows the frame on screen by one request). */
  frameOrBefore(i) {
    return this.frames.get(i) || this.before?.get(i);
  }

  isKey(i) {
    return this.summary ? this.summary.keys.includes(i) : false;
  }
}

export const preview = new Preview();

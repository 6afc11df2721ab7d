// Playing the preview at the scene's own rate. The frame shown is the one the clock is at
// (a display frame that comes late skips to it, as a projector would, instead of slowing
// the film down); the frames ahead of the play head are fetched before they are due
// (AHEAD seconds of them, a request at a time, without waiting for edits to pause) and
// decoded as they arrive, so a display frame only paints. A frame not here when due holds
// the one on screen, and the clock starts again from it when it comes.

import { ApiError, post } from "./api.js";
import { preview } from "./preview.js";
import { store } from "./store.js";
import { decodeLines } from "./util.js";

export const AHEAD = 2; // seconds of frames kept fetched ahead of the play head
const CHUNK = 12; // frames a request

/**
 * @typedef {object} Hooks
 * @property {() => boolean} loop whether playing goes on from the last frame to the first
 * @property {(i: number) => void} show put frame i on screen
 * @property {() => void} end the last frame was shown (not looping)
 */

class Player {
  constructor() {
    this.playing = false;
    this.timer = 0;
    this.from = 0; // the frame the clock started from, at time t0
    this.t0 = 0;
    this.fetching = false;
    this.held = 0; // display frames that held a frame not yet fetched (the tests read it)
    this.skipped = 0; // frames passed over by a late display frame
    /** @type {Hooks | null} */
    this.hooks = null;
  }

  /** @param {Hooks} hooks */
  start(hooks) {
    this.stop();
    this.hooks = hooks;
    this.playing = true;
    this.held = 0;
    this.skipped = 0;
    this.from = store.frame;
    this.t0 = performance.now();
    this.fetchAhead();
    this.timer = requestAnimationFrame((now) => this.tick(now));
  }

  stop() {
    this.playing = false;
    cancelAnimationFrame(this.timer);
  }

  /** The frames due in the next AHEAD seconds, from the play head on. */
  ahead() {
    const n = preview.count;
    const fps = preview.summary?.fps || 12;
    const loop = this.hooks ? this.hooks.loop() : false;
    const out = [];
    for (let d = 1; d <= Math.ceil(AHEAD * fps) && out.length < n; d++) {
      const i = store.frame + d;
      if (i < n) out.push(i);
      else if (loop) out.push(i % n);
    }
    return out;
  }

  tick(now) {
    if (!this.playing || !this.hooks) return;
    const n = preview.count;
    if (!n) return this.hooks.end();
    const fps = preview.summary?.fps || 12;
    const due = this.from + Math.floor(((now - this.t0) * fps) / 1000);
    const loop = this.hooks.loop();
    if (due >= n && !loop) {
      if (preview.frame(n - 1)) {
        if (store.frame !== n - 1) this.hooks.show(n - 1);
        return this.hooks.end();
      }
    }
    const i = loop ? due % n : Math.min(due, n - 1);
    if (i !== store.frame) {
      if (preview.frame(i)) {
        const step = (i - store.frame + n) % n;
        this.skipped += Math.max(0, step - 1);
        this.hooks.show(i);
      } else {
        // Not here yet: hold the frame on screen; the clock goes on from it when it comes.
        this.held++;
        this.from = store.frame;
        this.t0 = now;
      }
    }
    this.fetchAhead();
    this.timer = requestAnimationFrame((t) => this.tick(t));
  }

  /** Fetch the frames due soon that are not here, a request at a time. */
  async fetchAhead() {
    if (this.fetching || !preview.token) return;
    const missing = this.ahead().filter((i) => !preview.frames.has(i)).slice(0, CHUNK);
    if (!missing.length) return;
    this.fetching = true;
    const token = preview.token;
    try {
      const answer = await post("/api/frames", { token, frames: missing });
      if (token !== preview.token) return;
      for (const v of Object.values(answer.frames || {})) {
        for (const enc of v.layers || []) decodeLines(enc); // decoded now, painted when due
      }
      preview.add(answer.frames || {});
    } catch (e) {
      if (e instanceof ApiError && e.status === 410) preview.update();
    } finally {
      this.fetching = false;
    }
    if (this.playing) this.fetchAhead();
  }
}

export const player = new Player();

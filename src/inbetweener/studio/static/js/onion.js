// The onion skin's settings: on or off, its range (how many keys, or frames in the preview,
// before and after the one shown) and its opacity. They are this tab's preferences, kept
// in sessionStorage with the tab's session (a reload keeps them, another tab has its own).
// Fixed onion frames (OpenToonz's fixed onion skin): frames the user marked to be shown
// always, whichever frame is on screen, beside the range; per scene file, kept with them.

const KEY = "inbetweener-onion";
export const MAX_RANGE = 6;
export const MAX_FIXED = 24; // fixed frames per scene
const DEFAULTS = { on: true, range: 2, opacity: 0.45 };

/** Fixed frames as saved, each list whole frame numbers ≥ 0, at most MAX_FIXED.
 * @returns {Record<string, number[]>} */
function cleanFixed(saved) {
  /** @type {Record<string, number[]>} */
  const out = {};
  if (!saved || typeof saved !== "object") return out;
  for (const [file, list] of Object.entries(saved)) {
    if (!Array.isArray(list)) continue;
    const frames = [...new Set(list.filter((f) => Number.isInteger(f) && f >= 0))].sort((a, b) => a - b);
    if (frames.length) out[file] = frames.slice(0, MAX_FIXED);
  }
  return out;
}

function clampPrefs(p) {
  const range = Math.round(Number(p.range));
  const opacity = Number(p.opacity);
  return {
    on: p.on !== false,
    range: Number.isFinite(range) ? Math.min(MAX_RANGE, Math.max(1, range)) : DEFAULTS.range,
    opacity: Number.isFinite(opacity) ? Math.min(1, Math.max(0, opacity)) : DEFAULTS.opacity,
  };
}

class Onion {
  constructor() {
    let saved = {};
    try {
      saved = JSON.parse(sessionStorage.getItem(KEY) || "{}") || {};
    } catch {
      saved = {};
    }
    const prefs = clampPrefs({ ...DEFAULTS, ...saved });
    /** @type {boolean} */
    this.on = prefs.on;
    /** @type {number} */
    this.range = prefs.range;
    /** @type {number} */
    this.opacity = prefs.opacity;
    /** @type {Record<string, number[]>} scene file ("" unsaved) -> its fixed frames */
    this.fixedBy = cleanFixed(saved.fixed);
    this.listeners = [];
  }

  onChange(fn) {
    this.listeners.push(fn);
  }

  /** Change some settings (kept within their bounds), remember them, tell the page. */
  set(patch) {
    Object.assign(this, clampPrefs({ on: this.on, range: this.range, opacity: this.opacity, ...patch }));
    this.save();
  }

  save() {
    const prefs = { on: this.on, range: this.range, opacity: this.opacity, fixed: this.fixedBy };
    sessionStorage.setItem(KEY, JSON.stringify(prefs));
    for (const fn of this.listeners) fn();
  }

  /** The fixed onion frames of the scene `file` (null: not saved yet), in order.
   * @param {string | null} file
   * @returns {number[]} */
  fixed(file) {
    return this.fixedBy[file || ""] || [];
  }

  /** Mark frame `f` of `file` fixed, or unmark it; false when the scene has as many as it
   * may (MAX_FIXED).
   * @param {string | null} file
   * @param {number} f */
  toggleFixed(file, f) {
    const was = this.fixed(file);
    if (!was.includes(f) && was.length >= MAX_FIXED) return false;
    const now = was.includes(f) ? was.filter((g) => g !== f) : [...was, f].sort((a, b) => a - b);
    if (now.length) this.fixedBy[file || ""] = now;
    else delete this.fixedBy[file || ""];
    this.save();
    return true;
  }

  /** The offsets shown, nearest first: -1, 1, -2, 2, … within the range. */
  offsets() {
    const out = [];
    for (let d = 1; d <= this.range; d++) out.push(-d, d);
    return out;
  }

  /** How opaque the skin `d` steps away is: the opacity set for the nearest, fading out. */
  alpha(d) {
    return this.opacity * (1 - (Math.abs(d) - 1) / (this.range + 1));
  }
}

export const onion = new Onion();

// The onion skin's settings: on or off, its range (how many keys, or frames in the preview,
// before and after the one shown) and its opacity. They are this tab's preferences, kept
// in sessionStorage with the tab's session (a reload keeps them, another tab has its own).

const KEY = "inbetweener-onion";
export const MAX_RANGE = 6;
const DEFAULTS = { on: true, range: 2, opacity: 0.45 };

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
    this.listeners = [];
  }

  onChange(fn) {
    this.listeners.push(fn);
  }

  /** Change some settings (kept within their bounds), remember them, tell the page. */
  set(patch) {
    Object.assign(this, clampPrefs({ on: this.on, range: this.range, opacity: this.opacity, ...patch }));
    sessionStorage.setItem(KEY, JSON.stringify({ on: this.on, range: this.range, opacity: this.opacity }));
    for (const fn of this.listeners) fn();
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

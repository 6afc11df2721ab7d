// Small helpers shared by the studio's modules: DOM building, decoding the server's
// polylines, names.

/** Build an element: h("button", {class: "x", onclick: f}, "text", child…). */
export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k.startsWith("on") && typeof v === "function") el.addEventListener(k.slice(2), v);
    else if (k === "class") el.className = v;
    else if (k === "style") el.style.cssText = v; // CSSOM: allowed by the page's CSP
    else if (k === "dataset") Object.assign(el.dataset, v);
    else if (v === true) el.setAttribute(k, "");
    else el.setAttribute(k, String(v));
  }
  for (const c of children.flat()) {
    if (c === null || c === undefined || c === false) continue;
    el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return el;
}

/** Set an element's text only when it differs: an unchanged page is not laid out and
 * painted again (after an edit the browser's main thread should wait for the preview). */
export function setText(el, text) {
  if (el && el.textContent !== text) el.textContent = text;
}

/** Replace an element's children, only when `key` (what they show) changed. */
export function setChildren(el, key, ...children) {
  if (!el || el.dataset.shows === key) return;
  el.dataset.shows = key;
  el.replaceChildren(...children.filter((c) => c !== null && c !== undefined && c !== false));
}

export const $ = (sel, root = document) => root.querySelector(sel);
export const $$ = (sel, root = document) => [...root.querySelectorAll(sel)];

/** Base64 of little-endian float32 pairs to a Float32Array. */
export function decodeF32(b64) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return new Float32Array(bytes.buffer);
}

/** The server's {xy, counts} as a list of Float32Array polylines (x0, y0, x1, y1, …). */
export function decodeLines(enc) {
  if (!enc) return [];
  if (enc._lines) return enc._lines;
  const all = enc.xyArray || decodeF32(enc.xy);
  const out = [];
  let at = 0;
  for (const n of enc.counts) {
    out.push(all.subarray(2 * at, 2 * (at + n)));
    at += n;
  }
  Object.defineProperty(enc, "_lines", { value: out, enumerable: false });
  return out;
}

/** A layer's typed points: {xy: Float32Array, codes: string of digits}. */
export function decodePoints(layer) {
  if (!layer._points) {
    Object.defineProperty(layer, "_points", {
      value: { xy: decodeF32(layer.points), codes: layer.codes },
      enumerable: false,
    });
  }
  return layer._points;
}

/** A name like `base` not yet in `taken` (base, base 2, base 3, …). */
export function freshName(base, taken) {
  const names = new Set(taken);
  if (!names.has(base)) return base;
  const stem = base.replace(/ \d+$/, "");
  for (let k = 2; ; k++) if (!names.has(`${stem} ${k}`)) return `${stem} ${k}`;
}

export const KINDS = ["start", "smooth", "corner", "end"];

export function clamp(v, lo, hi) {
  return Math.max(lo, Math.min(hi, v));
}

export function round2(v) {
  return Math.round(v * 100) / 100;
}

/** JSON path like ["layers", 0, "shots", 1] as text. */
export function whereText(loc) {
  let out = "";
  for (const k of loc || []) out += typeof k === "number" ? `[${k}]` : out ? `.${k}` : k;
  return out;
}

export function clone(v) {
  return structuredClone(v);
}

/**
 * The number typed in `input`, if it lies in [min, max] (and is whole, with `integer`);
 * otherwise null, with the reason shown beside the field (and the field marked invalid)
 * until it is right. Nothing wraps: 4294967298 or 1e20 frames are refused, not read as 2
 * or 1661992960.
 * @param {HTMLInputElement} input
 * @param {{min: number, max: number, what: string, integer?: boolean}} limits
 * @returns {number | null}
 */
export function checkedNumber(input, { min, max, what, integer = false }) {
  const raw = input.value.trim();
  const v = Number(raw);
  let why = "";
  if (raw === "" || !Number.isFinite(v)) why = `${what}: give a ${integer ? "whole " : ""}number`;
  else if (integer && !Number.isInteger(v)) why = `${what}: a whole number, not ${raw}`;
  else if (v < min || v > max) why = `${what}: from ${min} to ${max}, not ${raw}`;
  input.setCustomValidity(why);
  input.classList.toggle("invalid", Boolean(why));
  input.title = why;
  let note = input.nextElementSibling;
  if (!note || !note.classList.contains("reason")) {
    note = h("span", { class: "reason", role: "status" });
    input.after(note);
  }
  note.textContent = why;
  return why ? null : v;
}

/**
 * The whole number typed in `input` within [min, max], or null with the reason shown
 * (see checkedNumber).
 * @param {HTMLInputElement} input
 * @param {{min: number, max: number, what: string}} limits
 * @returns {number | null}
 */
export function checkedInt(input, limits) {
  return checkedNumber(input, { ...limits, integer: true });
}

// Smoothed curves of the drawing being edited (and its neighbours, for the onion skin),
// computed by the server's core as the points change. A drag sends many requests; only the
// newest is kept while one is in flight, and the last answer stays on screen meanwhile.
// When the server does not answer, requests fail at once (api.js's connection) and nothing
// is asked again until it answers.

import { Latest, post } from "./api.js";
import { decodeLines } from "./util.js";

const cache = new Map(); // request key -> answer
const lastByName = new Map(); // drawing or path name -> its last answer (shown while waiting)
const lanes = new Map(); // name -> Latest
const refused = new Set(); // request keys the server refused (not asked again)
const wholeOnly = new Set(); // drawings asked for whole (the server found fault stroke by stroke)
const MAX_CACHE = 200;
export const TOLERANCE = 0.25;

/** An answer for the points as they are now (the others are shown while it is asked for). */
function fresh(answer) {
  return { ...answer, fresh: true };
}

function keyOf(obj, method) {
  return `${method}|${JSON.stringify(obj.points)}|${JSON.stringify(obj.closed || [])}`;
}

/** The last answer shown for `name` (no request). */
export function smoothedNow(name) {
  return lastByName.get(name) || null;
}

/**
 * The answer {lines, closed, note, problem} for a drawing or path `obj` named `name`, or the
 * last one known while the new one is computed; `ready()` is called when it arrives.
 */
export function smoothed(name, obj, method, ready) {
  if (!obj || !obj.points) return null;
  if (!wholeOnly.has(name)) {
    const answer = strokewise(name, obj, method, ready);
    if (answer !== undefined) return answer;
  }
  const key = keyOf(obj, method);
  const hit = cache.get(key);
  if (hit) {
    lastByName.set(name, hit);
    return fresh(hit);
  }
  if (refused.has(key)) return lastByName.get(name) || null;
  if (!lanes.has(name)) {
    lanes.set(
      name,
      new Latest(async (k, body) => {
        const answer = await post("/api/smooth", body);
        cache.set(k, answer);
        if (cache.size > MAX_CACHE) cache.delete(cache.keys().next().value);
        return answer;
      }),
    );
  }
  const body = { points: obj.points, closed: obj.closed || [], method, tolerance: TOLERANCE };
  track(lanes.get(name).run(key, body))
    .then((answer) => {
      if (answer) {
        lastByName.set(name, answer);
        ready(answer);
      }
    })
    .catch((e) => {
      // No answer from the server: nothing to redraw (a redraw would only ask again); the
      // page redraws when it answers again. A refusal is kept, so it is not asked again.
      if (e?.status === 0) return;
      refused.add(key);
      if (refused.size > MAX_CACHE) refused.delete(refused.values().next().value);
      ready({ error: e.error });
    });
  return lastByName.get(name) || null;
}

// -- stroke by stroke ---------------------------------------------------------------------
// A drawing of whole strokes (each from its start to its end) is smoothed stroke by stroke:
// a stroke's curve depends on its own points only, so an edit asks the server for the
// strokes it changed, and the others come from the cache (a point nudged in a drawing of
// 20,000 asks for its stroke's 200). A drawing being drawn, or one the server finds fault
// with, is asked for whole, as before.

const strokeCache = new Map(); // stroke key -> Float32Array (its smoothed polyline)
const inflight = new Set(); // the curve requests not answered yet

/** Settled when the curve requests asked so far are answered (at once when none is out):
 * the page asks for the preview after them, so that the server answers the nudged stroke's
 * curve first, not after validating and compiling the whole document (main.js). */
export function curvesSettled() {
  return Promise.allSettled([...inflight]).then(() => undefined);
}

function track(promise) {
  inflight.add(promise);
  promise.finally(() => inflight.delete(promise)).catch(() => {});
  return promise;
}
const MAX_STROKES = 20000;
const assembled = new Map(); // drawing name -> {keys, answer}: the last drawing put together

/** The strokes of `rows` as [first, last] row indices, or null unless every row is in a
 * whole stroke (start … end). */
function strokesOf(rows) {
  const out = [];
  let from = -1;
  for (let i = 0; i < rows.length; i++) {
    const k = rows[i][2];
    if (k === "start") {
      if (from >= 0) return null;
      from = i;
    } else if (k === "end") {
      if (from < 0) return null;
      out.push([from, i]);
      from = -1;
    } else if (from < 0) return null;
  }
  return from < 0 && out.length ? out : null;
}

function strokeKey(method, rows, [a, b], shut) {
  let s = `${method}|${shut ? 1 : 0}|`;
  for (let i = a; i <= b; i++) s += `${rows[i][0]},${rows[i][1]},${rows[i][2][1]};`;
  return s;
}

const keyMemo = new Map(); // drawing name -> {method, xy, kinds, strokes, shut, keys} of the last call

/** The strokes' cache keys: a stroke whose rows are as last time keeps its key (comparing
 * numbers is much cheaper than building the key of each of 20,000 rows at every picture). */
function strokeKeys(name, rows, strokes, method, isShut) {
  const m = keyMemo.get(name);
  const n = rows.length;
  const xy = new Float64Array(2 * n);
  const kinds = new Uint8Array(n);
  for (let i = 0; i < n; i++) {
    xy[2 * i] = rows[i][0];
    xy[2 * i + 1] = rows[i][1];
    kinds[i] = rows[i][2].charCodeAt(1);
  }
  const same = (a, b) => {
    if (!m || m.method !== method || m.xy.length !== xy.length) return false;
    for (let i = a; i <= b; i++) {
      if (kinds[i] !== m.kinds[i] || xy[2 * i] !== m.xy[2 * i] || xy[2 * i + 1] !== m.xy[2 * i + 1]) return false;
    }
    return true;
  };
  const shut = strokes.map((_, s) => isShut(s));
  const keys = strokes.map(([a, b], s) => {
    const was = m?.strokes[s];
    if (was && was[0] === a && was[1] === b && m.shut[s] === shut[s] && same(a, b)) return m.keys[s];
    return strokeKey(method, rows, [a, b], shut[s]);
  });
  keyMemo.set(name, { method, xy, kinds, strokes, shut, keys });
  return keys;
}

/** The answer for a drawing of whole strokes, from the strokes' curves. */
function assemble(name, keys, closed) {
  const last = assembled.get(name);
  if (last && last.keys.length === keys.length && last.keys.every((k, s) => k === keys[s])) return last.answer;
  const lines = keys.map((k) => strokeCache.get(k));
  const counts = lines.map((l) => l.length / 2);
  const enc = { counts };
  Object.defineProperty(enc, "_lines", { value: lines, enumerable: false });
  const answer = { lines: enc, closed, note: null, problem: null, fresh: true };
  assembled.set(name, { keys, answer });
  return answer;
}

function strokewise(name, obj, method, ready) {
  const rows = obj.points;
  const strokes = rows.length >= 400 ? strokesOf(rows) : null; // small drawings: one request
  if (!strokes) return undefined;
  const shut = new Set(obj.closed || []);
  // (The server closes only strokes of 3 points or more; so does this.)
  const isShut = (s) => shut.has(s) && strokes[s][1] - strokes[s][0] >= 2;
  const keys = strokeKeys(name, rows, strokes, method, isShut);
  const closed = strokes.map((_, s) => s).filter(isShut);
  const missing = [];
  keys.forEach((k, s) => strokeCache.has(k) || missing.push(s));
  if (!missing.length) {
    const answer = assemble(name, keys, closed);
    lastByName.set(name, answer);
    return answer;
  }
  const lane = `${name}|strokes`;
  if (!lanes.has(lane)) {
    lanes.set(
      lane,
      new Latest(async (want, body) => {
        const answer = await post("/api/smooth", body);
        if (answer.problem || answer.note || answer.lines.counts.length !== want.length) return { whole: true };
        decodeLines(answer.lines).forEach((line, j) => strokeCache.set(want[j], line));
        while (strokeCache.size > MAX_STROKES) strokeCache.delete(strokeCache.keys().next().value);
        return {};
      }),
    );
  }
  const body = {
    points: missing.flatMap((s) => rows.slice(strokes[s][0], strokes[s][1] + 1)),
    closed: missing.map((s, j) => (isShut(s) ? j : -1)).filter((j) => j >= 0),
    method,
    tolerance: TOLERANCE,
  };
  track(lanes.get(lane).run(missing.map((s) => keys[s]), body))
    .then((r) => {
      if (r?.whole) wholeOnly.add(name);
      if (r) ready();
    })
    .catch((e) => {
      if (e?.status === 0) return; // no answer: asked again when the server answers
      wholeOnly.add(name); // the whole drawing's request says what is wrong
      ready();
    });
  return lastByName.get(name) || null;
}

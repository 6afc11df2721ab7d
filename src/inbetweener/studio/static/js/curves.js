// Smoothed curves of the drawing being edited (and its neighbours, for the onion skin),
// computed by the server's core as the points change. A drag sends many requests; only the
// newest is kept while one is in flight, and the last answer stays on screen meanwhile.
// When the server does not answer, requests fail at once (api.js's connection) and nothing
// is asked again until it answers.

import { Latest, post } from "./api.js";

const cache = new Map(); // request key -> answer
const lastByName = new Map(); // drawing or path name -> its last answer (shown while waiting)
const lanes = new Map(); // name -> Latest
const refused = new Set(); // request keys the server refused (not asked again)
const MAX_CACHE = 200;
export const TOLERANCE = 0.25;

function keyOf(obj, method) {
  return `${method}|${JSON.stringify(obj.points)}|${JSON.stringify(obj.closed || [])}`;
}

/**
 * The answer {lines, closed, note, problem} for a drawing or path `obj` named `name`, or the
 * last one known while the new one is computed; `ready()` is called when it arrives.
 */
export function smoothed(name, obj, method, ready) {
  if (!obj || !obj.points) return null;
  const key = keyOf(obj, method);
  const hit = cache.get(key);
  if (hit) {
    lastByName.set(name, hit);
    return hit;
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
  lanes
    .get(name)
    .run(key, body)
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

// The curve reader: what the tablet's pen and function switches did to the series of
// points. Clicking adds a point of the current kind after the selected one; the switch
// then moves on as an operator's hand would (after a start comes a smooth point, after an
// end the next stroke's start). Every edit is one undoable change.

import { say } from "./messages.js";
import { store } from "./store.js";
import { round2 } from "./util.js";

const NEXT_KIND = { start: "smooth", end: "start" };

/** A drawing to draw in: the target, or a new key drawing when there is none. */
export function ensureTarget(doc) {
  if (store.target()) return store.target();
  const name = store.freshName("key 1");
  doc.drawings = doc.drawings || {};
  const style = Object.keys(doc.styles || {})[0];
  doc.drawings[name] = style ? { points: [], style } : { points: [] };
  store.sel.target = { type: "drawing", name };
  return doc.drawings[name];
}

/** `row`, placed at `at` inside a stroke whose points carry line weights (a pen's), with the
 * weight of its neighbours in the stroke (their mean), so that the line does not jump to the
 * style's width there; as it is elsewhere. */
function withWeight(rows, at, row) {
  const before = rows[at - 1];
  if (row[2] === "start" || !before || before[2] === "end" || before.length < 4) return row;
  const after = rows[at];
  const next = after && after[2] !== "start" && after.length > 3 ? after[3] : before[3];
  return [...row, Math.round(500 * (before[3] + next)) / 1000];
}

export function addPoint(x, y) {
  const kind = store.kind;
  store.change(`add a ${kind} point`, (doc) => {
    const t = ensureTarget(doc);
    const at = Math.min(store.sel.point + 1, t.points.length);
    t.points.splice(at, 0, withWeight(t.points, at, [round2(x), round2(y), kind]));
    shiftClosed(t, at);
    store.sel.point = at;
  });
  if (NEXT_KIND[kind]) store.setKind(NEXT_KIND[kind]);
  store.emit("sel");
}

/** Keep closed-stroke indices meaningful after an insertion (strokes are counted by starts). */
function shiftClosed(t, at) {
  if (!t.closed || !t.closed.length || t.points[at][2] !== "start") return;
  const before = t.points.slice(0, at).filter((r) => r[2] === "start").length;
  t.closed = t.closed.map((s) => (s >= before ? s + 1 : s));
}

export function deleteSelected() {
  const i = store.sel.point;
  const pts = store.targetPoints();
  if (!pts || i < 0 || i >= pts.length) return false;
  store.change("delete a point", () => {
    pts.splice(i, 1);
    store.sel.point = Math.min(i, pts.length) - 1;
    if (store.sel.point < 0 && pts.length) store.sel.point = 0;
  });
  store.emit("sel");
  return true;
}

/** Set the kind of the selected point (pressing a switch with a point selected and Shift). */
export function setSelectedKind(kind) {
  const i = store.sel.point;
  const pts = store.targetPoints();
  if (!pts || i < 0) return;
  store.change(`make point ${i} ${kind}`, () => {
    pts[i][2] = kind;
  });
}

export function beginMove(i) {
  store.select({ point: i });
  store.beginGesture(`move point ${i}`);
}

export function moveTo(i, x, y) {
  const pts = store.targetPoints();
  if (!pts || !pts[i]) return;
  store.moveGesture(() => {
    pts[i][0] = round2(x);
    pts[i][1] = round2(y);
  });
}

export function endMove() {
  store.endGesture();
}

/** Nudge the selected point by (dx, dy) scene pixels (arrow keys). */
export function nudge(dx, dy) {
  const i = store.sel.point;
  const pts = store.targetPoints();
  if (!pts || !pts[i]) return;
  store.change(
    `move point ${i}`,
    () => {
      pts[i][0] = round2(pts[i][0] + dx);
      pts[i][1] = round2(pts[i][1] + dy);
    },
    { pointsOnly: true },
  );
}

/** The stroke (index) holding point i: strokes are counted by their starts. */
export function strokeOf(rows, i) {
  let s = -1;
  for (let k = 0; k <= i && k < rows.length; k++) if (rows[k][2] === "start") s++;
  return s;
}

export function toggleClosed() {
  const t = store.target();
  const i = store.sel.point;
  if (!t || store.sel.target.type !== "drawing" || i < 0) return;
  const s = strokeOf(t.points, i);
  if (s < 0) return;
  const idx = t.points.map((_, k) => k).filter((k) => strokeOf(t.points, k) === s);
  const closing = !(t.closed || []).includes(s);
  if (closing && idx.length < 3) {
    say("edit", { level: "warn", text: `A closed stroke needs at least 3 points; stroke ${s} has ${idx.length}.` });
    return;
  }
  store.change(`${closing ? "close" : "open"} stroke ${s}`, () => {
    const closed = new Set(t.closed || []);
    if (closed.has(s)) closed.delete(s);
    else closed.add(s);
    t.closed = [...closed].sort((a, b) => a - b);
    // Closing makes the stroke whole by itself: its last point ends it.
    if (closing) t.points[idx.at(-1)][2] = "end";
  });
  if (closing && store.kind !== "start") store.setKind("start");
}

/** A click while picking representative points or a part's range. */
export function pickPoint(i) {
  const pick = store.pick;
  const shot = store.shot;
  if (!pick || !shot || !shot.parts || !shot.parts[pick.part]) return;
  const part = shot.parts[pick.part];
  if (pick.what === "range" && pick.first === undefined) {
    store.setPick({ ...pick, first: i });
    return;
  }
  store.change(`set part ${pick.part}'s ${pick.what}`, () => {
    if (pick.what === "range") {
      part.first = Math.min(pick.first, i);
      part.last = Math.max(pick.first, i);
    } else {
      part[pick.what] = i;
    }
  });
  store.setPick(null);
}

// The autosave journal of this tab's file: written at every edit, as a patch of what
// changed since the version the server acknowledged (the first patch starts from the file
// as loaded), the whole document only when the server has no version to patch. One request
// is in flight at a time; the edits made meanwhile go in the next one. A kill therefore
// loses at most the edits of the request in flight.

import { ApiError, Latest, connection, patch, put } from "./api.js";
import { store } from "./store.js";

const TOUCH_EVERY = 10000; // ms: a page with unsaved edits tells the server it is still open

const isObject = (v) => v !== null && typeof v === "object" && !Array.isArray(v);

/** The operations that make `a` into `b` (JSON values), appended to `ops`: ["set", path,
 * value], ["del", path], ["splice", path, start, count, items] (see the server's
 * journal.apply_patch). Lists of the same length are compared item by item; otherwise the
 * changed middle, between the common beginning and end, is spliced. */
export function diff(a, b, path = [], ops = []) {
  if (a === b) return ops;
  if (Array.isArray(a) && Array.isArray(b)) {
    if (a.length === b.length) {
      // Most items are the same (a drawing's rows after a nudge): they are compared in place,
      // and only a changed one is walked into (its path made), so a 20,000-row drawing costs
      // comparisons, not 20,000 paths and calls.
      for (let i = 0; i < a.length; i++) {
        const x = a[i];
        const y = b[i];
        if (x === y || (Array.isArray(x) && Array.isArray(y) && sameRow(x, y))) continue;
        diff(x, y, [...path, i], ops);
      }
      return ops;
    }
    let p = 0;
    const n = Math.min(a.length, b.length);
    while (p < n && same(a[p], b[p])) p++;
    let s = 0;
    while (s < n - p && same(a[a.length - 1 - s], b[b.length - 1 - s])) s++;
    ops.push(["splice", path, p, a.length - p - s, b.slice(p, b.length - s)]);
    return ops;
  }
  if (isObject(a) && isObject(b)) {
    for (const k of Object.keys(a)) if (!(k in b)) ops.push(["del", [...path, k]]);
    for (const k of Object.keys(b)) {
      if (k in a) diff(a[k], b[k], [...path, k], ops);
      else ops.push(["set", [...path, k], b[k]]);
    }
    return ops;
  }
  ops.push(["set", path, b]);
  return ops;
}

/** Two arrays of the same primitives (a drawing's [x, y, kind] rows), compared in place. */
function sameRow(a, b) {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) {
    const x = a[i];
    if (x !== b[i] || (x !== null && typeof x === "object")) return false;
  }
  return true;
}

function same(a, b) {
  if (a === b) return true;
  if (Array.isArray(a) && Array.isArray(b)) return a.length === b.length && a.every((v, i) => same(v, b[i]));
  if (isObject(a) && isObject(b)) {
    const ka = Object.keys(a);
    return ka.length === Object.keys(b).length && ka.every((k) => k in b && same(a[k], b[k]));
  }
  return false;
}

/** `ops` applied to `doc` (the page's copy of what the server holds); returns the result. */
export function applyOps(doc, ops) {
  for (const op of ops) {
    const [kind, path] = op;
    if (kind === "set" && !path.length) {
      doc = structuredClone(op[2]);
      continue;
    }
    let node = doc;
    const last = kind === "splice" ? path.length : path.length - 1;
    for (let i = 0; i < last; i++) node = node[path[i]];
    if (kind === "splice") node.splice(op[2], op[3], ...structuredClone(op[4]));
    else if (kind === "set") node[path.at(-1)] = structuredClone(op[2]);
    else delete node[path.at(-1)];
  }
  return doc;
}

class Journal {
  constructor() {
    this.tab = null;
    this.base = null; // {path, revision, seq, doc}: what the server holds (doc null: the file)
    this.seq = 0;
    this.version = 0; // the store's version last journaled
    this.at = null; // Date of the last journal write
    this.sent = []; // [kind, bytes] of every request (read by the tests)
    /** @type {(answer: any) => void} */
    this.onWritten = () => {};
    this.lane = new Latest(() => this._write());
    this.timer = null;
  }

  mount(tab) {
    this.tab = tab;
    this.timer = setInterval(() => {
      if (store.dirty && this.version === store.version && connection.online) this.write();
    }, TOUCH_EVERY);
  }

  /** A document was loaded from its file (`fromFile`) or from elsewhere (the journal, the
   * example): the next write patches the file as loaded, or sends the whole document. */
  loaded({ fromFile }) {
    this.base = fromFile && store.path && store.revision
      ? { path: store.path, revision: store.revision, seq: null, doc: structuredClone(store.doc) }
      : null;
    this.version = store.version;
  }

  /** After a save: the server removed this tab's journal of the file. */
  saved() {
    this.base = { path: store.path, revision: store.revision, seq: null, doc: structuredClone(store.doc) };
    this.version = store.version;
  }

  /** Journal the document now (or, while a write is in flight, right after it). */
  write() {
    return this.lane.run().catch(() => {});
  }

  async _write() {
    if (!store.dirty) return;
    const version = store.version;
    const doc = store.doc;
    const head = { path: store.path, tab: this.tab, revision: store.revision };
    let r = null;
    const b = this.base;
    if (b && b.path === store.path && b.revision === store.revision) {
      const ops = diff(b.doc, doc);
      // No change since the server's version: the page only says it is still open.
      const seq = ops.length || b.seq === null ? ++this.seq : b.seq;
      const body = JSON.stringify({ ...head, base: b.seq, seq, ops });
      const sent = JSON.parse(body).ops; // as sent: the document may change meanwhile
      try {
        this.sent.push(["patch", body.length]);
        r = await patch("/api/journal", body);
        b.doc = applyOps(b.doc, sent);
        b.seq = seq;
      } catch (e) {
        if (!(e instanceof ApiError) || e.status === 0) throw e;
        r = null; // not the version the server holds: send the whole document
      }
    }
    if (!r) {
      const seq = ++this.seq;
      const body = JSON.stringify({ ...head, seq, doc });
      const copy = structuredClone(doc);
      this.sent.push(["put", body.length]);
      r = await put("/api/journal", body);
      this.base = { path: head.path, revision: head.revision, seq, doc: copy };
    }
    this.version = version;
    this.at = new Date(r.saved_at * 1000);
    this.onWritten(r);
  }
}

export const journal = new Journal();

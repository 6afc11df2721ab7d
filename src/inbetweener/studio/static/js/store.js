// The studio's state: the scene document being edited, what is selected, and the undo
// history. Every edit goes through `change` (or a gesture: begin, move…, end), so every
// edit can be undone, and every module hears about it through `on("doc")`.

import { Emitter } from "./events.js";
import { clone, freshName } from "./util.js";

const MAX_UNDO = 300;

class Store extends Emitter {
  constructor() {
    super();
    this.doc = null;
    this.version = 0; // increases with every change of the document
    this.path = null; // the scene file, relative to the folder; null: not saved yet
    this.revision = null; // the file's revision when it was loaded or saved
    this.savedVersion = 0;
    this.session = {};
    this.sel = { layer: 0, shot: 0, target: null, point: -1, points: [] };
    this.kind = "start"; // the current function switch
    this.mode = "edit"; // edit | preview
    this.tool = "points"; // points (the curve reader, a click per point) | pen (freehand) | select
    this.frame = 0;
    this.pick = null; // {what: "tip"|"base"|"range", part, first?} while picking points
    this.undoStack = [];
    this.redoStack = [];
    this._gesture = null;
    this._json = null; // the document as JSON after the last change (null: not known)
  }

  /** Load a document (from a file, the example, or the journal): history starts anew. */
  load(doc, { path = this.path, revision = this.revision, dirty = false } = {}) {
    this.doc = doc;
    this._json = null;
    this.path = path;
    this.revision = revision;
    this.undoStack = [];
    this.redoStack = [];
    this.version++;
    this.savedVersion = dirty ? -1 : this.version;
    this.sel = { layer: 0, shot: 0, target: null, point: -1, points: [] };
    this.fixSelection();
    this.frame = 0;
    this.emit("doc", { loaded: true });
    this.emit("sel");
  }

  get dirty() {
    return this.version !== this.savedVersion;
  }

  markSaved(path, revision) {
    this.path = path;
    this.revision = revision;
    this.savedVersion = this.version;
    this.emit("saved");
  }

  /** The document as JSON (the undo history's form), kept from the last change: an edit
   * serialises the document once, not before and after. */
  json() {
    if (this._json === null) this._json = JSON.stringify(this.doc);
    return this._json;
  }

  /** One undoable edit: `fn(doc)` changes the document in place. `pointsOnly`: it only
   * moved points (the panels, which show no coordinates, need not be redrawn). */
  change(label, fn, { pointsOnly = false } = {}) {
    const before = this.json();
    const result = fn(this.doc);
    const after = JSON.stringify(this.doc);
    if (after === before) return result;
    this._json = after;
    this._push(before, label);
    this.version++;
    this.fixSelection();
    this.emit("doc", { label, pointsOnly });
    return result;
  }

  /** A drag: many small changes, one undo step. */
  beginGesture(label) {
    this._gesture = { before: this.json(), label };
  }
  moveGesture(fn) {
    fn(this.doc);
    this._json = null;
    this.version++;
    this.emit("doc", { live: true });
  }
  endGesture() {
    if (!this._gesture) return;
    const { before, label } = this._gesture;
    this._gesture = null;
    if (this.json() !== before) this._push(before, label);
    this.emit("doc", { label, endOfGesture: true });
  }

  _push(before, label) {
    this.undoStack.push({ doc: before, label, sel: clone(this.sel) });
    if (this.undoStack.length > MAX_UNDO) this.undoStack.shift();
    this.redoStack = [];
  }

  undo() {
    const step = this.undoStack.pop();
    if (!step) return false;
    this.redoStack.push({ doc: this.json(), label: step.label, sel: clone(this.sel) });
    this._restore(step);
    return step.label;
  }

  redo() {
    const step = this.redoStack.pop();
    if (!step) return false;
    this.undoStack.push({ doc: this.json(), label: step.label, sel: clone(this.sel) });
    this._restore(step);
    return step.label;
  }

  _restore(step) {
    this.doc = JSON.parse(step.doc);
    this._json = step.doc;
    this.sel = step.sel;
    this.version++;
    this.fixSelection();
    this.emit("doc", { label: step.label, undo: true });
    this.emit("sel");
  }

  // -- selection -------------------------------------------------------------------
  select(patch) {
    const t = this.sel.target;
    const other = patch.target && (patch.target.type !== t?.type || patch.target.name !== t?.name);
    if (other && !patch.points) patch = { ...patch, points: [] }; // a selection is of one key
    Object.assign(this.sel, patch);
    this.fixSelection();
    this.emit("sel");
  }

  setKind(kind) {
    this.kind = kind;
    this.emit("kind");
  }

  setTool(tool) {
    if (this.tool === tool) return;
    this.tool = tool;
    this.emit("tool");
  }

  setMode(mode) {
    if (this.mode === mode) return;
    this.mode = mode;
    this.emit("mode");
  }

  setFrame(frame) {
    this.frame = Math.max(0, frame | 0);
    this.emit("frame");
  }

  setPick(pick) {
    this.pick = pick;
    this.emit("pick");
  }

  /** Keep the selection pointing at things that exist. */
  fixSelection() {
    const d = this.doc;
    if (!d) return;
    const layers = d.layers || [];
    const s = this.sel;
    s.layer = Math.min(Math.max(0, s.layer), Math.max(0, layers.length - 1));
    const shots = layers[s.layer]?.shots || [];
    s.shot = Math.min(Math.max(0, s.shot), Math.max(0, shots.length - 1));
    const t = s.target;
    const exists = t && (t.type === "drawing" ? d.drawings?.[t.name] : d.paths?.[t.name]);
    if (!exists) {
      const shot = shots[s.shot];
      const first = shot && (shot.keys?.[0] || shot.drawing || shot.features);
      const name = first && d.drawings?.[first] ? first : Object.keys(d.drawings || {})[0];
      s.target = name ? { type: "drawing", name } : null;
    }
    const pts = this.targetPoints();
    if (!pts || s.point >= pts.length) s.point = pts ? pts.length - 1 : -1;
    const n = pts ? pts.length : 0;
    if (!Array.isArray(s.points)) s.points = [];
    else if (s.points.some((i) => i >= n)) s.points = s.points.filter((i) => i < n);
  }

  // -- what is being edited ----------------------------------------------------------
  get layer() {
    return this.doc?.layers?.[this.sel.layer];
  }
  get shot() {
    return this.layer?.shots?.[this.sel.shot];
  }
  /** The drawing or path being edited (its JSON object), or undefined. */
  target() {
    const t = this.sel.target;
    if (!t || !this.doc) return undefined;
    return t.type === "drawing" ? this.doc.drawings?.[t.name] : this.doc.paths?.[t.name];
  }
  targetPoints() {
    return this.target()?.points;
  }
  /** The scene's curve generator: its own, else the model's default (the server's). */
  sceneMethod() {
    return this.doc?.curve || this.session.default_curve;
  }
  /** The curve generator of the target: its style's, the path's, else the scene's. */
  targetMethod() {
    const t = this.target();
    if (!t) return this.sceneMethod();
    if (this.sel.target.type === "path") return t.curve || this.sceneMethod();
    const style = t.style && this.doc.styles?.[t.style];
    return style?.curve || this.sceneMethod();
  }

  freshName(base, kind = "drawings") {
    return freshName(base, Object.keys(this.doc[kind] || {}));
  }
}

export const store = new Store();

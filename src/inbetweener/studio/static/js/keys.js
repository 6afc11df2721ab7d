// Keyboard shortcuts (shown in the help dialog and in each button's title).

import { files } from "./files.js";
import { duplicateDrawing } from "./panels.js";
import * as reader from "./reader.js";
import * as select from "./select.js";
import { stage } from "./stage.js";
import { store } from "./store.js";
import { timeline } from "./timeline.js";
import { $ } from "./util.js";

const SWITCH = { 1: "start", 2: "smooth", 3: "corner", 4: "end", s: "start", o: "smooth", c: "corner", e: "end" };
const SHIFTED = { "!": "start", "@": "smooth", "#": "corner", $: "end" };

export function toggleMode() {
  store.setMode(store.mode === "edit" ? "preview" : "edit");
}

export function undo() {
  if (store.undo()) stage.invalidate();
}

export function redo() {
  if (store.redo()) stage.invalidate();
}

export function mountKeys() {
  document.addEventListener("keydown", (e) => {
    const el = e.target;
    const field = el instanceof HTMLInputElement || el instanceof HTMLSelectElement || el instanceof HTMLTextAreaElement;
    const typing = field && !(el instanceof HTMLInputElement && (el.type === "checkbox" || el.type === "range"));
    if (typing || document.querySelector("dialog[open]")) return;
    const mod = e.ctrlKey || e.metaKey;
    const k = e.key.toLowerCase();
    if (mod && k === "z") return e.preventDefault(), e.shiftKey ? redo() : undo();
    if (mod && k === "y") return e.preventDefault(), redo();
    if (mod && k === "s") return e.preventDefault(), files.save();
    if (mod && k === "a" && store.mode === "edit") return e.preventDefault(), select.selectAll();
    if (mod && k === "c" && store.mode === "edit") return select.copy() && e.preventDefault();
    if (mod && k === "v" && store.mode === "edit") return select.paste() && e.preventDefault();
    if (mod || e.altKey) return;
    // A slider or a checkbox has the focus: its own keys (arrows, space), no shortcut.
    if (field) return;
    if (e.key === " ") {
      e.preventDefault();
      if (store.mode === "preview") timeline.toggle();
      else stage.spaceDown = true;
      return;
    }
    if (e.key === "Tab") return e.preventDefault(), toggleMode();
    if (e.key === "ArrowRight" && store.mode === "preview") return e.preventDefault(), timeline.step(1);
    if (e.key === "ArrowLeft" && store.mode === "preview") return e.preventDefault(), timeline.step(-1);
    if (e.key === "Home") return timeline.go(0);
    if (e.key === "," || e.key === ".") return timeline.step(e.key === "." ? 1 : -1); // in either mode
    if (e.key.startsWith("Arrow") && store.mode === "edit") {
      e.preventDefault();
      const d = e.shiftKey ? 10 : 1;
      const [dx, dy] = { ArrowLeft: [-d, 0], ArrowRight: [d, 0], ArrowUp: [0, -d], ArrowDown: [0, d] }[e.key];
      if (select.box()) return select.moveBy(dx, dy);
      return reader.nudge(dx, dy);
    }
    if (e.shiftKey && SHIFTED[e.key]) return reader.setSelectedKind(SHIFTED[e.key]);
    if (e.shiftKey && /^Digit[1-4]$/.test(e.code)) return reader.setSelectedKind(SWITCH[e.code.slice(5)]);
    if (SWITCH[k]) return store.setKind(SWITCH[k]);
    if (e.key === "Delete" || e.key === "Backspace") return e.preventDefault(), reader.deleteSelected();
    if (e.key === "Escape") return store.setPick(null), store.select({ point: -1, points: [] });
    if (store.mode === "edit" && select.box()) {
      if (k === "r") return select.rotateBy(e.shiftKey ? -15 : 15);
      if (k === "h") return select.flip(!e.shiftKey);
      if (e.key === ">") return select.scaleBy(1.1);
      if (e.key === "<") return select.scaleBy(1 / 1.1);
    }
    if (e.key === "[" || e.key === "]") {
      const n = store.targetPoints()?.length || 0;
      if (n) store.select({ point: (store.sel.point + (e.key === "]" ? 1 : -1) + n) % n });
      return stage.invalidate();
    }
    if (k === "f") return store.setTool("pen");
    if (k === "v") return store.setTool("select");
    if (k === "p") return store.setTool("points");
    if (k === "l") return reader.toggleClosed();
    if (k === "d") return duplicateDrawing();
    if (k === "g") return $("#grid").click();
    if (e.key === "K" && e.shiftKey) return $("#onion-fix").click();
    if (k === "k") return $("#onion").click();
    if (k === "0") return stage.fit();
    if (e.key === "+" || e.key === "=") return stage.zoomBy(1.25);
    if (e.key === "-") return stage.zoomBy(0.8);
    if (e.key === "?") return $("#help-dialog").showModal();
  });
  document.addEventListener("keyup", (e) => {
    if (e.key === " ") stage.spaceDown = false;
  });
}

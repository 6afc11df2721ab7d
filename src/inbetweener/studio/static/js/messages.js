// Messages in the page: what the core refuses, where (the JSON path of the scene, shown and
// selected), with a remedy when there is one (align keys that do not correspond; show the
// paths whose representative points meet). Messages of one source replace each other.

import { store } from "./store.js";
import { $, h, whereText } from "./util.js";

const shown = new Map(); // source -> element

export function say(source, { text, level = "error", where = "", actions = [] }) {
  clear(source);
  const el = h(
    "div",
    { class: `message ${level}`, role: level === "error" ? "alert" : "status", dataset: { source } },
    where ? h("span", { class: "where" }, where) : null,
    h("span", { class: "text" }, text),
    actions.map((a) => h("button", { onclick: a.run, id: a.id }, a.label)),
    h("button", { class: "icon", title: "Dismiss", onclick: () => clear(source) }, "×"),
  );
  $("#messages").append(el);
  shown.set(source, el);
  return el;
}

/** Clear the message of `source` if it is only information (a hint or a report that an
 * edit made untrue), not a warning or an error. */
export function clearInfo(source) {
  if (shown.get(source)?.classList.contains("info")) clear(source);
}

export function clear(source) {
  const el = shown.get(source);
  if (el) el.remove();
  shown.delete(source);
}

/** Select what a located error names: the layer, the shot, the drawing, the part. */
export function goTo(loc) {
  if (!Array.isArray(loc) || loc[0] !== "layers" || typeof loc[1] !== "number") return;
  const patch = { layer: loc[1] };
  if (loc[2] === "shots" && typeof loc[3] === "number") patch.shot = loc[3];
  store.select(patch);
  const field = loc.slice(4).filter((k) => typeof k === "string").join(".");
  const part = loc[4] === "parts" && typeof loc[5] === "number" ? loc[5] : null;
  requestAnimationFrame(() => {
    const sel = part !== null ? `[data-part="${part}"]` : field ? `[data-field="${loc[4]}"]` : "#shot-panel";
    const el = /** @type {HTMLElement | null} */ (document.querySelector(sel) || document.querySelector("#shot-panel"));
    if (el) {
      el.classList.remove("flash");
      void el.offsetWidth;
      el.classList.add("flash");
      el.scrollIntoView({ block: "nearest" });
    }
  });
}

/** Show the core's error (from the preview) with its place and remedies. */
export function coreError(err, remedies) {
  if (!err) {
    clear("core");
    return;
  }
  const actions = [];
  if (err.loc && err.loc.length) actions.push({ label: "Show", run: () => goTo(err.loc), id: "error-show" });
  if (err.kind === "mismatch" && remedies.align) actions.push({ label: "Align the keys…", run: () => remedies.align(err), id: "error-align" });
  if (err.kind === "zero_vector" && remedies.paths) actions.push({ label: "Show the paths", run: () => remedies.paths(err), id: "error-paths" });
  say("core", { text: err.message, where: err.where || whereText(err.loc), actions });
}

// The ink of the key being edited: its style's width and tapered ends (the line weight
// along every stroke: over that fraction of its length a stroke grows from nothing at its
// start, or falls to nothing at its end; see style.py). Styles are shared by name, so the
// keys of a shot that use one style keep one taper, and their inbetweens with them.

import { store } from "./store.js";
import { $, h } from "./util.js";

const DEFAULT_WIDTH = 2; // style.py's

/** A number from `input` within lo…hi, or null with the reason shown beside it. */
function checkedNumber(input, { min, max, what }) {
  const raw = input.value.trim();
  const v = Number(raw);
  let why = "";
  if (raw === "" || !Number.isFinite(v)) why = `${what}: give a number`;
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

/** Change the edited drawing's style (made, named "ink", if it has none). */
function setStyle(what, field, value) {
  const t = store.sel.target;
  if (t?.type !== "drawing") return;
  store.change(what, (doc) => {
    const d = doc.drawings[t.name];
    doc.styles = doc.styles || {};
    if (!d.style || !doc.styles[d.style]) {
      d.style = store.freshName("ink", "styles");
      doc.styles[d.style] = {};
    }
    const st = doc.styles[d.style];
    if (value === 0 && field !== "width") delete st[field];
    else st[field] = value;
  });
}

export function renderStyleEditor() {
  const box = $("#drawing-style");
  const t = store.sel.target;
  const d = t?.type === "drawing" ? store.doc.drawings?.[t.name] : null;
  if (!d) return box.replaceChildren();
  const st = (d.style && store.doc.styles?.[d.style]) || {};
  const percent = (field, label, title) =>
    h(
      "label",
      { title },
      label,
      h("input", {
        type: "number",
        id: `style-${field.replace("_", "-")}`,
        min: 0,
        max: 100,
        step: 5,
        value: Math.round(100 * (st[field] || 0)),
        onchange: (e) => {
          const v = checkedNumber(e.target, { min: 0, max: 100, what: label });
          if (v !== null) setStyle(`taper the ${field === "taper_start" ? "starts" : "ends"}`, field, v / 100);
        },
      }),
    );
  box.replaceChildren(
    h("div", { class: "meta" }, `Ink: ${d.style || "the scene's default"}`),
    h(
      "label",
      { title: "Line width in pixels (the pen's pressure varies it along a stroke)" },
      "Width",
      h("input", {
        type: "number",
        id: "style-width",
        min: 0,
        max: 1000,
        step: 0.5,
        value: st.width ?? DEFAULT_WIDTH,
        onchange: (e) => {
          const v = checkedNumber(e.target, { min: 0, max: 1000, what: "Width" });
          if (v !== null) setStyle("change the line width", "width", v);
        },
      }),
    ),
    percent("taper_start", "Taper start %", "Tapered starts: over this share of each stroke's length its width grows from nothing"),
    percent("taper_end", "Taper end %", "Tapered ends: over this share of each stroke's length its width falls to nothing"),
  );
}

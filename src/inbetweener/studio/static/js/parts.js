// Parts of a shot (SPEC 4, "several moving parts"): a range of points, its representative
// points (tip and base, picked by clicking them), and their motion paths, drawn as
// typed-point curves like any drawing.

import { editTarget } from "./panels.js";
import { store } from "./store.js";
import { h } from "./util.js";

function keyNames(shot) {
  return shot.keys || (shot.drawing ? [shot.drawing] : []);
}

function pointOf(doc, drawing, index) {
  const row = doc.drawings[drawing]?.points?.[index];
  return row ? [row[0], row[1]] : null;
}

/**
 * Straight paths for a part's tip or base, one per transition, from where the point is in
 * one key to where it is in the next (Type II: a short move to the right): the animator
 * then bends them by adding points.
 */
export function makePaths(doc, shot, k, which, layerName) {
  const part = shot.parts[k];
  const index = which === "tip" ? (typeof part.tip === "number" ? part.tip : part.first) : typeof part.base === "number" ? part.base : part.last;
  const keys = keyNames(shot);
  const names = [];
  const transitions = shot.kind === "type1" ? keys.length - 1 : 1;
  doc.paths = doc.paths || {};
  for (let t = 0; t < transitions; t++) {
    const a = pointOf(doc, keys[t], index) || [100, 100];
    const b = shot.kind === "type1" ? pointOf(doc, keys[t + 1], index) || a : [a[0] + 120, a[1]];
    const name = store.freshName(`${layerName} ${which}${shot.parts.length > 1 ? k + 1 : ""}${transitions > 1 ? `.${t + 1}` : ""}`, "paths");
    doc.paths[name] = { points: [[a[0], a[1], "start"], [b[0], b[1], "end"]] };
    names.push(name);
  }
  part[`${which}_path`] = names.length === 1 ? names[0] : names;
  return names[0];
}

/** A part over a whole key drawing, with its two paths. */
export function addPart(shot) {
  const layerName = store.layer.name;
  let first = null;
  store.change("add a part", (doc) => {
    const key = keyNames(shot)[0];
    const n = doc.drawings[key]?.points?.length || 2;
    shot.parts = shot.parts || [];
    shot.parts.push({ first: 0, last: Math.max(1, n - 1) });
    const k = shot.parts.length - 1;
    first = makePaths(doc, shot, k, "tip", layerName);
    makePaths(doc, shot, k, "base", layerName);
  });
  return first;
}

function pathSelect(shot, k, which) {
  const part = shot.parts[k];
  const field = `${which}_path`;
  const value = part[field];
  const paths = Object.keys(store.doc.paths || {});
  const list = Array.isArray(value) ? value : [value];
  return h(
    "span",
    { class: "row" },
    list.map((v, t) =>
      h(
        "select",
        {
          "aria-label": `${which} path${list.length > 1 ? ` ${t + 1}` : ""}`,
          onchange: (e) =>
            store.change(`choose part ${k + 1}'s ${which} path`, () => {
              const chosen = e.target.value || undefined;
              if (Array.isArray(part[field])) part[field][t] = chosen;
              else if (chosen) part[field] = chosen;
              else delete part[field];
            }),
        },
        h("option", { value: "" }, part.parent !== undefined ? "follows its parent" : "none"),
        paths.map((p) => h("option", { value: p, selected: p === v }, p)),
      ),
    ),
    h(
      "button",
      {
        class: "pick",
        title: "Edit this path (click to add points between its ends)",
        disabled: !value,
        onclick: () => editTarget("path", list[0]),
      },
      "Edit",
    ),
    h(
      "button",
      {
        class: "pick",
        title: "A new straight path from this point in one key to the next; then bend it",
        onclick: () => {
          let name;
          store.change(`draw part ${k + 1}'s ${which} path`, (doc) => (name = makePaths(doc, shot, k, which, store.layer.name)));
          editTarget("path", name);
        },
      },
      "New",
    ),
  );
}

function pickButton(k, what, label) {
  const on = store.pick && store.pick.part === k && store.pick.what === what;
  return h(
    "button",
    {
      class: `pick ${on ? "on" : ""}`,
      title: what === "range" ? "Click the first point, then the last, in the drawing" : `Click the ${what} point in the drawing`,
      dataset: { pick: `${what}-${k}` },
      onclick: () => {
        const shot = store.shot;
        const key = keyNames(shot)[0];
        if (key && (store.sel.target?.name !== key || store.sel.target.type !== "drawing")) editTarget("drawing", key);
        store.setPick(on ? null : { what, part: k });
      },
    },
    on ? "click a point…" : label,
  );
}

function numberField(shot, k, field, label) {
  const part = shot.parts[k];
  const v = part[field];
  const coords = Array.isArray(v);
  return h(
    "label",
    { dataset: { field } },
    label,
    coords
      ? h("span", { class: "meta" }, `(${v[0]}, ${v[1]})`)
      : h("input", {
          type: "number",
          min: 0,
          value: typeof v === "number" ? v : "",
          placeholder: field === "tip" ? `${part.first}` : field === "base" ? `${part.last}` : "",
          onchange: (e) =>
            store.change(`set part ${k + 1}'s ${field}`, () => {
              if (Number.isFinite(e.target.valueAsNumber)) part[field] = e.target.valueAsNumber | 0;
              else if (field === "tip" || field === "base") delete part[field];
            }),
        }),
  );
}

export function partsEditor(shot) {
  const parts = shot.parts || [];
  return h(
    "div",
    { class: "form", dataset: { field: "parts" } },
    h("h3", {}, "Parts"),
    parts.length ? null : h("p", { class: "hint" }, shot.kind === "type2" ? "A Type II shot moves its drawing by at least one part." : "Without parts the keys are blended point by point."),
    parts.map((p, k) =>
      h(
        "div",
        { class: "part", dataset: { part: k } },
        h(
          "header",
          {},
          h("input", {
            type: "text",
            value: p.name || "",
            placeholder: `part ${k + 1}`,
            "aria-label": "part name",
            onchange: (e) => store.change("name a part", () => (e.target.value ? (p.name = e.target.value) : delete p.name)),
          }),
          h("button", { class: "icon", title: "Remove the part", onclick: () => store.change("remove a part", () => parts.splice(k, 1)) }, "×"),
        ),
        h("div", { class: "row" }, numberField(shot, k, "first", "points"), numberField(shot, k, "last", "to"), pickButton(k, "range", "Pick")),
        h("div", { class: "row" }, numberField(shot, k, "tip", "tip"), pickButton(k, "tip", "Pick")),
        h("div", { class: "row" }, numberField(shot, k, "base", "base"), pickButton(k, "base", "Pick")),
        h("label", { dataset: { field: "tip_path" } }, "tip path", pathSelect(shot, k, "tip")),
        h("label", { dataset: { field: "base_path" } }, "base path", pathSelect(shot, k, "base")),
        parts.length > 1
          ? h(
              "label",
              {},
              "inside part",
              h(
                "select",
                {
                  onchange: (e) =>
                    store.change("nest a part", () => (e.target.value === "" ? delete p.parent : (p.parent = Number(e.target.value)))),
                },
                h("option", { value: "" }, "none"),
                parts.map((q, j) => (j === k ? null : h("option", { value: j, selected: p.parent === j }, q.name || `part ${j + 1}`))),
              ),
            )
          : null,
      ),
    ),
    h(
      "button",
      {
        id: "part-add",
        title: "A part over the whole drawing, with straight paths for its tip and base",
        onclick: () => {
          const first = addPart(shot);
          if (first) editTarget("path", first);
        },
      },
      "+ Part with paths",
    ),
  );
}

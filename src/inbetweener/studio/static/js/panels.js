// The left panels: layers (add, rename, reorder, hide, carry by a part of another layer),
// key drawings (new, rename, duplicate, delete) and motion paths.

import { ask, askName } from "./dialog.js";
import { say } from "./messages.js";
import { store } from "./store.js";
import { renderStyleEditor } from "./styleedit.js";
import { $, checkedInt, clone, h } from "./util.js";

// -- references by name, kept whole through renames ---------------------------------
function eachShot(doc, fn) {
  (doc.layers || []).forEach((layer, l) => (layer.shots || []).forEach((shot, s) => fn(shot, l, s, layer)));
}

function renameDrawing(doc, from, to) {
  doc.drawings[to] = doc.drawings[from];
  delete doc.drawings[from];
  eachShot(doc, (shot) => {
    if (shot.keys) shot.keys = shot.keys.map((k) => (k === from ? to : k));
    if (shot.drawing === from) shot.drawing = to;
    if (shot.features === from) shot.features = to;
  });
}

function renamePath(doc, from, to) {
  doc.paths[to] = doc.paths[from];
  delete doc.paths[from];
  eachShot(doc, (shot) =>
    (shot.parts || []).forEach((p) => {
      for (const f of ["tip_path", "base_path"]) {
        if (p[f] === from) p[f] = to;
        else if (Array.isArray(p[f])) p[f] = p[f].map((n) => (n === from ? to : n));
      }
    }),
  );
}

function usesOf(doc, name) {
  const out = [];
  eachShot(doc, (shot, l, s, layer) => {
    if (shot.keys?.includes(name) || shot.drawing === name || shot.features === name) out.push(`${layer.name}, shot ${s + 1}`);
  });
  return out;
}

// -- layers ----------------------------------------------------------------------------
function renderLayers() {
  const doc = store.doc;
  const list = $("#layers");
  const layers = doc.layers || [];
  const rows = layers.map((layer, k) =>
    h(
      "li",
      {
        class: `${k === store.sel.layer ? "selected" : ""} ${layer.visible === false ? "hidden-layer" : ""}`,
        dataset: { layer: k },
        onclick: () => store.select({ layer: k, shot: 0 }),
        ondblclick: () => renameLayer(k),
      },
      h(
        "button",
        {
          class: "icon",
          title: layer.visible === false ? "Show the layer" : "Hide the layer",
          "aria-label": "visible",
          onclick: (e) => {
            e.stopPropagation();
            store.change(`${layer.visible === false ? "show" : "hide"} layer ${layer.name}`, () => {
              if (layer.visible === false) delete layer.visible;
              else layer.visible = false;
            });
          },
        },
        layer.visible === false ? "◌" : "●",
      ),
      h("span", { class: "name" }, layer.name),
      layer.carried_by ? h("span", { class: "badge", title: "carried by another layer" }, "⚓︎") : null,
      h("span", { class: "meta" }, `${(layer.shots || []).length} shot${(layer.shots || []).length === 1 ? "" : "s"}`),
    ),
  );
  list.replaceChildren(...rows.reverse()); // top layer first, as a stack of cels
  renderLayerDetail();
}

async function renameLayer(k) {
  const layer = store.doc.layers[k];
  const name = await askName("Rename the layer", layer.name);
  if (!name || name === layer.name) return;
  if (store.doc.layers.some((l) => l.name === name)) return say("panel", { text: `a layer is named ${name} already` });
  store.change("rename a layer", (doc) => {
    for (const l of doc.layers) if (l.carried_by?.layer === layer.name) l.carried_by.layer = name;
    layer.name = name;
  });
}

function moveLayer(k, by) {
  const j = k + by;
  if (j < 0 || j >= store.doc.layers.length) return;
  store.change("reorder layers", (doc) => {
    const [l] = doc.layers.splice(k, 1);
    doc.layers.splice(j, 0, l);
  });
  store.select({ layer: j });
}

/** Parts of other layers that can carry this one: "layer › part". */
function carriers(k) {
  const out = [];
  store.doc.layers.forEach((layer, j) => {
    if (j === k) return;
    const seen = new Set();
    for (const shot of layer.shots || [])
      (shot.parts || []).forEach((p, i) => {
        const key = p.name ?? i;
        if (seen.has(key)) return;
        seen.add(key);
        out.push({ layer: layer.name, part: key, label: `${layer.name} › ${p.name || `part ${i + 1}`}` });
      });
  });
  return out;
}

function renderLayerDetail() {
  const k = store.sel.layer;
  const layer = store.doc.layers?.[k];
  const box = $("#layer-detail");
  if (!layer) return box.replaceChildren();
  const options = carriers(k);
  const current = layer.carried_by ? JSON.stringify([layer.carried_by.layer, layer.carried_by.part]) : "";
  box.replaceChildren(
    h(
      "div",
      { class: "row buttons" },
      h("button", { onclick: () => renameLayer(k) }, "Rename"),
      h("button", { title: "Move up (drawn later, on top)", onclick: () => moveLayer(k, 1) }, "▲"),
      h("button", { title: "Move down", onclick: () => moveLayer(k, -1) }, "▼"),
      h("button", { class: "danger", disabled: store.doc.layers.length < 2, onclick: () => deleteLayer(k) }, "Delete"),
    ),
    h(
      "label",
      { title: "Pin this layer on a part of another layer: it moves with that part" },
      "Carried by",
      h(
        "select",
        {
          id: "carried-by",
          onchange: (e) =>
            store.change("carry a layer", () => {
              if (!e.target.value) delete layer.carried_by;
              else {
                const [l, part] = JSON.parse(e.target.value);
                layer.carried_by = { layer: l, part };
              }
            }),
        },
        h("option", { value: "" }, "nothing"),
        options.map((o) => {
          const v = JSON.stringify([o.layer, o.part]);
          return h("option", { value: v, selected: v === current }, o.label);
        }),
      ),
    ),
    h(
      "label",
      {},
      "Starts at frame",
      h("input", {
        type: "number",
        min: 0,
        value: typeof layer.start === "number" ? layer.start : 0,
        onchange: (e) => {
          const n = checkedInt(e.target, { min: 0, max: store.session.limits?.max_frames ?? 100000, what: "start" });
          if (n !== null) store.change("move a layer in time", () => (layer.start = n));
        },
      }),
    ),
    h(
      "label",
      {},
      "Opacity",
      h("input", {
        type: "range",
        min: 0,
        max: 1,
        step: 0.05,
        value: layer.opacity ?? 1,
        onchange: (e) => store.change("change a layer's opacity", () => (layer.opacity = Number(e.target.value))),
      }),
    ),
  );
}

function addLayer() {
  const names = store.doc.layers.map((l) => l.name);
  let n = names.length + 1;
  while (names.includes(`layer ${n}`)) n++;
  const name = `layer ${n}`;
  store.change("add a layer", (doc) => {
    const drawing = store.freshName(`${name} key`);
    doc.drawings[drawing] = { points: [], style: Object.keys(doc.styles || {})[0] };
    doc.layers.push({ name, shots: [{ kind: "hold", drawing, frames: 1 }] });
    store.sel.target = { type: "drawing", name: drawing };
  });
  store.select({ layer: store.doc.layers.length - 1, shot: 0, point: -1 });
}

async function deleteLayer(k) {
  const layer = store.doc.layers[k];
  const r = await ask({
    title: `Delete the layer ${layer.name}?`,
    text: "Its drawings and paths stay in the scene.",
    choices: [
      { label: "Cancel", value: "cancel" },
      { label: "Delete", value: "delete", danger: true },
    ],
  });
  if (!r) return;
  store.change("delete a layer", (doc) => {
    doc.layers.splice(k, 1);
    for (const l of doc.layers) if (l.carried_by?.layer === layer.name) delete l.carried_by;
  });
}

// -- key drawings and paths ---------------------------------------------------------
function keyLetters() {
  const shot = store.shot;
  const out = new Map();
  if (shot?.keys) shot.keys.forEach((k, i) => out.set(k, out.has(k) ? out.get(k) : String.fromCharCode(65 + i)));
  else if (shot?.drawing) out.set(shot.drawing, "A");
  else if (shot?.features) out.set(shot.features, "face");
  return out;
}

function renderDrawings() {
  const doc = store.doc;
  const t = store.sel.target;
  const letters = keyLetters();
  $("#drawings").replaceChildren(
    ...Object.entries(doc.drawings || {}).map(([name, d]) =>
      h(
        "li",
        {
          class: t?.type === "drawing" && t.name === name ? "selected" : "",
          dataset: { drawing: name },
          onclick: () => editTarget("drawing", name),
          ondblclick: () => rename("drawing", name),
        },
        h("span", { class: "name" }, name),
        letters.has(name) ? h("span", { class: "badge key", title: "a key of the selected shot" }, letters.get(name)) : null,
        h("span", { class: "meta" }, `${d.points.length} pt`),
      ),
    ),
  );
  $("#paths").replaceChildren(
    ...Object.entries(doc.paths || {}).map(([name, p]) =>
      h(
        "li",
        {
          class: t?.type === "path" && t.name === name ? "selected" : "",
          dataset: { path: name },
          onclick: () => editTarget("path", name),
          ondblclick: () => rename("path", name),
        },
        h("span", { class: "name" }, name),
        h("span", { class: "meta" }, `${p.points.length} pt`),
      ),
    ),
  );
}

/** Edit a drawing (points are added at its end) or a path (points go between its ends). */
export function editTarget(type, name) {
  const pts = (type === "drawing" ? store.doc.drawings : store.doc.paths)[name].points;
  const path = type === "path" && pts.length >= 2;
  store.select({ target: { type, name }, point: path ? pts.length - 2 : pts.length - 1 });
  if (path) store.setKind("smooth");
  store.setMode("edit");
}

async function rename(type, name = store.sel.target?.name) {
  if (!name) return;
  const kind = type === "drawing" ? "drawings" : "paths";
  const to = await askName(`Rename the ${type === "drawing" ? "key drawing" : "path"}`, name);
  if (!to || to === name) return;
  if (store.doc[kind][to]) return say("panel", { text: `there is a ${type} named ${to} already` });
  store.change(`rename ${name}`, (doc) => (type === "drawing" ? renameDrawing(doc, name, to) : renamePath(doc, name, to)));
  if (store.sel.target?.name === name) store.select({ target: { type, name: to } });
}

async function newDrawing() {
  const name = await askName("New key drawing", store.freshName("key 1"));
  if (!name) return;
  if (store.doc.drawings[name]) return say("panel", { text: `there is a drawing named ${name} already` });
  store.change("new key drawing", (doc) => {
    const style = store.target()?.style || Object.keys(doc.styles || {})[0];
    doc.drawings[name] = style ? { points: [], style } : { points: [] };
  });
  editTarget("drawing", name);
  store.setKind("start");
}

/** A copy of the key drawing: it corresponds to it point by point by construction. */
export function duplicateDrawing() {
  const t = store.sel.target;
  if (!t || t.type !== "drawing") return;
  const name = store.freshName(t.name.match(/ \d+$/) ? t.name : `${t.name} 2`);
  let turned = false;
  store.change("duplicate a key drawing", (doc) => {
    doc.drawings[name] = clone(doc.drawings[t.name]);
    const shot = store.shot;
    if (shot?.kind === "type1" && shot.keys.at(-1) === t.name) shot.keys.push(name);
    else if (shot?.kind === "hold" && shot.drawing === t.name) {
      // The first key and its copy: a Type I shot between them, ready for a path.
      for (const k of Object.keys(shot)) delete shot[k];
      Object.assign(shot, { kind: "type1", keys: [t.name, name], frames: 13, timing: { ease: "in_out", family: "sine" } });
      turned = true;
    }
  });
  editTarget("drawing", name);
  if (turned) say("info", { level: "info", text: `The shot now goes from ${t.name} to ${name} (Type I, 13 frames). Move points of ${name} for the second key.` });
}

async function deleteTarget(type) {
  const t = store.sel.target;
  if (!t || t.type !== type) return;
  const uses = type === "drawing" ? usesOf(store.doc, t.name) : [];
  const r = await ask({
    title: `Delete ${t.name}?`,
    text: uses.length ? `It is used by: ${uses.join("; ")}. Those shots will need another drawing.` : "",
    choices: [
      { label: "Cancel", value: "cancel" },
      { label: "Delete", value: "delete", danger: true },
    ],
  });
  if (!r) return;
  store.change(`delete ${t.name}`, (doc) => delete doc[type === "drawing" ? "drawings" : "paths"][t.name]);
}

function newPath() {
  const c = store.doc.canvas || {};
  const name = store.freshName("path 1", "paths");
  const w = c.width || 640;
  const hgt = c.height || 480;
  store.change("new motion path", (doc) => {
    doc.paths = doc.paths || {};
    doc.paths[name] = { points: [[w * 0.35, hgt / 2, "start"], [w * 0.65, hgt / 2, "end"]] };
  });
  editTarget("path", name);
}

export function mountPanels() {
  $("#layer-add").onclick = addLayer;
  $("#drawing-new").onclick = newDrawing;
  $("#drawing-rename").onclick = () => store.sel.target?.type === "drawing" && rename("drawing");
  $("#drawing-dup").onclick = duplicateDrawing;
  $("#drawing-del").onclick = () => deleteTarget("drawing");
  $("#path-new").onclick = newPath;
  $("#path-rename").onclick = () => store.sel.target?.type === "path" && rename("path");
  $("#path-del").onclick = () => deleteTarget("path");
  const all = () => {
    if (!store.doc) return;
    renderLayers();
    renderDrawings();
    renderStyleEditor();
  };
  store.on("doc", (d) => !d?.live && !d?.pointsOnly && all());
  store.on("sel", all);
}

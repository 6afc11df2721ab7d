// The studio page: wires the modules together and exposes `window.studio` (used by the
// browser tests and the benchmark to read what the page did; nothing is evaluated from it).

import { connection, post } from "./api.js";
import { curvesSettled } from "./curves.js";
import { ask } from "./dialog.js";
import { exporter } from "./exporter.js";
import { files } from "./files.js";
import { journal } from "./journal.js";
import { mountKeys, redo, undo } from "./keys.js";
import { live } from "./live.js";
import { clear, coreError, goTo, say } from "./messages.js";
import { editTarget, mountPanels } from "./panels.js";
import { MAX_FIXED, onion } from "./onion.js";
import { pen } from "./pen.js";
import { preview } from "./preview.js";
import { mountShots } from "./shot.js";
import * as reader from "./reader.js";
import * as select from "./select.js";
import { loadReference, stage } from "./stage.js";
import { store } from "./store.js";
import { timeline } from "./timeline.js";
import { $, $$, h, setChildren, setText } from "./util.js";
import { xsheet } from "./xsheet.js";

function showSwitches() {
  for (const b of $$(".switches button")) b.setAttribute("aria-checked", String(b.dataset.kind === store.kind));
}

function showTool() {
  for (const b of $$(".toolset button")) b.setAttribute("aria-checked", String(b.dataset.tool === store.tool));
  $("#stage").classList.toggle("pen", store.tool === "pen");
}

function showMode() {
  const edit = store.mode === "edit";
  $("#mode-edit").setAttribute("aria-selected", String(edit));
  $("#mode-preview").setAttribute("aria-selected", String(!edit));
  $("#stage").classList.toggle("preview", !edit);
  showTarget();
  if (!edit) preview.ensure();
  stage.invalidate();
}

function showTarget() {
  const el = $("#target-label");
  const t = store.sel.target;
  if (store.mode === "preview") {
    const n = `${preview.count} frames`;
    setChildren(el, `preview ${n}`, "Preview of the scene · ", h("b", {}, n));
    return;
  }
  if (!t) return setChildren(el, "empty", "Click to draw the first key");
  const pts = store.targetPoints() || [];
  const what = `Editing ${t.type === "drawing" ? "key drawing" : "motion path"} `;
  const tail = ` · ${pts.length} points · ${store.targetMethod()}`;
  setChildren(el, JSON.stringify([what, t.name, tail]), what, h("b", { id: "target-name" }, t.name), tail);
}

function showStatus() {
  const el = $("#status");
  const pick = store.pick;
  if (pick) {
    const what = pick.what === "range" ? (pick.first === undefined ? "the first point of the part" : "its last point") : `the ${pick.what} point`;
    setText(el, `Click ${what} (Esc to stop picking)`);
    return;
  }
  const a = stage.targetAnswer;
  setText(el, store.mode === "edit" ? a?.problem || a?.note || "" : "");
}

/** Resample two keys of a shot so that they correspond (what the core asks for). */
async function alignKeys(err) {
  const loc = err.loc || [];
  const layer = store.doc.layers[loc[1]];
  const shot = layer?.shots?.[loc[3]];
  const t = typeof loc[5] === "number" ? loc[5] : 1;
  if (!shot?.keys || t < 1) return goTo(loc);
  const [an, bn] = [shot.keys[t - 1], shot.keys[t]];
  const a = store.doc.drawings[an];
  const b = store.doc.drawings[bn];
  const r = await ask({
    title: "Align the keys?",
    text: `${an} has ${a.points.length} points and ${bn} ${b.points.length}. Resample both along their curves so that they correspond point by point (corners, stroke ends and the parts' points stay where they are)? You can undo it.`,
    choices: [
      { label: "Cancel", value: "cancel" },
      { label: "Align", value: "align", primary: true, id: "align-ok" },
    ],
  });
  if (!r) return;
  const keep = [...new Set((shot.parts || []).flatMap((p) => [p.first, p.last, p.tip, p.base]).filter((v) => typeof v === "number"))];
  try {
    const al = await post("/api/align", { a: a.points, b: b.points, a_closed: a.closed || [], b_closed: b.closed || [], keep });
    store.change(`align ${an} and ${bn}`, () => {
      a.points = al.a;
      b.points = al.b;
      a.closed = al.closed;
      b.closed = [...al.closed];
      for (const p of shot.parts || []) for (const f of ["first", "last", "tip", "base"]) if (typeof p[f] === "number" && p[f] < al.a_index.length) p[f] = al.a_index[p[f]];
    });
    const note = al.kept ? "" : " The parts' points did not fall alike in both keys: check the parts' ranges.";
    say("info", { level: "info", text: `Aligned: ${an} and ${bn} have ${al.a.length} points each.${note}` });
  } catch (e) {
    say("core", { text: e.message, where: `layers[${loc[1]}].shots[${loc[3]}]` });
  }
}

function showPaths(err) {
  goTo(err.loc);
  const shot = store.doc.layers[err.loc?.[1]]?.shots?.[err.loc?.[3]];
  const p = shot?.parts?.[0]?.tip_path;
  const name = Array.isArray(p) ? p[0] : p;
  if (name && store.doc.paths[name]) editTarget("path", name);
}

/** An empty key is a normal state (a new scene, a new key), not an error: say what to do. */
function emptyKey(err) {
  // (A drawing's name may hold spaces: the message names it when the location cannot.)
  const named = /^drawings\.(.+)\.points: list should have at least 1 item/.exec(err?.message || "");
  const loc = err?.loc?.length ? err.loc : named ? ["drawings", named[1], "points"] : [];
  const d = loc[0] === "drawings" && loc[2] === "points" ? store.doc.drawings?.[loc[1]] : null;
  return d && !(d.points || []).length ? loc[1] : null;
}

function onPreview() {
  const err = preview.error;
  const empty = emptyKey(err);
  if (empty) say("core", { level: "info", text: `${empty} is empty: pick a switch and click to place its first point, or draw with the Pen (F).` });
  else coreError(err, { align: alignKeys, paths: showPaths });
  let marked = null;
  if (err && err.point !== null && err.loc?.[0] === "layers") {
    const shot = store.doc.layers[err.loc[1]]?.shots?.[err.loc[3]];
    const name = err.loc[4] === "keys" && typeof err.loc[5] === "number" ? shot?.keys?.[err.loc[5]] : shot?.keys?.[0] || shot?.drawing;
    if (name) marked = { target: name, index: err.point };
  }
  stage.markError(marked);
  stage.drawNow();
  preview.editShown();
  showTarget();
}

async function boot() {
  stage.mount($("#canvas"), $("#hover-tip"));
  mountPanels();
  mountShots();
  timeline.mount();
  xsheet.mount();
  live.mount();
  files.mount();
  exporter.mount();
  mountKeys();
  for (const b of $$(".switches button")) b.onclick = () => store.setKind(b.dataset.kind);
  for (const b of $$(".toolset button")) b.onclick = () => store.setTool(b.dataset.tool);
  pen.onChange(() => setText($("#pen-info"), pen.summary()));
  $("#undo").onclick = undo;
  $("#redo").onclick = redo;
  $("#mode-edit").onclick = () => store.setMode("edit");
  $("#mode-preview").onclick = () => store.setMode("preview");
  $("#help").onclick = () => $("#help-dialog").showModal();
  $("#zoom-fit").onclick = () => stage.fit();
  $("#grid").onchange = (e) => stage.setShown({ grid: e.target.checked });
  $("#onion").onchange = (e) => onion.set({ on: e.target.checked });
  $("#onion-range").onchange = (e) => onion.set({ range: e.target.value });
  $("#onion-opacity").oninput = (e) => onion.set({ opacity: e.target.value });
  $("#onion-fix").onclick = () => {
    if (!onion.toggleFixed(store.path, store.frame)) say("onion", { level: "warn", text: `At most ${MAX_FIXED} fixed onion frames` });
  };
  const showOnion = () => {
    $("#onion").checked = onion.on;
    $("#onion-range").value = String(onion.range);
    $("#onion-opacity").value = String(onion.opacity);
    $("#onion-range").disabled = $("#onion-opacity").disabled = !onion.on;
    const fixed = onion.fixed(store.path);
    const pressed = fixed.includes(store.frame);
    $("#onion-fix").setAttribute("aria-pressed", String(pressed));
    $("#onion-fix").textContent = fixed.length ? `Fix (${fixed.length})` : "Fix";
    $("#onion-fix").title = `${pressed ? "Unfix" : "Fix"} frame ${store.frame + 1} as onion skin: shown always, whatever frame is on screen (Shift+K)${fixed.length ? `; fixed: ${fixed.map((f) => f + 1).join(", ")}` : ""}`;
  };
  onion.onChange(() => {
    showOnion();
    preview.ensure();
    stage.invalidate();
    timeline.render();
  });
  showOnion();
  store.on("frame", showOnion);
  store.on("doc", (d) => !d?.live && !d?.pointsOnly && showOnion()); // (another file's fixed frames)
  $("#show-points").onchange = (e) => stage.setShown({ points: e.target.checked });
  $("#ref-file").onchange = (e) => {
    if (!e.target.files[0]) return;
    loadReference(e.target.files[0]);
    $("#ref-opacity").hidden = false;
  };
  $("#ref-opacity").oninput = (e) => {
    if (stage.reference) stage.reference.opacity = Number(e.target.value);
    stage.invalidate();
  };
  $("#curve").onchange = (e) => store.change("choose the curve generator", (doc) => (doc.curve = e.target.value));

  store.on("kind", showSwitches);
  store.on("tool", showTool);
  store.on("mode", showMode);
  store.on("pick", () => {
    showStatus();
    stage.invalidate();
  });
  store.on("sel", () => {
    showTarget();
    stage.invalidate();
    // Selecting a point or a drawing changes nothing the server draws; another shot needs
    // its ticks. (A needless request would delay the preview of the next edit.)
    if (preview.ticksFor !== preview.shotKey()) preview.update();
  });
  store.on("doc", (d) => {
    if (d?.loaded) {
      stage.view.fitted = false;
      stage.fit();
      $("#curve").replaceChildren(...(store.session.methods || []).map((m) => h("option", { value: m }, m)));
      clear("core");
    }
    const curve = store.sceneMethod();
    if ($("#curve").value !== curve) $("#curve").value = curve;
    if ($("#undo").disabled !== !store.undoStack.length) $("#undo").disabled = !store.undoStack.length;
    if ($("#redo").disabled !== !store.redoStack.length) $("#redo").disabled = !store.redoStack.length;
    showTarget();
    // The preview shows what the server draws: its answer redraws the stage.
    if (store.mode !== "preview") {
      stage.requestCurves();
      stage.invalidate();
    }
    const edited = performance.now();
    curvesSettled().then(() => preview.update(edited)); // the stroke's curve answered first
  });
  connection.on("online", () => {
    preview.update();
    stage.invalidate();
  });
  preview.onChange((what) => (what === "more" ? timeline.render() : onPreview()));
  stage.onDrawn(showStatus);
  showSwitches();
  showTool();
  showMode();
  window.studio = { store, preview, stage, live, timeline, files, reader, journal, connection, pen, select, onion, xsheet, ready: false };
  try {
    await files.start();
  } catch (e) {
    say("load", { text: e.message });
  }
  window.studio.ready = true;
  document.body.dataset.ready = "true";
}

boot();

// The shots of the selected layer and the selected shot's settings: Type I or Type II (or
// a held drawing), its keys, the number of frames, the timing (an easing, or a spacing
// chart of ticks, as animators draw them), and its parts.

import { ask } from "./dialog.js";
import { partsEditor } from "./parts.js";
import { store } from "./store.js";
import { $, checkedInt, h } from "./util.js";

// The shot kinds, from their records on the server (/api/session's shot_kinds): each one's
// label, least frames, whether a shot may switch to and from it, and a new shot's template.
const kinds = () => store.session.shot_kinds || {};
const label = (kind) => kinds()[kind]?.label || kind;

/** A copy of a kind's template with "$drawing" and "$other" put for drawing names. */
function fill(template, names) {
  if (typeof template === "string") return names[template] ?? template;
  if (Array.isArray(template)) return template.map((v) => fill(v, names));
  if (template && typeof template === "object") return Object.fromEntries(Object.entries(template).map(([k, v]) => [k, fill(v, names)]));
  return template;
}

function describe(shot) {
  if (shot.keys) return shot.keys.join(" → ");
  return shot.drawing || shot.features || (typeof shot.figure === "string" ? shot.figure : "figure");
}

function totalFrames(shot) {
  return Array.isArray(shot.frames) ? shot.frames.reduce((a, b) => a + b - 1, 1) : shot.frames;
}

function renderShots() {
  const layer = store.layer;
  const shots = layer?.shots || [];
  $("#shots").replaceChildren(
    ...shots.map((shot, k) =>
      h(
        "li",
        { class: k === store.sel.shot ? "selected" : "", dataset: { shot: k }, onclick: () => store.select({ shot: k }) },
        h("span", { class: "badge" }, label(shot.kind)),
        h("span", { class: "name" }, describe(shot)),
        h("span", { class: "meta" }, `${totalFrames(shot)} fr`),
      ),
    ),
  );
}

async function addShot() {
  const r = await ask({
    title: "Add a shot",
    text: "What does the layer show next?",
    choices: [
      { label: "Cancel", value: "cancel" },
      ...Object.entries(kinds())
        .filter(([, k]) => k.template)
        .map(([name, k]) => ({ label: k.label, value: name, id: `add-${name}` })),
    ],
  });
  if (!r) return;
  const drawings = Object.keys(store.doc.drawings || {});
  const current = store.sel.target?.type === "drawing" ? store.sel.target.name : drawings[0];
  const other = drawings.find((d) => d !== current) || current;
  const made = fill(kinds()[r.value].template, { $drawing: current, $other: other });
  store.change(`add a ${label(r.value)} shot`, () => {
    store.layer.shots.splice(store.sel.shot + 1, 0, made);
  });
  store.select({ shot: store.sel.shot + 1 });
}

function deleteShot() {
  const layer = store.layer;
  if (!layer || layer.shots.length < 2) return;
  store.change("delete a shot", () => layer.shots.splice(store.sel.shot, 1));
}

/** Change a shot's kind, keeping what carries over (its drawing, frames, parts). */
function setKind(shot, kind) {
  if (shot.kind === kind) return;
  store.change(`make the shot ${label(kind)}`, (doc) => {
    const first = shot.keys?.[0] || shot.drawing || Object.keys(doc.drawings)[0];
    const frames = Math.max(2, totalFrames(shot) || 2);
    const parts = (shot.parts || []).map((p) => {
      const q = { ...p };
      if (kind === "type1") for (const f of ["tip", "base"]) if (Array.isArray(q[f])) delete q[f];
      return q;
    });
    for (const k of Object.keys(shot)) delete shot[k];
    if (kind === "hold") Object.assign(shot, { kind, drawing: first, frames: Math.max(1, frames) });
    if (kind === "type2") Object.assign(shot, { kind, drawing: first, frames, parts });
    if (kind === "type1") {
      const other = Object.keys(doc.drawings).find((d) => d !== first) || first;
      Object.assign(shot, { kind, keys: [first, other], frames, parts });
    }
  });
}

function drawingSelect(value, label, onchange, field) {
  return h(
    "label",
    { dataset: { field } },
    label,
    h(
      "select",
      { onchange: (e) => onchange(e.target.value) },
      Object.keys(store.doc.drawings || {}).map((d) => h("option", { value: d, selected: d === value }, d)),
    ),
  );
}

function keysEditor(shot) {
  return h(
    "div",
    { class: "form", dataset: { field: "keys" } },
    h("h3", {}, "Keys"),
    h(
      "div",
      { class: "chips" },
      shot.keys.map((k, i) =>
        h(
          "span",
          { class: "chip", dataset: { key: i } },
          h("b", {}, String.fromCharCode(65 + i)),
          h(
            "select",
            { onchange: (e) => store.change("choose a key", () => (shot.keys[i] = e.target.value)) },
            Object.keys(store.doc.drawings).map((d) => h("option", { value: d, selected: d === k }, d)),
          ),
          shot.keys.length > 2
            ? h("button", { class: "icon", title: "Remove this key", onclick: () => store.change("remove a key", () => {
                shot.keys.splice(i, 1);
                if (Array.isArray(shot.frames)) shot.frames.splice(Math.max(0, i - 1), 1);
              }) }, "×")
            : null,
        ),
      ),
      h("button", {
        class: "pick",
        title: "Chain another key (a → b → c)",
        onclick: () => store.change("add a key", () => {
          shot.keys.push(shot.keys.at(-1));
          if (Array.isArray(shot.frames)) shot.frames.push(shot.frames.at(-1));
        }),
      }, "+ key"),
    ),
    h(
      "label",
      { class: "check", title: "Keys drawn separately (different point counts) are resampled to correspond when the scene loads" },
      h("input", { type: "checkbox", id: "align-on-load", checked: !!shot.align, onchange: (e) => store.change("align on load", () => (e.target.checked ? (shot.align = shot.align || {}) : delete shot.align)) }),
      "Align the keys when loading",
    ),
  );
}

function framesField(shot) {
  const list = Array.isArray(shot.frames);
  const min = kinds()[shot.kind]?.min_frames ?? 1;
  const input = (value, t) =>
    h("input", {
      type: "number",
      min,
      max: store.session.limits?.max_frames ?? 100000,
      value,
      id: t === undefined ? "frames" : undefined,
      "aria-label": t === undefined ? "frames" : `frames of transition ${t + 1}`,
      onchange: (e) => {
        const n = checkedInt(e.target, { min, max: store.session.limits?.max_frames ?? 100000, what: "frames" });
        if (n === null) return;
        store.change("set the number of frames", () => {
          if (t === undefined) shot.frames = n;
          else shot.frames[t] = n;
          if (shot.timing?.spacing) shot.timing = "linear";
        });
      },
    });
  return h(
    "label",
    { dataset: { field: "frames" }, title: "Frames of the shot, both keys included" },
    "Frames",
    list ? h("span", { class: "row" }, shot.frames.map((v, t) => input(v, t))) : input(shot.frames),
  );
}

// -- timing ---------------------------------------------------------------------------
function timingName(timing) {
  if (!timing || timing === "linear") return "linear";
  if (timing === "read_points") return "read_points";
  if (timing.spacing) return "spacing";
  return `ease_${timing.ease}`;
}

function timingEditor(shot) {
  const now = timingName(shot.timing);
  const choose = (v) =>
    store.change("set the timing", () => {
      const family = shot.timing?.family || "sine";
      const m = Math.max(1, (Array.isArray(shot.frames) ? shot.frames[0] : shot.frames) - 1);
      if (v === "linear" || v === "read_points") shot.timing = v;
      else if (v === "spacing") shot.timing = { spacing: Array.from({ length: m + 1 }, (_, j) => Math.round((j / m) * 1000) / 1000) };
      else shot.timing = { ease: v.slice(5), family };
    });
  const families = store.session.ease_families || ["sine"];
  return h(
    "div",
    { class: "form", dataset: { field: "timing" } },
    h(
      "label",
      {},
      "Timing",
      h(
        "select",
        { id: "timing", onchange: (e) => choose(e.target.value) },
        [
          ["linear", "even"],
          ["ease_in", "slow in"],
          ["ease_out", "slow out"],
          ["ease_in_out", "slow in and out"],
          ["spacing", "spacing chart"],
          ["read_points", "the path's read points"],
        ].map(([v, t]) => h("option", { value: v, selected: v === now }, t)),
      ),
    ),
    now.startsWith("ease_")
      ? h(
          "label",
          {},
          "Easing",
          h(
            "select",
            { onchange: (e) => store.change("set the easing", () => (shot.timing.family = e.target.value)) },
            families.map((f) => h("option", { value: f, selected: f === (shot.timing.family || "sine") }, f)),
          ),
        )
      : null,
    now === "spacing" ? spacingChart(shot) : null,
    now === "spacing" ? h("p", { class: "hint" }, "Drag the ticks: where each frame falls along the move. The same ticks show on the paths.") : null,
  );
}

/** An animator's spacing chart: one tick per frame along the move, the ends fixed. */
function spacingChart(shot) {
  const values = shot.timing.spacing;
  const cv = h("canvas", { class: "spacing", id: "spacing-chart", width: 540, height: 92 });
  const pad = 24;
  const xOf = (v) => pad + v * (cv.width - 2 * pad);
  const draw = () => {
    const ctx = cv.getContext("2d");
    ctx.clearRect(0, 0, cv.width, cv.height);
    ctx.strokeStyle = "#1f2328";
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(xOf(0), 46);
    ctx.lineTo(xOf(1), 46);
    ctx.stroke();
    ctx.font = "18px system-ui";
    ctx.fillStyle = "#6b6f76";
    values.forEach((v, j) => {
      const x = xOf(v);
      const end = j === 0 || j === values.length - 1;
      ctx.strokeStyle = end ? "#1f2328" : "#d2553a";
      ctx.lineWidth = end ? 4 : 3;
      ctx.beginPath();
      ctx.moveTo(x, end ? 18 : 28);
      ctx.lineTo(x, end ? 74 : 64);
      ctx.stroke();
      if (end || j % 2 === 0) ctx.fillText(String(j), x - 5, 90);
    });
  };
  let drag = -1;
  let before = null;
  cv.addEventListener("pointerdown", (e) => {
    const r = cv.getBoundingClientRect();
    const x = ((e.clientX - r.left) / r.width) * cv.width;
    let best = -1;
    let bd = 16;
    values.forEach((v, j) => {
      if (j === 0 || j === values.length - 1) return;
      const d = Math.abs(xOf(v) - x);
      if (d < bd) [best, bd] = [j, d];
    });
    if (best < 0) return;
    drag = best;
    before = true;
    cv.setPointerCapture(e.pointerId);
    store.beginGesture("change the spacing");
  });
  cv.addEventListener("pointermove", (e) => {
    if (drag < 0) return;
    const r = cv.getBoundingClientRect();
    const x = ((e.clientX - r.left) / r.width) * cv.width;
    const v = Math.round(Math.max(0, Math.min(1, (x - pad) / (cv.width - 2 * pad))) * 1000) / 1000;
    store.moveGesture(() => (values[drag] = v));
    draw();
  });
  const end = () => {
    if (drag < 0) return;
    drag = -1;
    if (before) store.endGesture();
  };
  cv.addEventListener("pointerup", end);
  cv.addEventListener("pointercancel", end);
  requestAnimationFrame(draw);
  return cv;
}

// -- the inspector ----------------------------------------------------------------------
function renderShot() {
  const shot = store.shot;
  const box = $("#shot-panel");
  if (!shot) return box.replaceChildren(h("h2", {}, "Shot"), h("p", { class: "hint" }, "The layer has no shot."));
  const seg = h(
    "div",
    { class: "seg", role: "group", "aria-label": "kind of shot" },
    Object.keys(kinds())
      .filter((k) => kinds()[k].switchable)
      .map((k) => h("button", { class: shot.kind === k ? "on" : "", id: `kind-${k}`, onclick: () => setKind(shot, k) }, label(k))),
  );
  const body = [];
  if (shot.kind === "type1") {
    body.push(keysEditor(shot), framesField(shot));
    body.push(
      h(
        "label",
        { title: "similarity: the paper's rotation and scaling along the paths; linear: straight blends" },
        "Blend",
        h(
          "select",
          { onchange: (e) => store.change("set the blend", () => (e.target.value === "similarity" ? delete shot.method : (shot.method = e.target.value))) },
          ["similarity", "linear"].map((m) => h("option", { value: m, selected: (shot.method || "similarity") === m }, m)),
        ),
      ),
    );
    body.push(timingEditor(shot), partsEditor(shot));
  } else if (shot.kind === "type2") {
    body.push(drawingSelect(shot.drawing, "Drawing", (v) => store.change("choose the drawing", () => (shot.drawing = v)), "drawing"));
    body.push(framesField(shot), timingEditor(shot), partsEditor(shot));
  } else if (shot.kind === "hold") {
    body.push(drawingSelect(shot.drawing, "Drawing", (v) => store.change("choose the drawing", () => (shot.drawing = v)), "drawing"));
    body.push(framesField(shot));
  } else if (shot.kind === "analog") {
    body.push(h("p", { class: "hint" }, `Figure ${typeof shot.figure === "string" ? shot.figure : shot.figure?.name || ""}: its pots are below.`), framesField(shot));
  } else if (shot.kind === "turn") {
    body.push(drawingSelect(shot.features, "Face", (v) => store.change("choose the face", () => (shot.features = v)), "features"));
    body.push(framesField(shot));
  }
  box.replaceChildren(
    h("h2", {}, `Shot ${store.sel.shot + 1} of ${store.layer.name}`),
    h("div", { class: "form" }, kinds()[shot.kind]?.switchable ? seg : h("p", { class: "hint" }, label(shot.kind)), ...body),
  );
}

export function mountShots() {
  $("#shot-add").onclick = addShot;
  $("#shot-del").onclick = deleteShot;
  const all = () => {
    if (!store.doc) return;
    renderShots();
    renderShot();
  };
  store.on("doc", (d) => !d?.live && !d?.pointsOnly && all());
  store.on("sel", all);
  store.on("pick", renderShot);
}

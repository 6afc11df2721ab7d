// Parts of a shot (SPEC 4, "several moving parts"): a range of points, its representative
// points (tip and base, picked by clicking them), and their motion paths, drawn as
// typed-point curves like any drawing.

import { editTarget } from "./panels.js";
import { store } from "./store.js";
import { checkedInt, h } from "./util.js";

function keyNames(shot) {
  return shot.keys || (shot.drawing ? [shot.drawing] : []);
}

function pointOf(doc, drawing, index) {
  const row = doc.drawings[drawing]?.points?.[index];
  return row ? [row[0], row[1]] : null;
}

/** The turn (radians) from vector a onto vector b: the shorter way, or the one nearest to
 * `turn` degrees (as the core's similarity.turn_angle). */
export function turnAngle(a, b, turn) {
  let theta = Math.atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1]);
  if (typeof turn === "number" && Number.isFinite(turn)) {
    const wanted = (turn * Math.PI) / 180;
    theta += 2 * Math.PI * Math.round((wanted - theta) / (2 * Math.PI));
  }
  return theta;
}

/**
 * Where a tip and a base go when the reference vector (base -> tip) turns and scales evenly
 * from one key to the next: the core's similarity.spiral_paths (SPEC 4, the paths Type I
 * makes where none is drawn), its centre on a straight line, or with `about` "fixed_point"
 * every point as the keys' similarity carried evenly about its fixed point. Returns
 * [tip, base] at each fraction, or null if a key's tip and base coincide.
 * @param {number[]} ta @param {number[]} ba @param {number[]} tb @param {number[]} bb
 * @param {number[]} fractions @param {number | undefined} turn
 * @param {string} [about]
 * @returns {number[][][] | null}
 */
export function spiralPaths(ta, ba, tb, bb, fractions, turn, about = "centre") {
  const ra = [ta[0] - ba[0], ta[1] - ba[1]];
  const rb = [tb[0] - bb[0], tb[1] - bb[1]];
  const la = Math.hypot(ra[0], ra[1]);
  const lb = Math.hypot(rb[0], rb[1]);
  if (!la || !lb) return null;
  const theta = turnAngle(ra, rb, turn);
  const logK = Math.log(lb / la);
  if (about === "fixed_point") {
    const fixed = fixedPointPaths(ta, ba, tb, bb, fractions, logK, theta);
    if (fixed) return fixed;
  }
  return fractions.map((f) => {
    const tip = [(1 - f) * ta[0] + f * tb[0], (1 - f) * ta[1] + f * tb[1]];
    const base = [(1 - f) * ba[0] + f * bb[0], (1 - f) * ba[1] + f * bb[1]];
    if (f === 0 || f === 1) return [tip, base];
    const k = Math.exp(f * logK);
    const c = Math.cos(f * theta);
    const s = Math.sin(f * theta);
    const v = [k * (ra[0] * c - ra[1] * s), k * (ra[0] * s + ra[1] * c)];
    const half = [(v[0] - (tip[0] - base[0])) / 2, (v[1] - (tip[1] - base[1])) / 2];
    return [
      [tip[0] + half[0], tip[1] + half[1]],
      [base[0] - half[0], base[1] - half[1]],
    ];
  });
}

/**
 * z(λ) = z_a + g(λ)·(z_b − z_a), g = (m^λ − 1)/(m − 1) for the similarity's multiplier
 * m = exp(logK + iθ) (similarity.py's _fixed_point_paths); null for a whole spin with no
 * scale (no fixed point: the centre then moves straight).
 * @param {number[]} ta @param {number[]} ba @param {number[]} tb @param {number[]} bb
 * @param {number[]} fractions @param {number} logK @param {number} theta
 * @returns {number[][][] | null}
 */
function fixedPointPaths(ta, ba, tb, bb, fractions, logK, theta) {
  const size = Math.hypot(logK, theta);
  const ek = Math.exp(logK);
  const m1 = [ek * Math.cos(theta) - 1, ek * Math.sin(theta)];
  const d = m1[0] * m1[0] + m1[1] * m1[1];
  if (size >= 1e-6 && Math.sqrt(d) < 1e-9 * size) return null;
  return fractions.map((f) => {
    let g;
    if (f === 0 || f === 1) g = [f, 0];
    else if (size < 1e-6) g = [f * (1 + 0.5 * (f - 1) * logK), f * 0.5 * (f - 1) * theta];
    else {
      const ef = Math.exp(f * logK);
      const n = [ef * Math.cos(f * theta) - 1, ef * Math.sin(f * theta)];
      g = [(n[0] * m1[0] + n[1] * m1[1]) / d, (n[1] * m1[0] - n[0] * m1[1]) / d];
    }
    /** @param {number[]} a @param {number[]} b */
    const along = (a, b) => {
      const w = [b[0] - a[0], b[1] - a[1]];
      return [a[0] + g[0] * w[0] - g[1] * w[1], a[1] + g[0] * w[1] + g[1] * w[0]];
    };
    return [along(ta, tb), along(ba, bb)];
  });
}

function turnFor(shot, part, t) {
  const pick = (v) => (Array.isArray(v) ? v[t] : v);
  const own = pick(part.turn);
  if (typeof own === "number") return own;
  return part.parent === undefined ? pick(shot.turn) : undefined;
}

/**
 * The points of one representative point's path from key a to key b, as Type I makes it
 * where no path is drawn: on the arc of the keys' turn (sampled every 30 degrees of it), or
 * two points where that arc is within half a pixel of the straight line.
 */
function arcPoints(ends, which, turn, about) {
  const [[ta, ba], [tb, bb]] = ends;
  const at = (fs) => spiralPaths(ta, ba, tb, bb, fs, turn, about)?.map((pair) => pair[which === "tip" ? 0 : 1]);
  const fine = at(Array.from({ length: 65 }, (_, i) => i / 64));
  const a = which === "tip" ? ta : ba;
  const b = which === "tip" ? tb : bb;
  if (!fine) return [a, b];
  const chord = Math.hypot(b[0] - a[0], b[1] - a[1]);
  const off = (p) =>
    chord > 0
      ? Math.abs((p[0] - a[0]) * (b[1] - a[1]) - (p[1] - a[1]) * (b[0] - a[0])) / chord
      : Math.hypot(p[0] - a[0], p[1] - a[1]);
  if (Math.max(...fine.map(off)) < 0.5) return [a, b];
  const theta = turnAngle([ta[0] - ba[0], ta[1] - ba[1]], [tb[0] - bb[0], tb[1] - bb[1]], turn);
  const n = Math.max(2, Math.ceil(Math.abs(theta) / (Math.PI / 6)));
  return at(Array.from({ length: n + 1 }, (_, i) => i / n));
}

/**
 * Paths for a part's tip or base, one per transition, from where the point is in one key to
 * where it is in the next: in Type I on the arc by which the keys turn (the paths Type I
 * makes when none is drawn; straight when the figure does not turn), for a nested part and
 * Type II straight (Type II: a short move to the right). The animator then bends them by
 * adding points.
 */
export function makePaths(doc, shot, k, which, layerName) {
  const part = shot.parts[k];
  const tipIndex = typeof part.tip === "number" ? part.tip : part.first;
  const baseIndex = typeof part.base === "number" ? part.base : part.last;
  const index = which === "tip" ? tipIndex : baseIndex;
  const keys = keyNames(shot);
  const names = [];
  const transitions = shot.kind === "type1" ? keys.length - 1 : 1;
  doc.paths = doc.paths || {};
  for (let t = 0; t < transitions; t++) {
    const a = pointOf(doc, keys[t], index) || [100, 100];
    const b = shot.kind === "type1" ? pointOf(doc, keys[t + 1], index) || a : [a[0] + 120, a[1]];
    let points = [a, b];
    if (shot.kind === "type1" && part.parent === undefined) {
      const ends = [keys[t], keys[t + 1]].map((key) => [pointOf(doc, key, tipIndex), pointOf(doc, key, baseIndex)]);
      if (ends.every((e) => e[0] && e[1])) points = arcPoints(ends, which, turnFor(shot, part, t), shot.paths_about);
    }
    const name = store.freshName(`${layerName} ${which}${shot.parts.length > 1 ? k + 1 : ""}${transitions > 1 ? `.${t + 1}` : ""}`, "paths");
    const last = points.length - 1;
    doc.paths[name] = { points: points.map((p, i) => [p[0], p[1], i === 0 ? "start" : i === last ? "end" : "smooth"]) };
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
        title: "A new path from this point in one key to the next, on the arc by which the keys turn; then bend it",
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
  // The parts' indices are points of the shot's first key.
  const keyPoints = () => store.doc.drawings[keyNames(shot)[0]]?.points.length ?? 0;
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
          onchange: (e) => {
            const empty = e.target.value.trim() === "" && (field === "tip" || field === "base");
            const n = empty ? null : checkedInt(e.target, { min: 0, max: Math.max(0, keyPoints() - 1), what: field });
            if (n === null && !empty) return;
            store.change(`set part ${k + 1}'s ${field}`, () => {
              if (empty) delete part[field];
              else part[field] = n;
            });
          },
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
        title: "A part over the whole drawing, with paths for its tip and base on the arcs by which the keys turn",
        onclick: () => {
          const first = addPart(shot);
          if (first) editTarget("path", first);
        },
      },
      "+ Part with paths",
    ),
  );
}

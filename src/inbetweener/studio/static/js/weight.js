// Line weight in the editor: a stroke's width along its curve, as the renderers draw it
// (backends/weight.py): its style's width times the factors its rows carry ([x, y, kind,
// factor], linear in arc length between points) times the style's tapered ends, drawn as
// what a round pen of that varying size covers (a disc at every sample and the hull
// between each two, all turning one way, filled as one path by the nonzero rule).

/** Whether rows a…b (one stroke) in `style` have a width profile.
 * @param {any[]} rows @param {number} a @param {number} b @param {any} style */
export function profiled(rows, a, b, style) {
  if (!(style.width > 0)) return false;
  if (style.taper_start > 0 || style.taper_end > 0) return true;
  for (let i = a; i <= b; i++) if (rows[i].length > 3) return true;
  return false;
}

/** The x·(2 − x) taper at arc-length fraction u. */
function taper(u, start, end) {
  let out = 1;
  for (const [frac, x] of [[start, u], [end, 1 - u]]) {
    if (frac > 0) {
      const t = Math.min(1, Math.max(0, x / frac));
      out *= t * (2 - t);
    }
  }
  return out;
}

/** The full width at every sample of `line` (Float32Array of x, y pairs through rows a…b,
 * back to row a if `shut`).
 * @param {ArrayLike<number>} line @param {any[]} rows @param {number} a @param {number} b
 * @param {boolean} shut @param {any} style
 * @returns {Float64Array} */
export function widthsAlong(line, rows, a, b, shut, style) {
  const n = line.length / 2;
  const s = new Float64Array(n);
  for (let i = 1; i < n; i++) s[i] = s[i - 1] + Math.hypot(line[2 * i] - line[2 * i - 2], line[2 * i + 1] - line[2 * i - 1]);
  const anchors = [];
  for (let i = a; i <= b; i++) anchors.push(rows[i]);
  if (shut) anchors.push(rows[a]);
  // Where the curve passes each point, in order (the curves land on their points).
  const at = [];
  let lo = 0;
  for (const p of anchors) {
    let best = lo, bestD = Infinity;
    for (let i = lo; i < n; i++) {
      const d = (line[2 * i] - p[0]) ** 2 + (line[2 * i + 1] - p[1]) ** 2;
      if (d < bestD) [best, bestD] = [i, d];
      if (bestD < 1e-6) break;
    }
    lo = best;
    at.push(best);
  }
  const out = new Float64Array(n);
  const length = s[n - 1];
  let k = 0;
  for (let i = 0; i < n; i++) {
    while (k < at.length - 2 && at[k + 1] <= i) k++;
    const f0 = anchors[k][3] ?? 1, f1 = anchors[Math.min(k + 1, at.length - 1)][3] ?? 1;
    const s0 = s[at[k]], s1 = s[at[Math.min(k + 1, at.length - 1)]];
    const f = s1 > s0 ? f0 + ((f1 - f0) * Math.min(1, Math.max(0, (s[i] - s0) / (s1 - s0)))) : f0;
    out[i] = style.width * f * (length > 0 ? taper(s[i] / length, style.taper_start || 0, style.taper_end || 0) : 1);
  }
  return out;
}

/** Fill the outline of `line` at full widths `widths` on `ctx` (world units).
 * @param {CanvasRenderingContext2D} ctx @param {ArrayLike<number>} line @param {ArrayLike<number>} widths */
export function fillWeighted(ctx, line, widths) {
  const n = line.length / 2;
  ctx.beginPath();
  for (let i = 0; i + 1 < n; i++) {
    const x0 = line[2 * i], y0 = line[2 * i + 1], x1 = line[2 * i + 2], y1 = line[2 * i + 3];
    const r0 = widths[i] / 2, r1 = widths[i + 1] / 2;
    const d = Math.hypot(x1 - x0, y1 - y0);
    if (d <= Math.abs(r1 - r0) + 1e-9) continue; // one disc holds the other
    const ux = (x1 - x0) / d, uy = (y1 - y0) / d;
    const c = (r0 - r1) / d, q = Math.sqrt(Math.max(0, 1 - c * c));
    const lx = c * ux - q * uy, ly = c * uy + q * ux; // the outer tangents' normals
    const rx = c * ux + q * uy, ry = c * uy - q * ux;
    ctx.moveTo(x0 + r0 * lx, y0 + r0 * ly);
    ctx.lineTo(x1 + r1 * lx, y1 + r1 * ly);
    ctx.lineTo(x1 + r1 * rx, y1 + r1 * ry);
    ctx.lineTo(x0 + r0 * rx, y0 + r0 * ry);
    ctx.closePath();
  }
  for (let i = 0; i < n; i++) {
    const r = widths[i] / 2;
    if (!(r > 0)) continue;
    ctx.moveTo(line[2 * i] + r, line[2 * i + 1]);
    ctx.arc(line[2 * i], line[2 * i + 1], r, 0, 2 * Math.PI, true); // the hulls' turning sense
    ctx.closePath();
  }
  ctx.fill("nonzero");
}

// Zoom and pan of the drawing area: world (scene pixels) <-> screen (CSS pixels).

export class View {
  constructor() {
    this.scale = 1;
    this.ox = 0;
    this.oy = 0;
    this.width = 1; // the canvas, in CSS pixels
    this.height = 1;
    this.fitted = false;
  }

  toScreen(x, y) {
    return [x * this.scale + this.ox, y * this.scale + this.oy];
  }

  toWorld(sx, sy) {
    return [(sx - this.ox) / this.scale, (sy - this.oy) / this.scale];
  }

  /** Show the whole canvas (w × h scene pixels) with a margin. */
  fit(w, h) {
    const m = 28;
    this.scale = Math.max(0.05, Math.min((this.width - 2 * m) / w, (this.height - 2 * m) / h));
    this.ox = (this.width - w * this.scale) / 2;
    this.oy = (this.height - h * this.scale) / 2;
    this.fitted = true;
  }

  /** Zoom by `factor` keeping the world point under (sx, sy) in place. */
  zoomAt(factor, sx, sy) {
    const next = Math.max(0.05, Math.min(40, this.scale * factor));
    const [wx, wy] = this.toWorld(sx, sy);
    this.scale = next;
    this.ox = sx - wx * next;
    this.oy = sy - wy * next;
  }

  pan(dx, dy) {
    this.ox += dx;
    this.oy += dy;
  }

  /** Apply to a 2D context whose pixels are `dpr` times CSS pixels. */
  apply(ctx, dpr) {
    ctx.setTransform(dpr * this.scale, 0, 0, dpr * this.scale, dpr * this.ox, dpr * this.oy);
  }
}

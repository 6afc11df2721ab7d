// Export: the renderer writes a film, a GIF, a sheet or a plotter file into the scene's
// folder, with its progress shown here.

import { get, post } from "./api.js";
import { store } from "./store.js";
import { $, h } from "./util.js";

class Exporter {
  mount() {
    this.box = $("#export-panel");
    store.on("doc", (d) => d?.loaded && this.build());
    store.on("saved", () => this.suggest());
  }

  build() {
    const exports = store.session.exports || {};
    this.writer = h(
      "select",
      { id: "export-writer", onchange: () => this.suggest() },
      Object.entries(exports).map(([k, v]) => h("option", { value: k }, v.label)),
    );
    this.output = h("input", { type: "text", id: "export-output", "aria-label": "output file" });
    this.bar = h("progress", { id: "export-progress", max: 1, value: 0, hidden: true });
    this.status = h("p", { class: "hint", id: "export-status" });
    this.button = h("button", { class: "primary", id: "export-go", onclick: () => this.go() }, "Render");
    this.box.replaceChildren(
      h("h2", {}, "Export"),
      h("div", { class: "form" }, h("label", {}, "Format", this.writer), h("label", {}, "File", this.output), h("div", { class: "row" }, this.button), this.bar, this.status),
    );
    this.suggest();
  }

  suggest() {
    if (!this.writer) return;
    const info = store.session.exports[this.writer.value];
    const stem = (store.path || "scene.json").replace(/\.json$/, "");
    const extra = this.writer.value === "contact" || this.writer.value === "onion" ? `-${this.writer.value}` : "";
    this.output.value = `${stem}${extra}${info.suffix}`;
  }

  async go() {
    this.button.disabled = true;
    this.bar.hidden = false;
    this.bar.value = 0;
    this.status.textContent = "Starting…";
    try {
      let job = await post("/api/export", { doc: store.doc, writer: this.writer.value, output: this.output.value });
      while (job.state === "running") {
        this.bar.max = Math.max(1, job.total);
        this.bar.value = job.done;
        this.status.textContent = `${job.done} of ${job.total || "…"} frames`;
        await new Promise((r) => setTimeout(r, 150));
        job = await get(`/api/jobs/${job.id}`);
      }
      this.bar.value = this.bar.max;
      // The film's own length (its frames at the scene's rate), then how long it took.
      const fps = store.doc.canvas?.fps || 12;
      const film = job.total > 1 ? `, ${(job.total / fps).toFixed(2)} s at ${fps} fps` : "";
      this.status.textContent =
        job.state === "done"
          ? `Wrote ${job.output}: ${job.total} frame${job.total === 1 ? "" : "s"}${film} (rendered in ${job.seconds.toFixed(1)} s), in ${store.session.folder}`
          : `Export ${job.state}: ${job.error || ""}`;
      this.status.dataset.state = job.state;
      this.status.scrollIntoView({ block: "nearest" }); // never below the fold
    } catch (e) {
      this.status.textContent = e.message;
      this.status.dataset.state = "failed";
    } finally {
      this.button.disabled = false;
    }
  }
}

export const exporter = new Exporter();

// Keeping work safe: opening and saving scene files (with a revision check, so two tabs
// never overwrite each other silently), and the autosave journal that lets the studio
// recover unsaved edits after the browser or the server was killed.

import { ApiError, del, get, post, put } from "./api.js";
import { ask, askName } from "./dialog.js";
import { clear, say } from "./messages.js";
import { store } from "./store.js";
import { $, setText } from "./util.js";

const JOURNAL_DELAY = 250; // ms after the last edit
const tab = sessionStorage.getItem("inbetweener-tab") || Math.random().toString(36).slice(2, 10);
sessionStorage.setItem("inbetweener-tab", tab);

class Files {
  constructor() {
    this.journalTimer = null;
    this.journaledVersion = 0;
    this.journalAt = null;
    this.warnedOtherTab = false;
  }

  mount() {
    $("#save").onclick = () => this.save();
    $("#save-as").onclick = () => this.saveAs();
    $("#open").onclick = () => this.openDialog();
    store.on("doc", (d) => {
      if (!d?.loaded) this.scheduleJournal();
      this.showState();
    });
    store.on("saved", () => this.showState());
    window.addEventListener("beforeunload", (e) => {
      if (store.dirty && this.journaledVersion !== store.version) {
        e.preventDefault();
        e.returnValue = "";
      }
    });
  }

  /** The first load: the scene, or the example; then offer what the journal kept. */
  async start() {
    const s = await get("/api/session");
    await this.opened(s);
  }

  async opened(s) {
    store.session = s;
    if (s.load_error) {
      say("load", { text: s.load_error, where: s.path || "" });
      return false;
    }
    clear("load");
    store.load(s.doc, { path: s.path, revision: s.revision });
    if (s.example) say("info", { level: "info", text: "This is a bundled example: save it under a name of your own to keep your changes, or start a new scene (Open… › New scene)." });
    else if (!s.revision && !Object.values(s.doc.drawings || {}).some((d) => d.points.length))
      say("info", { level: "info", text: "A new scene: pick the Start switch (1) and click to draw the first key." });
    if (s.journal) await this.offerRecovery(s.journal);
    return true;
  }

  async offerRecovery(journal) {
    const when = new Date(journal.saved_at * 1000).toLocaleString();
    const r = await ask({
      title: "Recover unsaved edits?",
      text: `The autosave journal kept edits of ${journal.scene || "an unsaved scene"} from ${when} that were never saved.`,
      choices: [
        { label: "Discard them", value: "discard", danger: true, id: "journal-discard" },
        { label: "Recover", value: "recover", primary: true, id: "journal-recover" },
      ],
    });
    if (r?.value === "recover") {
      const record = await get("/api/journal");
      store.load(record.doc, { path: store.path, revision: record.revision ?? store.revision, dirty: true });
      say("info", { level: "info", text: `Recovered the edits from ${when}. Save to keep them.` });
      this.scheduleJournal();
    } else if (r?.value === "discard") {
      await del("/api/journal");
    }
  }

  scheduleJournal() {
    clearTimeout(this.journalTimer);
    this.journalTimer = setTimeout(() => this.writeJournal(), JOURNAL_DELAY);
  }

  async writeJournal() {
    if (!store.dirty) return;
    const version = store.version;
    try {
      const r = await put("/api/journal", { doc: store.doc, tab, revision: store.revision });
      this.journaledVersion = version;
      this.journalAt = new Date(r.saved_at * 1000);
      if (r.other_tab && !this.warnedOtherTab) {
        this.warnedOtherTab = true;
        say("tabs", {
          level: "warn",
          text: "This scene is open in another tab too. Saves are checked: neither tab will overwrite the other's saved work without asking.",
        });
      }
    } catch (e) {
      this.journalAt = null;
    }
    this.showState();
  }

  showState() {
    const name = store.path || (store.session.example ? "example (not saved)" : "untitled");
    setText($("#file-name"), name);
    const title = store.session.folder ? `${store.session.folder}/${store.path || ""}` : "";
    if ($("#file-name").title !== title) $("#file-name").title = title;
    const el = $("#file-state");
    let text, cls;
    if (!store.dirty) {
      text = store.path ? "saved" : "";
      cls = "state saved";
    } else {
      const kept = this.journaledVersion === store.version && this.journalAt;
      text = kept ? `unsaved · autosaved ${this.journalAt.toLocaleTimeString()}` : "unsaved";
      cls = "state dirty";
    }
    setText(el, text);
    if (el.title !== text) el.title = text; // the bar may show only its beginning
    if (el.className !== cls) el.className = cls;
  }

  async save({ path = store.path, force = false } = {}) {
    if (!path) return this.saveAs();
    try {
      const r = await post("/api/save", { doc: store.doc, path, revision: path === store.path ? store.revision : null, force, check: false });
      store.markSaved(r.path, r.revision);
      this.journaledVersion = store.version;
      clear("save");
      say("save", { level: "info", text: `Saved ${r.path}. Render it with: inbetweener render ${r.path} -o ${r.path.replace(/\.json$/, "")}.mp4` });
      return true;
    } catch (e) {
      if (!(e instanceof ApiError)) throw e;
      if (e.status === 409) return this.conflict(e, path);
      say("save", { text: e.message });
      if (e.error.kind === "path") return this.saveAs(e.message);
      return false;
    }
  }

  async conflict(e, path) {
    const exists = path !== store.path || !store.revision;
    const r = await ask({
      title: exists ? "Replace the file?" : "The file changed since you opened it",
      text: exists ? `${path} exists already.` : `${e.message}.`,
      choices: [
        { label: "Cancel", value: "cancel" },
        exists ? null : { label: "Load theirs", value: "reload", id: "conflict-reload" },
        { label: "Save as…", value: "saveas", id: "conflict-save-as" },
        { label: exists ? "Replace" : "Overwrite", value: "force", danger: true, id: "conflict-overwrite" },
      ].filter(Boolean),
    });
    if (r?.value === "force") return this.save({ path, force: true });
    if (r?.value === "saveas") return this.saveAs();
    if (r?.value === "reload") return this.open(path);
    say("save", { level: "warn", text: `Not saved: ${e.message}.` });
    return false;
  }

  async saveAs(error = "") {
    const suggested = store.path || "my-scene.json";
    const r = await ask({
      title: "Save as",
      text: `A file name in ${store.session.folder}`,
      input: { value: suggested, label: "file name" },
      error,
      choices: [
        { label: "Cancel", value: "cancel" },
        { label: "Save", value: "save", primary: true, id: "save-as-ok" },
      ],
    });
    if (!r || !r.input) return false;
    const name = r.input.endsWith(".json") ? r.input : `${r.input}.json`;
    return this.save({ path: name });
  }

  async openDialog() {
    const files = (await get("/api/session")).files || [];
    const r = await ask({
      title: "Open a scene",
      text: files.length ? `Scenes in ${store.session.folder}: ${files.join(", ")}` : "No scene files in this folder yet.",
      input: { value: files[0] || "", label: "file name" },
      choices: [
        { label: "Cancel", value: "cancel" },
        { label: "New scene…", value: "new", id: "open-new" },
        { label: "Open", value: "open", primary: true },
      ],
    });
    if (r?.value === "new") {
      const name = await askName("A new scene", "my-scene.json", "file name");
      // A file that does not exist yet opens as an empty scene, saved there on the first save.
      if (name) this.open(name.endsWith(".json") ? name : `${name}.json`);
    } else if (r?.input) this.open(r.input);
  }

  async open(path) {
    if (store.dirty && this.journaledVersion !== store.version) await this.writeJournal();
    try {
      await this.opened(await post("/api/open", { path }));
    } catch (e) {
      say("load", { text: e.message });
    }
  }
}

export const files = new Files();

// Keeping work safe: opening and saving scene files (with a revision check, so two tabs
// never overwrite each other silently), and the autosave journal that lets the studio
// recover unsaved edits after the browser or the server was killed.
//
// Each tab is a session of its own: it remembers its file (sessionStorage, so a reload
// reopens it), and every request that reads or writes names that file and the tab; the
// server keeps no "current file" for anyone.

import { ApiError, connection, del, get, post, query } from "./api.js";
import { ask, askName } from "./dialog.js";
import { journal } from "./journal.js";
import { clear, clearInfo, say } from "./messages.js";
import { store } from "./store.js";
import { $, setText } from "./util.js";

const tab = sessionStorage.getItem("inbetweener-tab") || Math.random().toString(36).slice(2, 10);
sessionStorage.setItem("inbetweener-tab", tab);
const FILE_KEY = "inbetweener-file"; // this tab's file, for a reload

class Files {
  constructor() {
    this.tab = tab;
    this.warnedOtherTab = false;
  }

  get journaledVersion() {
    return journal.version;
  }

  mount() {
    $("#save").onclick = () => this.save();
    $("#save-as").onclick = () => this.saveAs();
    $("#open").onclick = () => this.openDialog();
    journal.mount(tab);
    journal.onWritten = (r) => this.written(r);
    store.on("doc", (d) => {
      if (!d?.loaded) {
        journal.write();
        // Messages go when they stop being true: "Saved …" once edited again, the new
        // scene's hint once it has points.
        clearInfo("save");
        if (this.newHint && Object.values(store.doc.drawings || {}).some((x) => x.points?.length)) {
          this.newHint = false;
          clearInfo("info");
        }
      }
      this.showState();
    });
    store.on("saved", () => this.showState());
    connection.on("offline", () =>
      say("offline", { level: "warn", text: "The studio's server does not answer. Your edits stay in this page and are journaled as soon as it answers again." }),
    );
    connection.on("online", () => {
      clear("offline");
      journal.write();
    });
    window.addEventListener("beforeunload", (e) => {
      if (store.dirty && journal.version !== store.version) {
        e.preventDefault();
        e.returnValue = "";
      }
    });
  }

  /** The first load: the scene, or the example; then offer what the journal kept. */
  async start() {
    const mine = JSON.parse(sessionStorage.getItem(FILE_KEY) || "null");
    const s = mine ? await post("/api/open", { path: mine, tab }) : await get(`/api/session?${query({ tab })}`);
    await this.opened(s);
  }

  async opened(s) {
    store.session = s;
    if (s.load_error) {
      say("load", { text: s.load_error, where: s.path || "" });
      return false;
    }
    clear("load");
    for (const source of ["info", "save", "tabs", "pen", "clipboard", "edit"]) clear(source); // of the file before
    this.newHint = false;
    store.load(s.doc, { path: s.path, revision: s.revision });
    journal.loaded({ fromFile: !s.example });
    if (s.path) sessionStorage.setItem(FILE_KEY, JSON.stringify(s.path));
    // A scene of figures only (no key drawn, a layer of equations): open on the figure.
    const drawn = Object.values(s.doc.drawings || {}).some((d) => d.points?.length);
    const figure = (s.doc.layers || []).some((l) => (l.shots || []).some((x) => x.kind === "analog" || x.kind === "turn"));
    store.setMode(figure && !drawn ? "preview" : "edit");
    if (s.example) say("info", { level: "info", text: "This is a bundled example: save it under a name of your own to keep your changes, or start a new scene (Open… › New scene)." });
    else if (!s.revision && !Object.values(s.doc.drawings || {}).some((d) => d.points.length)) {
      say("info", { level: "info", text: "A new scene: pick the Start switch (1) and click to draw the first key." });
      this.newHint = true;
    }
    if (s.journal) await this.offerRecovery(s.journal);
    return true;
  }

  /** Offer the journal `j` of this tab's file: this tab's own (after a reload or a kill),
   * an orphan's (a tab no longer open), or a copy of a tab still open (`j.live`), whose
   * journal is that tab's: it is never deleted from here. */
  async offerRecovery(j) {
    const when = new Date(j.saved_at * 1000).toLocaleString();
    const what = j.scene || "an unsaved scene";
    const r = await ask({
      title: j.live ? "Edits in another tab" : "Recover unsaved edits?",
      text: j.live
        ? `Another tab, still open, is editing ${what} (autosaved ${when}); its edits are not saved yet. They stay that tab's.`
        : `The autosave journal kept edits of ${what} from ${when} that were never saved.`,
      choices: [
        { label: j.live ? "Leave them to that tab" : "Discard them", value: "discard", danger: !j.live, id: "journal-discard" },
        { label: j.live ? "Recover a copy" : "Recover", value: "recover", primary: true, id: "journal-recover" },
      ],
    });
    const named = { path: store.path, tab: j.tab };
    if (r?.value === "recover") {
      const record = await get(`/api/journal?${query(named)}`);
      store.load(record.doc, { path: store.path, revision: record.revision ?? store.revision, dirty: true });
      journal.loaded({ fromFile: false });
      say("info", { level: "info", text: `Recovered the edits from ${when}. Save to keep them.` });
      await journal.write();
      // An orphan's journal is now this tab's (written under its name): remove the old one.
      if (!j.live && j.tab !== tab) await del(`/api/journal?${query({ ...named, by: tab })}`).catch(() => {});
    } else if (r?.value === "discard") {
      try {
        await del(`/api/journal?${query({ ...named, by: tab })}`);
      } catch (e) {
        if (e instanceof ApiError && e.status === 409) say("tabs", { level: "info", text: e.message });
      }
    }
  }

  /** Journal the document now (the tests and Open call it). */
  writeJournal() {
    return journal.write();
  }

  written(r) {
    if (r.other_tab && !this.warnedOtherTab) {
      this.warnedOtherTab = true;
      say("tabs", {
        level: "warn",
        text: "This scene is open in another tab too. Saves are checked: neither tab will overwrite the other's saved work without asking.",
      });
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
      const kept = journal.version === store.version && journal.at;
      text = kept ? `unsaved · autosaved ${journal.at.toLocaleTimeString()}` : "unsaved";
      cls = "state dirty";
    }
    setText(el, text);
    if (el.title !== text) el.title = text; // the bar may show only its beginning
    if (el.className !== cls) el.className = cls;
  }

  async save({ path = store.path, force = false } = {}) {
    if (!path) return this.saveAs();
    try {
      const revision = path === store.path ? store.revision : null;
      const r = await post("/api/save", { doc: store.doc, path, revision, force, check: false, tab, was: store.path });
      store.markSaved(r.path, r.revision);
      journal.saved();
      sessionStorage.setItem(FILE_KEY, JSON.stringify(r.path));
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
    const files = (await get(`/api/session?${query({ tab })}`)).files || [];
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
    if (store.dirty && journal.version !== store.version) await journal.write();
    try {
      await this.opened(await post("/api/open", { path, tab }));
    } catch (e) {
      say("load", { text: e.message });
    }
  }
}

export const files = new Files();

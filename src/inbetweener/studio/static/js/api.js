// Talking to the studio's server: JSON requests, coalesced live requests, the live socket.

import { Emitter } from "./events.js";

export class ApiError extends Error {
  constructor(status, error) {
    super(error?.message || `request failed (${status})`);
    this.status = status;
    this.error = error || { message: this.message };
  }
}

const OFFLINE = { message: "the studio's server does not answer (was it stopped?)", kind: "offline" };
const FIRST_PROBE = 250; // ms; then twice as long after every probe that gets no answer
const LAST_PROBE = 4000;

/**
 * Whether the server answers. When a request gets no answer the page goes offline: from
 * then on requests fail at once, without asking the network, and one probe (GET /api/ping)
 * asks whether the server is back, after 250 ms, 0.5 s, 1 s, 2 s, then every 4 s. When it
 * answers, "online" is heard and whoever has something to send sends it.
 */
class Connection extends Emitter {
  constructor() {
    super();
    this.online = true;
    this.probes = 0; // probes sent since the page went offline
    this.delay = FIRST_PROBE;
    this.timer = null;
  }
  failed() {
    if (!this.online) return;
    this.online = false;
    this.probes = 0;
    this.delay = FIRST_PROBE;
    this.emit("offline");
    this._schedule();
  }
  _schedule() {
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this._probe(), this.delay);
  }
  async _probe() {
    this.probes++;
    try {
      const res = await fetch("/api/ping", { cache: "no-store" });
      if (res.ok) {
        this.online = true;
        this.emit("online");
        return;
      }
    } catch (e) {
      // still no answer
    }
    this.delay = Math.min(this.delay * 2, LAST_PROBE);
    this._schedule();
  }
}

export const connection = new Connection();

async function call(method, url, body) {
  if (!connection.online) throw new ApiError(0, OFFLINE);
  const opts = { method, headers: {} };
  if (body !== undefined) {
    opts.headers["Content-Type"] = "application/json";
    opts.body = typeof body === "string" ? body : JSON.stringify(body);
  }
  let res;
  try {
    res = await fetch(url, opts);
  } catch (e) {
    connection.failed();
    throw new ApiError(0, OFFLINE);
  }
  const type = res.headers.get("content-type") || "";
  if (!type.includes("json")) {
    if (!res.ok) throw new ApiError(res.status, { message: `request failed (${res.status})` });
    return res;
  }
  const data = await res.json();
  if (!res.ok) throw new ApiError(res.status, data.error);
  return data;
}

export const get = (url) => call("GET", url);
export const post = (url, body) => call("POST", url, body ?? {});
export const put = (url, body) => call("PUT", url, body);
export const patch = (url, body) => call("PATCH", url, body);
export const del = (url) => call("DELETE", url);

/** A query string of `params` (null values left out). */
export function query(params) {
  const q = new URLSearchParams();
  for (const [k, v] of Object.entries(params)) if (v !== null && v !== undefined) q.set(k, v);
  return q.toString();
}

/**
 * At most one request in flight; while it runs, only the newest of the next ones is kept
 * (a drag sends many, the screen needs only the latest).
 */
export class Latest {
  constructor(fn) {
    this.fn = fn;
    this.busy = false;
    this.next = null;
  }
  run(...args) {
    return new Promise((resolve, reject) => {
      if (this.next) this.next.resolve(undefined); // superseded
      this.next = { args, resolve, reject };
      this._pump();
    });
  }
  async _pump() {
    if (this.busy || !this.next) return;
    const job = this.next;
    this.next = null;
    this.busy = true;
    try {
      job.resolve(await this.fn(...job.args));
    } catch (e) {
      job.reject(e);
    } finally {
      this.busy = false;
      this._pump();
    }
  }
}

/** A binary answer: [4-byte header length][JSON header][float32 x, y…] (no base64, no
 * big JSON), as {head, floats}. */
export function unpack(buffer) {
  const n = new DataView(buffer).getUint32(0, true);
  const head = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 4, n)));
  return { head, floats: new Float32Array(buffer, 4 + n) };
}

/** The live socket for sliders: request/answer by id, reconnecting when needed. */
export class LiveSocket {
  constructor() {
    this.ws = null;
    this.waiting = new Map();
    this.id = 0;
    this.sentDoc = null;
  }
  _open() {
    if (this.ws && this.ws.readyState <= 1) return this.ready;
    if (!connection.online) return Promise.reject(new ApiError(0, OFFLINE));
    this.ws = new WebSocket(`ws://${location.host}/ws/live`);
    this.sentDoc = null;
    this.ready = new Promise((resolve, reject) => {
      this.ws.onopen = () => resolve();
      this.ws.onerror = () => reject(new ApiError(0, { message: "the live connection failed" }));
    });
    this.ws.binaryType = "arraybuffer";
    this.ws.onmessage = (ev) => {
      let msg;
      if (typeof ev.data === "string") msg = JSON.parse(ev.data);
      else {
        const { head, floats } = unpack(ev.data);
        msg = head;
        msg.layer.xyArray = floats;
      }
      const w = this.waiting.get(msg.id);
      if (!w) return;
      this.waiting.delete(msg.id);
      if (msg.error) w.reject(new ApiError(400, msg.error));
      else w.resolve(msg.preview || msg.layer);
    };
    this.ws.onclose = () => {
      for (const w of this.waiting.values()) w.reject(new ApiError(0, { message: "the live connection closed" }));
      this.waiting.clear();
    };
    return this.ready;
  }
  /** `version` names the document: it is sent again only when it changed. */
  async request(kind, doc, version, layer, shot, values) {
    return this._send({ kind, layer, shot, values }, doc, version);
  }

  /** The preview of the document: {frames, ticks} as for POST /api/preview, answered as it
   * is (a socket already open spares each edit an HTTP request's overhead). */
  async preview(doc, version, body) {
    return this._send({ kind: "preview", ...body }, doc, version);
  }

  async _send(fields, doc, version) {
    await this._open();
    const id = ++this.id;
    const msg = { id, ...fields };
    let text = null;
    if (this.sentDoc !== version) {
      // A document already serialised (the store's JSON of it) is sent as it is.
      if (typeof doc === "string") text = `${JSON.stringify(msg).slice(0, -1)},"doc":${doc}}`;
      else msg.doc = doc;
      this.sentDoc = version;
    }
    return new Promise((resolve, reject) => {
      this.waiting.set(id, { resolve, reject });
      this.ws.send(text ?? JSON.stringify(msg));
    });
  }
}

/** The page's one live socket: sliders and previews. */
export const socket = new LiveSocket();

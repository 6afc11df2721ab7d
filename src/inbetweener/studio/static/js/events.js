// The page's one event mechanism: named events, each with its listeners called in the order
// they were added. The store, the connection, the preview, the stage, the pen and the onion
// skin all tell the page what changed through one of these.

export class Emitter {
  constructor() {
    /** @type {Map<string, ((detail?: any) => void)[]>} */
    this.listeners = new Map();
  }

  /** Call `fn` whenever `event` is emitted.
   * @param {string} event @param {(detail?: any) => void} fn */
  on(event, fn) {
    if (!this.listeners.has(event)) this.listeners.set(event, []);
    this.listeners.get(event)?.push(fn);
  }

  /** @param {string} event @param {any} [detail] */
  emit(event, detail) {
    for (const fn of this.listeners.get(event) || []) fn(detail);
  }
}

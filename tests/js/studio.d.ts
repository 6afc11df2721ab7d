// What the studio's page puts on the global object, for the type check of its modules
// (tsconfig.json here). Not shipped: the page is plain ES modules.

interface Window {
  /** The page's modules, exposed for the browser tests (main.js). */
  studio: any;
}

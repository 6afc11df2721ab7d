// ESLint's recommended rules over the studio's JavaScript (plain ES modules in the browser).
// The packages come from the test cache (tests/js/package.json pins them; .ci/run and
// tests/test_studio_js.py install them), found through NODE_PATH.
const js = require("@eslint/js");
const globals = require("globals");

module.exports = [
  js.configs.recommended,
  {
    files: ["**/*.js"],
    languageOptions: {
      ecmaVersion: 2022,
      sourceType: "module",
      globals: globals.browser,
    },
    rules: {
      "no-unused-vars": ["error", { args: "none", caughtErrors: "none", ignoreRestSiblings: true }],
    },
  },
];

// One modal dialog for questions: a title, a text, an optional input, a few choices.

import { $, h } from "./util.js";

/**
 * Ask the user. Resolves to the chosen choice's value (and the input's text as `.input`
 * when there is one), or null when dismissed.
 */
export function ask({ title, text = "", input = null, error = "", choices }) {
  const dlg = $("#dialog");
  const form = $("#dialog-form");
  const parts = [
    h("header", {}, h("h3", {}, title)),
    text ? h("p", {}, text) : null,
    input ? h("input", { type: "text", id: "dialog-input", value: input.value || "", "aria-label": input.label || title }) : null,
    error ? h("p", { class: "error" }, error) : null,
    h(
      "div",
      { class: "choices" },
      choices.map((c) => h("button", { value: c.value, class: c.primary ? "primary" : c.danger ? "danger" : "", id: c.id }, c.label)),
    ),
  ];
  form.replaceChildren(...parts.filter((p) => p)); // (replaceChildren would show a null as "null")
  return new Promise((resolve) => {
    const field = $("#dialog-input");
    dlg.onclose = () => {
      const v = dlg.returnValue;
      resolve(v && v !== "cancel" ? { value: v, input: field ? field.value.trim() : null } : null);
    };
    dlg.returnValue = "";
    dlg.showModal();
    if (field) {
      field.focus();
      field.select();
      field.addEventListener("keydown", (e) => {
        if (e.key === "Enter") {
          e.preventDefault();
          const main = choices.find((c) => c.primary);
          dlg.close(main ? main.value : "");
        }
      });
    }
  });
}

/** Ask for a name; resolves to the text or null. */
export async function askName(title, value, label = "Name") {
  const r = await ask({
    title,
    input: { value, label },
    choices: [
      { label: "Cancel", value: "cancel" },
      { label: "OK", value: "ok", primary: true },
    ],
  });
  return r && r.input ? r.input : null;
}

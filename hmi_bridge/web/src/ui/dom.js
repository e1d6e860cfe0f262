// Minimal DOM helpers (no framework): element creation and text updates that
// touch the DOM only when something changed.

/**
 * Creates an element: h("button", {class: "x", onclick: f}, "text", child...).
 * Attributes starting with "on" become listeners; `dataset` and `style` take objects.
 */
export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k.startsWith("on") && typeof v === "function") el.addEventListener(k.slice(2), v);
    else if (k === "dataset") Object.assign(el.dataset, v);
    else if (k === "style" && typeof v === "object") Object.assign(el.style, v);
    else if (k === "class") el.className = v;
    else if (v === true) el.setAttribute(k, "");
    else el.setAttribute(k, String(v));
  }
  for (const c of children.flat()) {
    if (c === null || c === undefined || c === false) continue;
    el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return el;
}

/** Sets textContent only if it differs (avoids needless layout). */
export function setText(el, text) {
  const s = String(text);
  if (el.textContent !== s) el.textContent = s;
}

/** Sets className only if it differs. */
export function setClass(el, cls) {
  if (el.className !== cls) el.className = cls;
}

/** Toggles the hidden attribute only if it differs. */
export function setHidden(el, hidden) {
  if (el.hidden !== hidden) el.hidden = hidden;
}

/** Rounds for display: `digits` decimals, "-" for non-finite. */
export function num(v, digits = 2) {
  return Number.isFinite(v) ? v.toFixed(digits) : "-";
}

/** True if a keyboard event comes from a field where typing text is expected. */
export function isTextField(target) {
  if (!target || !target.tagName) return false;
  if (target.isContentEditable) return true;
  if (target.tagName === "TEXTAREA") return true;
  if (target.tagName !== "INPUT") return false;
  return ["text", "search", "number", "email", "password", "url", "tel"].includes(target.type);
}

/** Starts a browser download of `text` as file `name`. */
export function download(name, text, type = "application/x-yaml") {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = h("a", { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

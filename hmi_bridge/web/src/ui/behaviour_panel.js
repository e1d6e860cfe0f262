// The autonomous control panel (thesis 4.7.3): the controlled robot's
// behaviours, switching the active one, adding and removing behaviours and
// motor schemas, a slider per gain and parameter with the ranges the robot
// publishes (BehaviourSet_.schema_types[].params), and save / load of the whole
// set as YAML.

import { download, h, isTextField, setText } from "./dom.js";

function fmt(v) {
  if (!Number.isFinite(v)) return String(v);
  const a = Math.abs(v);
  return a >= 100 ? v.toFixed(0) : a >= 10 ? v.toFixed(1) : v.toFixed(2);
}

export class BehaviourPanel {
  constructor({ store, commands, toast }) {
    this.store = store;
    this.commands = commands;
    this.toast = toast;
    this.root = document.getElementById("behaviour-panel");
    this.editing = null;  // behaviour name being edited
    this.seen = "";
    this.dragging = false;
    this.fileInput = h("input", { type: "file", accept: ".yaml,.yml,text/yaml", hidden: true, id: "behaviour-file" });
    this.fileInput.addEventListener("change", () => this.load_());
    document.body.append(this.fileInput);
    // A slider being dragged must not be rebuilt under the pointer; the rebuild waits for its release.
    window.addEventListener("pointerup", () => {
      this.dragging = false;
    });
  }

  render() {
    const s = this.store;
    const r = s.controlledRobot();
    const b = r && r.behaviours;
    const key = `${s.controlled}|${b ? b.revision : "-"}|${b ? b.active : ""}|${this.editing}`;
    if (key === this.seen || this.dragging) return;  // (a change during a drag is drawn after it)
    // Never rebuild under the operator's typing: wait until the field loses focus.
    const a = document.activeElement;
    if (a && this.root.contains(a) && isTextField(a)) return;
    this.seen = key;
    if (!r) {
      this.root.replaceChildren(h("h2", {}, h("span", {}, "Behaviours")), h("div", { class: "empty" }, "no robot selected"));
      return;
    }
    if (!b) {
      this.root.replaceChildren(h("h2", {}, h("span", {}, "Behaviours")),
        h("div", { class: "empty" }, `${r.id} has not published its behaviours yet`));
      return;
    }
    if (!this.editing || !b.behaviours.some((x) => x.name === this.editing)) this.editing = b.active;
    const id = r.id;
    const save = h("button", { id: "behaviour-save", title: "download this robot's behaviours as YAML" }, "Save");
    save.addEventListener("click", () => this.save_(id));
    const load = h("button", { id: "behaviour-load", title: "replace this robot's behaviours with a YAML file" }, "Load…");
    load.addEventListener("click", () => this.fileInput.click());

    const list = h("div", { class: "behaviour-list", id: "behaviour-list" }, ...b.behaviours.map((bd) => {
      const radio = h("input", { type: "radio", name: "active-behaviour", value: bd.name,
        title: "make this the active behaviour" });
      radio.checked = bd.name === b.active;
      radio.addEventListener("change", () => {
        this.commands.behaviour(id, "SWITCH", { behaviour: bd.name });
        radio.blur();
      });
      const name = h("span", { class: "bname", title: "edit its schemas" }, bd.name, h("span", { class: "muted" },
        ` · ${bd.schemas.length} schema${bd.schemas.length === 1 ? "" : "s"}`));
      name.addEventListener("click", () => {
        this.editing = bd.name;
        this.seen = "";
      });
      const remove = h("button", { class: "ghost", title: `remove behaviour ${bd.name}`,
        disabled: bd.name === b.active }, "×");
      remove.addEventListener("click", () => this.commands.behaviour(id, "REMOVE", { behaviour: bd.name }));
      return h("div", { class: `behaviour-item${bd.name === this.editing ? " editing" : ""}`, dataset: { behaviour: bd.name } },
        radio, name, remove);
    }));
    const newName = h("input", { type: "text", placeholder: "new behaviour", size: "12", id: "new-behaviour-name" });
    const add = h("button", {}, "Add behaviour");
    add.addEventListener("click", () => {
      const n = newName.value.trim();
      if (n) this.commands.behaviour(id, "ADD", { behaviour: n });
      newName.value = "";
    });
    const bd = b.behaviours.find((x) => x.name === this.editing);
    this.root.replaceChildren(
      h("h2", {}, h("span", {}, "Behaviours"), h("span", { class: "muted" }, `rev ${b.revision}`),
        h("span", { class: "spacer" }), save, load),
      list,
      h("div", { class: "row" }, newName, add),
      bd ? this.schemaEditor_(id, b, bd) : "");
  }

  schemaEditor_(id, set, bd) {
    const types = new Map(set.schema_types.map((t) => [t.type, t]));
    const schemas = bd.schemas.map((sc) => {
      const t = types.get(sc.type);
      const remove = h("button", { class: "ghost", title: `remove ${sc.name}` }, "remove");
      remove.addEventListener("click", () =>
        this.commands.behaviour(id, "REMOVE_SCHEMA", { behaviour: bd.name, schema: sc.name }));
      const specs = t ? t.params : [{ name: "gain", min: 0, max: Math.max(100, sc.gain * 2), unit: "", description: "" }];
      const values = new Map(sc.params.map((p) => [p.name, p.value]));
      values.set("gain", sc.gain);
      const rows = specs.map((spec) => this.slider_(id, bd.name, sc.name, spec, values.get(spec.name) ?? spec.default_value));
      return h("div", { class: "schema", dataset: { schema: sc.name } },
        h("header", {}, h("b", {}, sc.name), h("span", { class: "muted", title: t ? t.description : "" }, sc.type), remove),
        ...rows);
    });
    const typeSelect = h("select", { title: "schema type" },
      ...set.schema_types.map((t) => h("option", { value: t.type, title: t.description }, t.type)));
    const name = h("input", { type: "text", placeholder: "name", size: "10" });
    const add = h("button", {}, "Add schema");
    add.addEventListener("click", () => {
      const type = typeSelect.value;
      let n = name.value.trim();
      if (!n) {
        n = type;
        for (let k = 2; bd.schemas.some((x) => x.name === n); k++) n = `${type}_${k}`;
      }
      this.commands.behaviour(id, "ADD_SCHEMA", { behaviour: bd.name, schema: n, schema_type: type });
      name.value = "";
    });
    return h("div", { id: "schema-editor" },
      h("h3", {}, `Schemas of ${bd.name}${bd.name === set.active ? " (active)" : ""}`),
      ...schemas,
      schemas.length ? "" : h("div", { class: "empty" }, "no schemas: this behaviour does nothing"),
      h("div", { class: "row" }, typeSelect, name, add));
  }

  slider_(id, behaviour, schema, spec, value) {
    const span = spec.max - spec.min;
    const input = h("input", { type: "range", min: String(spec.min), max: String(spec.max),
      step: String(span > 0 ? span / 200 : 1), dataset: { param: spec.name } });
    input.value = String(value);
    const out = h("output", {}, `${fmt(value)}${spec.unit ? " " + spec.unit : ""}`);
    input.addEventListener("pointerdown", () => (this.dragging = true));
    input.addEventListener("input", () => setText(out, `${fmt(Number(input.value))}${spec.unit ? " " + spec.unit : ""}`));
    input.addEventListener("change", () => {
      this.commands.behaviour(id, "SET_PARAM", { behaviour, schema, param: spec.name, value: Number(input.value) });
      this.dragging = false;
      input.blur();
    });
    return h("label", { class: "param", title: `${spec.description || spec.name} (${fmt(spec.min)} .. ${fmt(spec.max)}` +
      `${spec.unit ? " " + spec.unit : ""})` }, h("span", {}, spec.name), input, out);
  }

  async save_(id) {
    const entry = this.commands.behaviour(id, "SAVE");
    const done = await entry.done;
    if (done.state === "accepted" && done.detail) download(`${id}-behaviours.yaml`, done.detail);
    else if (done.state === "accepted") this.toast({ title: "Nothing to save", text: "the reply carried no YAML", cls: "rejected" });
  }

  async load_() {
    const f = this.fileInput.files && this.fileInput.files[0];
    this.fileInput.value = "";
    const id = this.store.controlled;
    if (!f || !id) return;
    const text = await f.text();
    this.commands.behaviour(id, "LOAD", { document: text });
  }
}

// The scalar fields of the set-up panel: build them, fill them from the description (SI), write user
// input back (engineering units -> SI), and show the API's field errors next to the field they name.

import { UNITS, fmtInput } from "./units.js";
import { getPath, setPath, deletePath, normalisePath } from "./paths.js";

// target "spec" fields go into the description, "options" into the model options of a run.
export const GROUPS = [
  { id: "operation", title: "Operation", fields: [
    { path: "name", label: "Name", type: "text" },
    { path: "cycle", label: "Working cycle", type: "select", choices: [["four_stroke", "four-stroke"], ["two_stroke", "two-stroke"]] },
    { path: "speed_rpm", label: "Speed n", unit: "rpm" },
  ] },
  { id: "geometry", title: "Geometry", fields: [
    { path: "geometry.crank_radius_m", label: "Crank radius r", unit: "mm" },
    { path: "geometry.rod_length_m", label: "Rod length l", unit: "mm" },
    { path: "geometry.bore_m", label: "Bore d", unit: "mm" },
    { path: "geometry.pin_offset_m", label: "Pin offset e", unit: "mm" },
  ] },
  { id: "masses", title: "Masses", fields: [
    { path: "masses.piston_kg", label: "Piston mass m", unit: "kg" },
    { path: "masses.rod_kg", label: "Rod mass", unit: "kg" },
    { path: "masses.rod_inertia_kgm2", label: "Rod inertia", unit: "kgm2" },
    { path: "masses.rod_cg_from_big_end_m", label: "Rod CG from big end", unit: "mm" },
    { path: "masses.crank_inertia_kgm2", label: "Crank inertia J_C", unit: "kgm2" },
    { path: "masses.crank_rotating_kg", label: "Crank rotating mass", unit: "kg" },
  ] },
  { id: "flywheel", title: "Flywheel and load", fields: [
    { path: "flywheel.inertia_kgm2", label: "Flywheel inertia J_F", unit: "kgm2" },
    { path: "flywheel.stiffness_nm_per_rad", label: "Flywheel shaft stiffness (blank: lumped)", unit: "knm_rad", optional: true },
    { path: "load.kind", label: "Load kind", type: "select", choices: [["mean_gas", "mean gas moment"], ["constant", "constant moment"], ["damping", "speed-proportional (damping)"], ["none", "none"]] },
    { path: "load.moment_nm", label: "Load moment", unit: "nm", showIf: (s) => s.load?.kind === "constant" },
    { path: "load.coefficient_nms_per_rad", label: "Load coefficient", unit: "nms_rad", showIf: (s) => s.load?.kind === "damping" },
  ] },
  { id: "gas", title: "Gas pressure", fields: [
    { path: "gas.kind", label: "Gas pressure source", type: "select", choices: [["default", "default curve"], ["none", "none"], ["table", "uploaded tables"]] },
    { path: "gas.harmonics", label: "Fourier harmonics", unit: "count", integer: true },
    { path: "gas.crankcase_pressure_pa", label: "Crankcase pressure", unit: "bar" },
  ] },
  { id: "solver", title: "Solver settings", target: "options", fields: [
    { path: "steps_per_rev", label: "Steps per revolution", unit: "count", integer: true },
    { path: "settle_cycles", label: "Settle cycles", unit: "count", integer: true },
    { path: "cycles", label: "Kept cycles", unit: "count", integer: true },
    { path: "rho_inf", label: "Numerical damping rho_inf", unit: "count" },
    { path: "frahme", label: "Frahme inertia (frequency)", type: "select", boolean: true, choices: [["true", "on"], ["false", "off"]] },
    { path: "static_moments", label: "Static moments (frequency)", type: "select", choices: [["include", "include"], ["exclude", "exclude (V-Engine)"]] },
    { path: "speed_from_rpm", label: "Sweep / run-up from", unit: "rpm" },
    { path: "speed_to_rpm", label: "Sweep / run-up to", unit: "rpm" },
    { path: "speed_step_rpm", label: "Sweep step", unit: "rpm" },
    { path: "rate_rpm_per_s", label: "Run-up rate (MBS run-up)", unit: "rpm_s" },
  ] },
];

export const DEFAULT_OPTIONS = {
  steps_per_rev: 400, settle_cycles: 2, cycles: 1, rho_inf: 0.9,
  frahme: true, static_moments: "include", speed_from_rpm: 1000, speed_to_rpm: 7000, speed_step_rpm: 10, rate_rpm_per_s: 2000,
};

const idFor = (target, path) => `f-${target}-${path.replace(/[^a-z0-9]+/gi, "-")}`;

function fieldElement(def, target) {
  const id = idFor(target, def.path);
  const row = document.createElement("div");
  row.className = "field";
  row.dataset.field = def.path;
  const label = document.createElement("label");
  label.htmlFor = id;
  const unit = def.unit && def.unit !== "count" ? ` [${UNITS[def.unit].label}]` : "";
  label.textContent = def.label + unit;
  let input;
  if (def.type === "select") {
    input = document.createElement("select");
    for (const [value, text] of def.choices) input.add(new Option(text, value));
  } else {
    input = document.createElement("input");
    input.type = def.type === "text" ? "text" : "number";
    if (input.type === "number") input.step = "any";
    input.inputMode = def.integer ? "numeric" : "decimal";
  }
  input.id = id;
  input.dataset.path = def.path;
  input.dataset.target = target;
  const err = document.createElement("span");
  err.className = "err";
  err.id = `${id}-err`;
  err.setAttribute("aria-live", "polite");
  input.setAttribute("aria-describedby", err.id);
  row.append(label, input, err);
  return row;
}

/** Build the groups into `root`; `onEdit.state()` gives `{spec, options}`, `onEdit.changed(path)` is told of edits. */
export function buildForm(root, onEdit) {
  const byPath = new Map();
  for (const group of GROUPS) {
    const target = group.target ?? "spec";
    const fs = document.createElement("fieldset");
    fs.id = `group-${group.id}`;
    const legend = document.createElement("legend");
    legend.textContent = group.title;
    fs.append(legend);
    const grid = document.createElement("div");
    grid.className = "fields";
    for (const def of group.fields) {
      const row = fieldElement(def, target);
      grid.append(row);
      byPath.set(`${target}:${def.path}`, { def, row, input: row.querySelector("input,select") });
    }
    fs.append(grid);
    root.append(fs);
  }
  root.addEventListener("input", (event) => {
    const input = event.target;
    const entry = byPath.get(`${input.dataset.target}:${input.dataset.path}`);
    if (!entry) return;
    const { def } = entry;
    const state = onEdit.state();
    const obj = input.dataset.target === "options" ? state.options : state.spec;
    const raw = input.value.trim();
    if (def.type === "text" || def.type === "select") {
      setPath(obj, def.path, def.boolean ? input.value === "true" : input.value);
      if (def.path === "load.kind") fixLoad(state.spec);
      if (def.path === "gas.kind" && input.value !== "table") setPath(state.spec, "gas.tables", []);
    } else if (raw === "" && def.optional) {
      deletePath(obj, def.path);
    } else {
      const value = Number(raw);
      // An unparsable number goes to the API as null, which names the field in its error.
      setPath(obj, def.path, raw === "" || !Number.isFinite(value) ? null : UNITS[def.unit].toSI(value));
    }
    onEdit.changed(def.path);
  });
  return {
    /** Fill every field from the state (SI -> engineering units) and show/hide conditional ones. */
    fill(state) {
      for (const { def, row, input } of byPath.values()) {
        const obj = input.dataset.target === "options" ? state.options : state.spec;
        const value = getPath(obj, def.path);
        if (document.activeElement !== input) {
          if (def.type === "text" || def.type === "select") input.value = value === undefined || value === null ? (def.choices?.[0]?.[0] ?? "") : String(value);
          else input.value = typeof value === "number" ? fmtInput(UNITS[def.unit].fromSI(value)) : "";
        }
        row.hidden = def.showIf ? !def.showIf(state.spec) : false;
      }
    },
  };
}

/** `load` holds only the value of its kind (the API rejects the others). */
function fixLoad(spec) {
  const load = spec.load ?? (spec.load = { kind: "mean_gas" });
  if (load.kind !== "constant") delete load.moment_nm;
  else if (load.moment_nm === undefined) load.moment_nm = 0;
  if (load.kind !== "damping") delete load.coefficient_nms_per_rad;
  else if (load.coefficient_nms_per_rad === undefined) load.coefficient_nms_per_rad = 0.1;
}

/**
 * Show field errors `[{path, message}]` next to the input whose data-path is that path (or the closest
 * one: an input whose path starts with it, or the longest input path it starts with). Returns the
 * errors no input claimed, for the general message area.
 */
export function showFieldErrors(errors) {
  for (const input of document.querySelectorAll("[data-path][aria-invalid='true']")) {
    input.removeAttribute("aria-invalid");
  }
  for (const span of document.querySelectorAll(".err")) span.textContent = "";
  const unclaimed = [];
  for (const error of errors) {
    let path = normalisePath(error.path);
    const target = path.startsWith("options.") ? "options" : "spec";
    if (target === "options") path = path.slice("options.".length);
    const inputs = [...document.querySelectorAll(`[data-path][data-target='${target}']`)];
    const input = inputs.find((el) => el.dataset.path === path)
      ?? inputs.find((el) => el.dataset.path.startsWith(`${path}[`) || el.dataset.path.startsWith(`${path}.`))
      ?? inputs.filter((el) => path.startsWith(el.dataset.path)).sort((a, b) => b.dataset.path.length - a.dataset.path.length)[0];
    if (!input || input.closest("[hidden]")) {
      unclaimed.push(error);
      continue;
    }
    input.setAttribute("aria-invalid", "true");
    const span = document.getElementById(input.getAttribute("aria-describedby"));
    if (span) span.textContent = span.textContent ? `${span.textContent}; ${error.message}` : String(error.message);
  }
  return unclaimed;
}

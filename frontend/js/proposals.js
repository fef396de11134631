// Design proposals of the helper models, with a button that writes them into the set-up: damper-design (the
// tuned damper's damping, and stiffness for a tuned ring), flywheel-sizing (the flywheel inertia for the target
// cyclic irregularity) and balance (the description with its counterweights and balance shafts).
// One card lists the latest run of each of these models among the shown runs.

import { fieldAt, labelOf, unitOf } from "./schema.js";
import { fmt } from "./units.js";
import { showHint } from "./tables.js";

const PROPOSERS = ["damper-design", "flywheel-sizing", "balance"]; // Models whose result proposes a set-up change.

/** "Damping [Nm s/rad] 51.67" from the schema's label and display unit of a description field. */
function valueText(path, si) {
  const fs = fieldAt(path);
  return `${labelOf(fs, path.split(".").pop())} ${fmt(unitOf(fs).fromSI(si))}`;
}

/** `{text, apply(spec)}` of a run's proposal, or null when its result has none. */
export function proposalOf(run, models) {
  const sc = run.result?.scalars ?? {};
  if (run.model === "damper-design" && Number.isFinite(sc.damping_nms_per_rad)) {
    const index = run.options?.damper ?? models.find((m) => m.name === "damper-design")?.options?.damper ?? 0;
    const tuned = sc.kind === "tuned";
    const parts = [valueText("dampers[0].damping_nms_per_rad", sc.damping_nms_per_rad)];
    if (tuned) parts.push(valueText("dampers[0].stiffness_nm_per_rad", sc.stiffness_nm_per_rad), `tuned to ${fmt(sc.tuning_frequency_hz)} Hz`);
    const obj = `largest ${String(sc.objective ?? "").replaceAll("_", " ")}: ${fmt(sc.objective_without_nm)} without the damper, `
      + `${fmt(sc.objective_initial_nm)} as given, ${fmt(sc.objective_optimum_nm)} tuned`;
    return {
      text: `Damper ${index + 1} (${sc.damper ?? ""}): ${parts.join(", ")}; ${obj} (${sc.evaluations ?? "?"} evaluations).`,
      apply: (spec) => {
        const d = spec.dampers?.[index];
        if (!d) throw new Error(`the set-up has no damper ${index + 1}`);
        d.damping_nms_per_rad = sc.damping_nms_per_rad;
        if (tuned) d.stiffness_nm_per_rad = sc.stiffness_nm_per_rad;
      },
    };
  }
  if (run.model === "flywheel-sizing" && Number.isFinite(sc.flywheel_inertia_kgm2)) {
    return {
      text: `${valueText("flywheel.inertia_kgm2", sc.flywheel_inertia_kgm2)} for a cyclic irregularity of ${fmt(sc.cyclic_irregularity, 3)}`
        + ` (target ${fmt(sc.target_irregularity, 3)}; the excess-work estimate says ${fmt(sc.excess_work_estimate_kgm2)} kg m²).`,
      apply: (spec) => { (spec.flywheel ??= {}).inertia_kgm2 = sc.flywheel_inertia_kgm2; },
    };
  }
  if (run.model === "balance" && sc.balanced_description && typeof sc.balanced_description === "object") {
    const b = sc.balanced_description.balancing ?? {};
    const count = (k) => (Array.isArray(b[k]) ? b[k].length : 0);
    return {
      text: `Balanced set-up: ${count("counterweights")} counterweight(s), ${count("balance_shafts")} balance shaft(s)`
        + ` (added: ${fmt(sc.counterweights_added ?? 0)} counterweight(s), ${fmt(sc.balance_shafts_added ?? 0)} shaft(s)).`,
      apply: (spec) => { spec.balancing = structuredClone(b); },
    };
  }
  return null;
}

/** The proposals card: one line per proposing model's latest shown run, each with its Apply button. */
export function renderProposals(container, runs, models, apply) {
  if (!container) return;
  const latest = PROPOSERS.map((m) => [...runs].reverse().find((r) => r.model === m)).filter(Boolean);
  const items = latest.map((run) => [run, proposalOf(run, models)]).filter(([, p]) => p);
  if (!items.length) {
    showHint(container, "Run Damper design, Flywheel sizing or Balance: their proposals appear here, ready to apply to the set-up.");
    return;
  }
  const list = document.createElement("ul");
  list.className = "proposals";
  for (const [run, p] of items) {
    const li = document.createElement("li");
    li.dataset.model = run.model;
    const text = document.createElement("span");
    text.textContent = `${run.name}: ${p.text}`;
    const button = document.createElement("button");
    button.type = "button";
    button.textContent = "Apply to set-up";
    button.className = "apply";
    const err = document.createElement("span");
    err.className = "err";
    button.addEventListener("click", () => {
      try {
        apply(p.apply);
        err.textContent = "";
        button.textContent = "Applied";
      } catch (e) {
        err.textContent = e.message;
      }
    });
    li.append(text, " ", button, err);
    list.append(li);
  }
  container.replaceChildren(list);
}

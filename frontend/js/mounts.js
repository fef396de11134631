// Engine mounts in the results: the block's reactions at its mounts from the latest kinetostatic (or balance,
// or compare) run that carries them (series mount_force_vertical_n / mount_force_lateral_n, one array per mount;
// scalars mount_names and their means, amplitudes and largest magnitude): a table per mount and the forces
// over the shaft angle, vertical solid and lateral dotted, one colour per mount.

import { splitResult } from "./results.js";
import { fieldAt, labelOf, unitOf } from "./schema.js";
import { fmt } from "./units.js";
import { showHint } from "./tables.js";

const UIREVISION = "mounts"; // Keeps the user's zoom across redraws.
const COLOURS = ["#5d4037", "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#e377c2"];
const POSITIONS = ["axial_position_m", "lateral_position_m", "vertical_position_m"]; // columns from the schema

/** `{run, part}` of the latest run whose result holds mount forces, or null. */
export function mountPart(runs) {
  for (const run of [...runs].reverse()) {
    const part = splitResult(run.result).find((p) => Array.isArray(p.series.mount_force_vertical_n) && p.series.mount_force_vertical_n.length);
    if (part) return { run, part };
  }
  return null;
}

function cell(row, text, cls = "") {
  const td = row.insertCell();
  td.textContent = text;
  if (cls) td.className = cls;
}

/** Table and plot of the mount reactions of the latest run that has them (else a hint). */
export function drawMounts(runs, bodyEl, plotEl, cycleDeg, spec) {
  if (!bodyEl || !plotEl || !globalThis.Plotly) return;
  const found = mountPart(runs);
  const card = bodyEl.closest(".card");
  if (!found) {
    const given = spec?.mounts?.length ?? 0;
    showHint(bodyEl, given
      ? `Run Kinetostatic to see the forces at the ${given} engine mount${given > 1 ? "s" : ""} of the set-up.`
      : "No engine mounts in the set-up: add at least 3 (set-up, Engine mounts) and run Kinetostatic to see the block's reactions.");
    globalThis.Plotly.purge(plotEl);
    plotEl.hidden = true;
    if (card) card.dataset.mounts = "0";
    return;
  }
  const { run, part } = found;
  const s = part.series, sc = part.scalars;
  const names = Array.isArray(sc.mount_names) ? sc.mount_names : s.mount_force_vertical_n.map((_, k) => `mount ${k + 1}`);
  const mounts = run.spec.mounts ?? [];
  const table = document.createElement("table");
  table.className = "orders-table mounts-table";
  table.createCaption().textContent = `${run.name}: forces the block hands its mounts`;
  const head = table.createTHead().insertRow();
  const headings = ["mount", ...POSITIONS.map((f) => labelOf(fieldAt(`mounts[0].${f}`), f)), "vertical mean [N]", "vertical amplitude [N]",
    "lateral mean [N]", "lateral amplitude [N]", "largest |F| [N]"];
  for (const h of headings) head.append(Object.assign(document.createElement("th"), { textContent: h, scope: "col" }));
  const body = table.createTBody();
  names.forEach((name, k) => {
    const row = body.insertRow();
    row.dataset.mount = String(k + 1);
    const sw = document.createElement("span");
    sw.className = "swatch";
    sw.style.background = COLOURS[k % COLOURS.length];
    const th = document.createElement("th");
    th.scope = "row";
    th.append(sw, `${k + 1} ${name}`);
    row.append(th);
    for (const f of POSITIONS) {
      const unit = unitOf(fieldAt(`mounts[0].${f}`));
      const v = mounts[k]?.[f] ?? 0;
      cell(row, fmt(unit.fromSI(v)), "num");
    }
    for (const key of ["mount_force_vertical_mean_n", "mount_force_vertical_amplitude_n", "mount_force_lateral_mean_n",
      "mount_force_lateral_amplitude_n", "mount_force_max_n"]) {
      cell(row, Array.isArray(sc[key]) ? fmt(Math.abs(sc[key][k]) < 1e-6 ? 0 : sc[key][k]) : "–", "num");
    }
  });
  const note = document.createElement("p");
  note.className = "muted small";
  note.textContent = typeof sc.mount_rule === "string" ? `Model: ${sc.mount_rule}.` : "";
  bodyEl.replaceChildren(table, note);
  if (card) card.dataset.mounts = String(names.length);

  const traces = [];
  names.forEach((name, k) => {
    const colour = COLOURS[k % COLOURS.length];
    for (const [key, dir, dash] of [["mount_force_vertical_n", "vertical", "solid"], ["mount_force_lateral_n", "lateral", "dot"]]) {
      const y = s[key]?.[k];
      if (!Array.isArray(y) || y.length !== s.shaft_deg.length) continue;
      traces.push({ type: "scatter", mode: "lines", name: `${k + 1} ${name}, ${dir}`, x: Float64Array.from(s.shaft_deg), y: Float64Array.from(y),
        line: { color: colour, dash, width: 1.8 }, hovertemplate: `%{x:.1f}°, %{y:.4g} N<extra>${name} ${dir}</extra>` });
    }
  });
  plotEl.hidden = false;
  globalThis.Plotly.react(plotEl, traces, {
    uirevision: UIREVISION, margin: { l: 60, r: 12, t: 6, b: 42 }, font: { family: "system-ui, sans-serif", size: 12 },
    xaxis: { title: { text: "Shaft angle [°]" }, range: [0, cycleDeg], dtick: cycleDeg / 8, zeroline: false },
    yaxis: { title: { text: "Mount force [N]" }, automargin: true },
    legend: { orientation: "v", x: 1.01, xanchor: "left", y: 1, font: { size: 10 } },
    paper_bgcolor: "rgba(0,0,0,0)", plot_bgcolor: "#fff",
  }, { displaylogo: false, responsive: true });
}

// Plotly figures: traces built from the kept runs, drawn with Plotly.react and a constant uirevision
// so that a user's zoom survives new data. Model colours are fixed; runs differ by dash.

import { splitResult, criticalSpeeds, naturalFrequencies, modeShapes } from "./results.js";
import { fmt } from "./units.js";

const UIREVISION = "cranksim"; // constant: zoom and legend state survive Plotly.react

export const MODEL_STYLE = {
  mbs: { label: "MBS", color: "#d62728" },
  "mbs-runup": { label: "MBS run-up", color: "#ff7f0e" },
  kinetostatic: { label: "kinetostatic", color: "#1f77b4" },
  analytic: { label: "analytic", color: "#2ca02c" },
  frequency: { label: "frequency", color: "#9467bd" },
  "frequency-sweep": { label: "frequency sweep", color: "#9467bd" },
  compare: { label: "Compare", color: "#555555" },
};
const DASHES = ["solid", "dash", "dot", "dashdot", "longdash", "longdashdot"];
const PALETTE = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d", "#666666"];
const CONFIG = { displaylogo: false, responsive: true, modeBarButtonsToRemove: ["select2d", "lasso2d"] };

export const ANGLE_PLOTS = [
  { id: "plot-omega", title: "Angular velocity of crank 1", y: "ω₁ [rad/s]" },
  { id: "plot-force", title: "Free force", y: "Free force [N]" },
  { id: "plot-torque", title: "Torque", y: "Torque [Nm]" },
  { id: "plot-section", title: "Torsional moment per section", y: "Section moment [Nm]" },
];
export const OTHER_PLOTS = [
  { id: "plot-sweep", title: "Torsional response against speed", x: "Speed [rpm]", y: "Section moment amplitude [Nm]" },
  { id: "plot-campbell", title: "Campbell diagram", x: "Speed [rpm]", y: "Frequency [Hz]" },
  { id: "plot-modes", title: "Mode shapes", x: "Inertia", y: "Relative amplitude [–]" },
  { id: "plot-piston", title: "Piston displacement", x: "Shaft angle [°]", y: "Piston travel [mm]" },
];

const f64 = (a) => Float64Array.from(a);
const seriesLen = (s) => s.shaft_deg?.length ?? 0;

function baseLayout(xTitle, yTitle, empty) {
  const layout = {
    uirevision: UIREVISION,
    margin: { l: 64, r: 16, t: 8, b: 44 },
    xaxis: { title: { text: xTitle }, zeroline: false, automargin: true },
    yaxis: { title: { text: yTitle }, automargin: true },
    legend: { orientation: "h", x: 0, y: 1.02, yanchor: "bottom", font: { size: 11 } },
    font: { family: "system-ui, sans-serif", size: 12 },
    paper_bgcolor: "rgba(0,0,0,0)",
    plot_bgcolor: "#fff",
    showlegend: true,
    annotations: [],
    shapes: [],
  };
  if (empty) layout.annotations.push({ text: empty, xref: "paper", yref: "paper", x: 0.5, y: 0.5, showarrow: false, font: { color: "#888" } });
  return layout;
}

function angleLayout(yTitle, cycleDeg, empty) {
  const layout = baseLayout("Shaft angle [°]", yTitle, empty);
  Object.assign(layout.xaxis, { range: [0, cycleDeg], dtick: cycleDeg / 8 });
  return layout;
}

function line(part, run, x, y, suffix = "", extra = {}) {
  const style = MODEL_STYLE[part.model] ?? { label: part.model, color: "#333" };
  return {
    type: "scatter",
    mode: "lines",
    name: `${style.label}${suffix} · ${run.tag}`,
    x: f64(x),
    y: f64(y),
    line: { color: extra.color ?? style.color, dash: DASHES[run.dash % DASHES.length], width: extra.width ?? 1.8 },
    opacity: extra.opacity ?? 1,
    legendgroup: `${run.key}-${part.model}`,
    meta: { run: run.key, model: part.model },
    hovertemplate: `%{x:.1f}, %{y:.4g}<extra>${style.label}</extra>`,
  };
}

/** Traces of the four shaft-angle plots for the visible runs: `{plotId: [trace]}`. */
export function angleTraces(runs, section) {
  const out = Object.fromEntries(ANGLE_PLOTS.map((p) => [p.id, []]));
  for (const run of runs) {
    for (const part of splitResult(run.result)) {
      const s = part.series;
      const n = seriesLen(s);
      if (!n) continue;
      const x = s.shaft_deg;
      if (Array.isArray(s.omega_rad_s) && s.omega_rad_s.length === n) out["plot-omega"].push(line(part, run, x, s.omega_rad_s));
      else if (Number.isFinite(part.scalars.omega_rad_s) && part.model === "kinetostatic") {
        out["plot-omega"].push(line(part, run, x, new Array(n).fill(part.scalars.omega_rad_s)));
      }
      if (s.free_force_vertical_n?.length === n) out["plot-force"].push(line(part, run, x, s.free_force_vertical_n, " vertical"));
      if (s.free_force_horizontal_n?.length === n && s.free_force_horizontal_n.some((v) => Math.abs(v) > 1e-9)) {
        out["plot-force"].push(line(part, run, x, s.free_force_horizontal_n, " horizontal", { opacity: 0.55 }));
      }
      if (s.torque_nm?.length === n) out["plot-torque"].push(line(part, run, x, s.torque_nm));
      if (Array.isArray(s.section_moment_nm)) {
        s.section_moment_nm.forEach((arr, k) => {
          if (!Array.isArray(arr) || arr.length !== n) return;
          if (section !== "all" && Number(section) !== k + 1) return;
          const many = s.section_moment_nm.length > 1;
          out["plot-section"].push(line(part, run, x, arr, ` section ${k + 1}`,
            { opacity: section === "all" && many ? 1 - 0.6 * k / (s.section_moment_nm.length - 1 || 1) : 1 }));
        });
      }
    }
  }
  return out;
}

function sweepFigure(runs, section) {
  const traces = [];
  const shapes = [];
  for (const run of runs) {
    for (const part of splitResult(run.result)) {
      const s = part.series;
      if (!Array.isArray(s.speed_rpm) || !Array.isArray(s.section_moment_amplitude_nm)) continue;
      s.section_moment_amplitude_nm.forEach((arr, k) => {
        if (!Array.isArray(arr) || arr.length !== s.speed_rpm.length) return;
        if (section !== "all" && Number(section) !== k + 1) return;
        traces.push(line(part, run, s.speed_rpm, arr, ` section ${k + 1}`, { color: PALETTE[k % PALETTE.length] }));
      });
      const crit = criticalSpeeds(part);
      if (crit.length) {
        const top = Math.max(...s.section_moment_amplitude_nm.flat().filter(Number.isFinite), 1);
        traces.push({
          type: "scatter", mode: "markers+text", name: `critical speeds · ${run.tag}`,
          x: crit.map((c) => c.speed_rpm), y: crit.map(() => top * 1.05),
          text: crit.map((c) => `${fmt(c.order, 3)}`), textposition: "top center",
          marker: { symbol: "triangle-down", size: 9, color: "#444" },
          hovertemplate: crit.map((c) => `order ${c.order}, mode ${c.mode}: ${fmt(c.speed_rpm)} rpm<extra></extra>`),
        });
        for (const c of crit) shapes.push({ type: "line", xref: "x", yref: "paper", x0: c.speed_rpm, x1: c.speed_rpm, y0: 0, y1: 1, line: { color: "#999", width: 1, dash: "dot" } });
      }
    }
  }
  const def = OTHER_PLOTS[0];
  const layout = baseLayout(def.x, def.y, traces.length ? "" : "Run Speed sweep to see the response against speed");
  layout.shapes = shapes;
  return [traces, layout];
}

function campbellFigure(runs, options) {
  const traces = [];
  let range = [options.speed_from_rpm ?? 1000, options.speed_to_rpm ?? 7000];
  const orders = new Set();
  let freqs = [];
  let crit = [];
  let tag = "";
  for (const run of runs) {
    for (const part of splitResult(run.result)) {
      const f = naturalFrequencies(part);
      if (!f.length) continue;
      freqs = f;
      tag = run.tag;
      if (Array.isArray(part.series.speed_rpm) && part.series.speed_rpm.length) {
        range = [Math.min(...part.series.speed_rpm), Math.max(...part.series.speed_rpm)];
      }
      crit = criticalSpeeds(part);
      crit.forEach((c) => orders.add(c.order));
    }
  }
  if (freqs.length) {
    if (!orders.size) for (let k = 0.5; k <= 6; k += 0.5) orders.add(k);
    const fmax = Math.max(...freqs) * 1.3;
    for (const k of [...orders].sort((a, b) => a - b)) {
      const x1 = Math.min(range[1], (fmax * 60) / k);
      traces.push({ type: "scatter", mode: "lines", name: `order ${fmt(k, 3)}`, x: [range[0], x1], y: [(k * range[0]) / 60, (k * x1) / 60],
        line: { color: "#aaa", width: 1, dash: "dot" }, showlegend: false, hovertemplate: `order ${fmt(k, 3)}<extra></extra>` });
    }
    freqs.forEach((f, j) => traces.push({ type: "scatter", mode: "lines", name: `mode ${j + 1}: ${fmt(f)} Hz · ${tag}`, x: range, y: [f, f],
      line: { color: PALETTE[j % PALETTE.length], width: 2 } }));
    if (crit.length) {
      traces.push({ type: "scatter", mode: "markers", name: "critical speeds", x: crit.map((c) => c.speed_rpm), y: crit.map((c) => (c.order * c.speed_rpm) / 60),
        marker: { size: 8, color: "#000", symbol: "circle-open" }, hovertemplate: crit.map((c) => `order ${c.order}, mode ${c.mode}: ${fmt(c.speed_rpm)} rpm<extra></extra>`) });
    }
  }
  const def = OTHER_PLOTS[1];
  const layout = baseLayout(def.x, def.y, traces.length ? "" : "Run Frequency or Speed sweep for natural frequencies");
  layout.xaxis.range = range;
  return [traces, layout];
}

function modesFigure(runs) {
  const traces = [];
  for (const run of runs) {
    for (const part of splitResult(run.result)) {
      const shapes = modeShapes(part);
      const f = naturalFrequencies(part);
      shapes.forEach((shape, j) => {
        const label = f[j] !== undefined ? `${fmt(f[j])} Hz` : `mode ${j + 1}`;
        traces.push({ type: "scatter", mode: "lines+markers", name: `mode ${j + 1} (${label}) · ${run.tag}`,
          x: shape.map((_, i) => `inertia ${i + 1}`), y: f64(shape), line: { color: PALETTE[j % PALETTE.length], dash: DASHES[run.dash % DASHES.length] } });
      });
    }
  }
  const def = OTHER_PLOTS[2];
  return [traces, baseLayout(def.x, def.y, traces.length ? "" : "Run Frequency to see the mode shapes")];
}

function pistonFigure(runs, cycleDeg) {
  const traces = [];
  for (const run of runs) {
    const part = splitResult(run.result).find((p) => Array.isArray(p.series.cylinders) && p.series.cylinders.length);
    if (!part) continue;
    part.series.cylinders.forEach((cyl, i) => {
      if (!Array.isArray(cyl.piston_travel_m) || cyl.piston_travel_m.length !== seriesLen(part.series)) return;
      traces.push(line(part, run, part.series.shaft_deg, cyl.piston_travel_m.map((v) => v * 1000), ` cylinder ${i + 1}`, { color: PALETTE[i % PALETTE.length] }));
    });
  }
  return [traces, angleLayout(OTHER_PLOTS[3].y, cycleDeg, traces.length ? "" : "Run a model to see piston travel")];
}

/** Draw every result plot from the visible runs. */
export function drawResults(runs, { section = "1", sweepSection = "all", options = {}, cycleDeg = 720 } = {}) {
  const traces = angleTraces(runs, section);
  for (const p of ANGLE_PLOTS) {
    const empty = traces[p.id].length ? "" : p.id === "plot-section" ? "Run MBS, Frequency or Compare for section moments" : "Run Kinetostatic, MBS or Compare";
    globalThis.Plotly.react(p.id, traces[p.id], angleLayout(p.y, cycleDeg, empty), CONFIG);
  }
  globalThis.Plotly.react("plot-sweep", ...sweepFigure(runs, sweepSection), CONFIG);
  globalThis.Plotly.react("plot-campbell", ...campbellFigure(runs, options), CONFIG);
  globalThis.Plotly.react("plot-modes", ...modesFigure(runs), CONFIG);
  globalThis.Plotly.react("plot-piston", ...pistonFigure(runs, cycleDeg), CONFIG);
}

/** The gas preview: cylinder-1 pressure [bar] and total gas moment [Nm] from a kinetostatic result. */
export function drawGasPreview(divId, result, spec) {
  const traces = [];
  const s = result?.series;
  const cycleDeg = spec.cycle === "two_stroke" ? 360 : 720;
  if (s?.cylinders?.length && spec.geometry) {
    const area = (Math.PI * spec.geometry.bore_m ** 2) / 4;
    const pcc = spec.gas?.crankcase_pressure_pa ?? 1e5;
    const force = s.cylinders[0].gas_force_n;
    if (Array.isArray(force)) {
      traces.push({ type: "scatter", mode: "lines", name: "pressure, cylinder 1 [bar]", x: f64(s.shaft_deg), y: f64(force.map((F) => (F / area + pcc) / 1e5)), line: { color: "#d62728" } });
    }
    const moment = s.gas_torque_nm ?? s.cylinders[0].gas_moment_nm;
    if (Array.isArray(moment)) {
      traces.push({ type: "scatter", mode: "lines", name: "gas moment, all cylinders [Nm]", x: f64(s.shaft_deg), y: f64(moment), yaxis: "y2", line: { color: "#1f77b4" } });
    }
  }
  for (const [j, t] of (spec.gas?.kind === "table" ? spec.gas.tables ?? [] : []).entries()) {
    traces.push({ type: "scatter", mode: "markers", name: `table ${j + 1} (${fmt(t.speed_rpm)} rpm) [bar]`, x: t.crank_deg, y: t.pressure_pa.map((p) => p / 1e5), marker: { size: 3, color: PALETTE[j % PALETTE.length] } });
  }
  const layout = angleLayout("Pressure [bar]", cycleDeg, traces.length ? "" : "Preview appears when the set-up is valid");
  layout.margin = { l: 52, r: 56, t: 8, b: 40 };
  layout.yaxis2 = { title: { text: "Gas moment [Nm]" }, overlaying: "y", side: "right", showgrid: false };
  layout.legend = { orientation: "h", x: 0, y: 1.02, yanchor: "bottom", font: { size: 10 } };
  globalThis.Plotly.react(divId, traces, layout, { ...CONFIG, displayModeBar: false });
}

export function downloadPng(divId, filename) {
  return globalThis.Plotly.downloadImage(divId, { format: "png", filename, width: 1200, height: 500 });
}

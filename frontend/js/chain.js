// A drawing of the torsional chain (issue 14): one disk per element, sized by its inertia, the shaft sections
// as springs between them, damper rings above their hubs, the dual-mass flywheel's primary and secondary with
// its arc spring, the driveline. Drawn from the description alone, so it follows every edit. Plain SVG.
// The chain is the frequency model's (engines/torsion/assembly.py), load side first:
//   load - flywheel secondary - flywheel (primary) - crank 1 ... crank n - free_end[0] ...
// a flywheel without its own stiffness is lumped on crank 1 (no disk of its own, crank 1 drawn larger).

import { cranksOf } from "./engine.js";

const NS = "http://www.w3.org/2000/svg";
const WIDTH = 480; // Width of the drawing [px].
const HEIGHT = 170; // Height [px].
const AXIS_Y = 105; // Height of the shaft line [px].
const R_MIN = 5, R_MAX = 34; // Disk radii [px]: r grows as J^(1/4) (a disk of constant thickness).
const RING_Y = 32; // Height of the damper rings [px].
const KIND_COLOUR = { load: "#8c564b", secondary: "#9467bd", flywheel: "#1f77b4", crank: "#2ca02c", free: "#ff7f0e",
  ring: "#d62728" };

function el(name, attrs = {}, text) {
  const node = document.createElementNS(NS, name);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, String(v));
  if (text !== undefined) node.textContent = text;
  return node;
}

/** The chain of a description: {main: [{name, kind, inertia, section}], rings: [{name, hub, inertia, tuned}]}. */
// `section`: what joins an element to the one before it ("shaft", "clutch", "dmf"; null for the first).
export function chainOf(spec) {
  const fw = spec.flywheel ?? {}, load = spec.load ?? {}, shaft = spec.crankshaft ?? {};
  const main = [];
  if (load.inertia_kgm2 != null) main.push({ name: "load", kind: "load", inertia: load.inertia_kgm2 });
  const dmf = fw.dual_mass;
  if (dmf) main.push({ name: "flywheel secondary", kind: "secondary", inertia: dmf.secondary_inertia_kgm2 ?? 0,
    section: "clutch" });
  const ownFlywheel = fw.stiffness_nm_per_rad != null;
  if (ownFlywheel) main.push({ name: dmf ? "flywheel primary" : "flywheel", kind: "flywheel", inertia: fw.inertia_kgm2 ?? 0,
    section: dmf ? "dmf" : "shaft" });
  const given = shaft.crank_inertias_kgm2;
  cranksOf(spec).forEach((_, j) => {
    const own = given?.[j] ?? spec.masses?.crank_inertia_kgm2 ?? 0;
    main.push({ name: `crank ${j + 1}`, kind: "crank", inertia: own + (j === 0 && !ownFlywheel ? fw.inertia_kgm2 ?? 0 : 0),
      section: j === 0 ? (ownFlywheel ? "shaft" : dmf ? "dmf" : null) : "shaft" });
  });
  for (const d of spec.free_end ?? []) main.push({ name: d.name || "free end", kind: "free", inertia: d.inertia_kgm2 ?? 0,
    section: "shaft" });
  if (main.length) main[0].section = null; // the section of an element joins it to the one before it
  const hubOf = (name) => (name === "flywheel" && !ownFlywheel ? "crank 1" : name === "flywheel" && dmf ? "flywheel primary" : name);
  const rings = (spec.dampers ?? []).map((d) => ({ name: d.name || "damper", hub: hubOf(d.attached_to),
    inertia: d.ring_inertia_kgm2 ?? 0, tuned: d.kind === "tuned" }));
  return { main, rings };
}

function spring(x0, x1, y, cls, colour) {
  const n = 8, amp = 6, pts = [[x0, y]];
  const a = x0 + (x1 - x0) * 0.2, b = x1 - (x1 - x0) * 0.2;
  for (let i = 0; i <= n; i++) pts.push([a + ((b - a) * i) / n, y + (i === 0 || i === n ? 0 : (i % 2 ? -amp : amp))]);
  pts.push([x1, y]);
  return el("polyline", { points: pts.map((p) => p.join(",")).join(" "), fill: "none", stroke: colour, "stroke-width": 1.6,
    class: cls });
}

function dashpot(x, y0, y1, cls) {
  const g = el("g", { class: cls });
  const m = (y0 + y1) / 2;
  g.append(el("line", { x1: x, y1: y0, x2: x, y2: m - 3, stroke: "#555" }));
  g.append(el("polyline", { points: `${x - 5},${m - 8} ${x - 5},${m + 2} ${x + 5},${m + 2} ${x + 5},${m - 8}`, fill: "none",
    stroke: "#555" }));
  g.append(el("line", { x1: x - 3, y1: m - 3, x2: x + 3, y2: m - 3, stroke: "#555", "stroke-width": 2 }));
  g.append(el("line", { x1: x, y1: m + 2, x2: x, y2: y1, stroke: "#555" }));
  return g;
}

/** Draw the chain of `spec` into `container` (replaces its content). */
export function drawChain(container, spec) {
  if (!container || !spec) return;
  const { main, rings } = chainOf(spec);
  const svg = el("svg", { viewBox: `0 0 ${WIDTH} ${HEIGHT}`, width: "100%", class: "chain", role: "img",
    "aria-label": "Torsional chain: one disk per element, sized by inertia" });
  const all = [...main, ...rings];
  const jMax = Math.max(1e-12, ...all.map((e) => e.inertia));
  const radius = (j) => R_MIN + (R_MAX - R_MIN) * Math.pow(Math.max(j, 0) / jMax, 0.25);
  const step = (WIDTH - 40) / Math.max(main.length, 1);
  const x = (i) => 20 + step * (i + 0.5);
  svg.append(el("line", { x1: 10, y1: AXIS_Y, x2: WIDTH - 10, y2: AXIS_Y, stroke: "#ccc" }));
  main.forEach((e, i) => {
    if (i > 0) {
      const dmf = e.section === "dmf";
      const x0 = x(i - 1) + 4, x1 = x(i) - 4;
      svg.append(spring(x0, x1, AXIS_Y, dmf ? "chain-spring dmf" : "chain-spring", dmf ? "#9467bd" : "#333"));
      if (dmf) svg.append(el("text", { x: (x0 + x1) / 2, y: AXIS_Y + 18, "text-anchor": "middle", "font-size": 8,
        fill: "#9467bd" }, "arc spring"));
    }
  });
  main.forEach((e, i) => {
    const r = radius(e.inertia);
    svg.append(el("ellipse", { cx: x(i), cy: AXIS_Y, rx: Math.max(3, r * 0.28), ry: r, fill: KIND_COLOUR[e.kind],
      "fill-opacity": 0.75, stroke: "#222", class: `chain-disk ${e.kind}`, "data-element": e.name,
      "data-inertia": e.inertia }));
    svg.append(el("text", { x: x(i), y: HEIGHT - 8 - (i % 2) * 11, "text-anchor": "middle", "font-size": 9 }, e.name));
  });
  const slot = {};
  for (const ring of rings) {
    const hub = main.findIndex((e) => e.name === ring.hub);
    if (hub < 0) continue;
    const k = (slot[hub] = (slot[hub] ?? 0) + 1) - 1;
    const cx = x(hub) + k * 16, r = radius(ring.inertia);
    const top = AXIS_Y - radius(main[hub].inertia);
    svg.append(el("circle", { cx, cy: RING_Y, r: Math.max(4, r * 0.6), fill: "none", stroke: KIND_COLOUR.ring,
      "stroke-width": 4, class: "chain-disk ring", "data-element": ring.name, "data-inertia": ring.inertia }));
    const low = RING_Y + Math.max(4, r * 0.6);
    svg.append(dashpot(cx + (ring.tuned ? 6 : 0), low, top, "chain-damper"));
    if (ring.tuned) svg.append(spring(cx - 6, cx - 6, low, "chain-spring ring-spring", "#333"),
      el("line", { x1: cx - 6, y1: low, x2: cx - 6, y2: top, stroke: "#333", "stroke-dasharray": "2 2" }));
    const right = cx > WIDTH * 0.6; // the label on the side with room
    svg.append(el("text", { x: right ? cx - 12 : cx + 12, y: RING_Y - 8, "font-size": 9, fill: KIND_COLOUR.ring,
      "text-anchor": right ? "end" : "start" },
      `${ring.name} (${ring.tuned ? "tuned" : "viscous"})`));
  }
  svg.append(el("text", { x: 6, y: 12, "font-size": 9, fill: "#666" }, "load side left; disk size ~ inertia^(1/4)"));
  container.replaceChildren(svg);
  container.dataset.signature = JSON.stringify([main, rings]);
  container.dataset.elements = String(all.length);
}

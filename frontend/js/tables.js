// Small DOM tables: the derived values of /api/validate and the Table-14 difference table.

import { derivedDisplay, fmt } from "./units.js";

/** Replace the content of `container` with a muted hint, e.g. what to run to fill a result card. */
export function showHint(container, text) {
  container.replaceChildren(Object.assign(document.createElement("p"), { className: "muted", textContent: text }));
}

/** Fill the <dl> with the derived quantities (SI names converted to display units). */
export function renderDerived(dl, derived) {
  dl.replaceChildren();
  const flat = [];
  for (const [name, value] of Object.entries(derived ?? {})) {
    // Nested values ({per_cylinder, total}) become one line each, the unit suffix kept at the end.
    if (value && typeof value === "object" && !Array.isArray(value)) {
      const m = name.match(/^(.*?)(_[a-z0-9]+)$/);
      for (const [sub, v] of Object.entries(value)) flat.push([m ? `${m[1]}_${sub}${m[2]}` : `${name}_${sub}`, v, name]);
    } else flat.push([name, value, name]);
  }
  for (const [name, value, key] of flat) {
    if (value === null || value === undefined) continue;
    const { label, unit, text } = derivedDisplay(name, value);
    const dt = document.createElement("dt");
    dt.textContent = unit ? `${label} [${unit}]` : label;
    const dd = document.createElement("dd");
    dd.textContent = text;
    dd.dataset.name = name;
    dd.dataset.key = key;
    dl.append(dt, dd);
  }
}

const HEADINGS = {
  quantity: "Quantity",
  reference: "MBS against",
  relative_difference: "Max. |difference| / MBS amplitude",
  angle_deg: "at shaft angle [°]",
  mbs_value: "MBS there",
  reference_value: "reference there",
  mbs_amplitude: "MBS amplitude",
};

// Quantity names of the result contract -> label with unit.
const QUANTITIES = {
  omega_rad_s: "Angular velocity ω₁ [rad/s]",
  free_force_vertical_n: "Vertical free force [N]",
  free_force_horizontal_n: "Horizontal free force [N]",
  torque_nm: "Torque [Nm]",
};

function quantityLabel(name) {
  const section = String(name).match(/^section_moment_nm\[(\d+)\]$/);
  if (section) return `Section ${section[1]} moment [Nm]`;
  return QUANTITIES[name] ?? String(name).replaceAll("_", " ");
}

/** The kinetostatic model runs at constant speed: its angular velocity has nothing to differ by. */
const constantByDefinition = (row) => row.quantity === "omega_rad_s" && row.reference === "kinetostatic";

/** The difference rows as a table; columns are the union of the row keys, in first-seen order. */
export function renderDifferences(container, rows, title) {
  container.replaceChildren();
  if (!rows.length) {
    const p = document.createElement("p");
    p.className = "muted";
    p.textContent = "Run Compare to see the largest MBS–kinetostatic difference per quantity.";
    container.append(p);
    return;
  }
  const cols = [];
  for (const row of rows) for (const k of Object.keys(row)) if (!cols.includes(k) && k !== "name") cols.push(k);
  const table = document.createElement("table");
  table.className = "diff-table";
  table.id = "diff-table";
  const cap = document.createElement("caption");
  cap.textContent = title;
  table.append(cap);
  const head = document.createElement("tr");
  for (const c of cols) {
    const th = document.createElement("th");
    th.scope = "col";
    th.textContent = HEADINGS[c] ?? c.replaceAll("_", " ");
    head.append(th);
  }
  table.append(head);
  for (const row of rows) {
    const tr = document.createElement("tr");
    for (const c of cols) {
      const td = document.createElement("td");
      const v = row[c];
      if (c === "relative_difference" && constantByDefinition(row)) {
        td.textContent = "– (kinetostatic speed is constant by definition)";
        td.className = "note";
      } else if (typeof v === "number") {
        td.className = "num";
        td.textContent = /relative|ratio/.test(c) && Math.abs(v) <= 10 ? `${fmt(100 * v, 3)} %` : fmt(v);
      } else if (c === "quantity") {
        td.textContent = quantityLabel(v);
      } else if (v === null && c === "relative_difference") {
        td.textContent = "– (no MBS amplitude)";
      } else {
        td.textContent = v === null || v === undefined ? "–" : typeof v === "object" ? JSON.stringify(v) : String(v).replaceAll("_", " ");
      }
      tr.append(td);
    }
    table.append(tr);
  }
  container.append(table);
}

// Small DOM tables: the derived values of /api/validate and the Table-14 difference table.

import { derivedDisplay, fmt } from "./units.js";

/** Fill the <dl> with the derived quantities (SI names converted to display units). */
export function renderDerived(dl, derived) {
  dl.replaceChildren();
  for (const [name, value] of Object.entries(derived ?? {})) {
    if (value === null || value === undefined) continue;
    const { label, unit, text } = derivedDisplay(name, value);
    const dt = document.createElement("dt");
    dt.textContent = unit ? `${label} [${unit}]` : label;
    const dd = document.createElement("dd");
    dd.textContent = text;
    dd.dataset.name = name;
    dl.append(dt, dd);
  }
}

const HEADINGS = {
  quantity: "Quantity",
  relative_difference: "Max. difference / MBS amplitude",
  relative: "Max. difference / MBS amplitude",
  angle_deg: "at shaft angle [°]",
  shaft_deg: "at shaft angle [°]",
  mbs: "MBS",
  kinetostatic: "kinetostatic",
  mbs_value: "MBS",
  kinetostatic_value: "kinetostatic",
};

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
      if (typeof v === "number") {
        td.className = "num";
        td.textContent = /relative|ratio/.test(c) && Math.abs(v) <= 10 ? `${fmt(100 * v, 3)} %` : fmt(v);
      } else {
        td.textContent = v === null || v === undefined ? "–" : typeof v === "object" ? JSON.stringify(v) : String(v).replaceAll("_", " ");
      }
      tr.append(td);
    }
    table.append(tr);
  }
  container.append(table);
}

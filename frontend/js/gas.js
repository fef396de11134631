// Uploaded gas-pressure tables: parse one CSV per speed (columns crank_deg and pressure_bar or
// pressure_pa; the speed from a speed_rpm column, a "# speed_rpm = N" line or the file name) and list them.

import { fmtInput } from "./units.js";
import { defaultObject } from "./schema.js";

/** `{speed_rpm, crank_deg, pressure_pa}` from CSV text; throws an Error naming the problem. */
export function parsePressureCsv(text, fileName = "", fallbackSpeedRpm = null) {
  const lines = text.split(/\r?\n/).map((l) => l.trim()).filter(Boolean);
  let speed = null;
  const data = [];
  for (const line of lines) {
    if (line.startsWith("#")) {
      const m = line.match(/speed(?:_rpm)?\s*[:=]\s*([0-9.eE+-]+)/i);
      if (m) speed = Number(m[1]);
    } else {
      data.push(line.split(/[,;\t]/).map((c) => c.trim()));
    }
  }
  if (data.length < 2) throw new Error(`${fileName || "file"}: needs a header row and data rows`);
  const header = data[0].map((h) => h.toLowerCase());
  const iAngle = header.indexOf("crank_deg");
  const iBar = header.indexOf("pressure_bar");
  const iPa = header.indexOf("pressure_pa");
  const iSpeed = header.indexOf("speed_rpm");
  if (iAngle < 0 || (iBar < 0 && iPa < 0)) {
    throw new Error(`${fileName || "file"}: columns must be crank_deg and pressure_bar or pressure_pa, got ${data[0].join(", ")}`);
  }
  const crank = [];
  const pressure = [];
  data.slice(1).forEach((row, k) => {
    const a = Number(row[iAngle]);
    const p = iPa >= 0 ? Number(row[iPa]) : Number(row[iBar]) * 1e5;
    if (!Number.isFinite(a) || !Number.isFinite(p)) throw new Error(`${fileName || "file"} row ${k + 2}: not a number`);
    crank.push(a);
    pressure.push(p);
    if (iSpeed >= 0 && speed === null && row[iSpeed] !== "") speed = Number(row[iSpeed]);
  });
  if (speed === null) {
    const m = fileName.match(/(\d+(?:\.\d+)?)\s*_?rpm/i);
    if (m) speed = Number(m[1]);
  }
  // A file that names no speed takes the set-up's speed (the table's speed field shows it for editing).
  return { speed_rpm: Number.isFinite(speed) && speed > 0 ? speed : fallbackSpeedRpm, crank_deg: crank, pressure_pa: pressure };
}

/** The upload control and the list of tables in the spec (`spec.gas.tables`). */
export function renderGasTables(root, state, changed) {
  const gas = state.spec.gas ?? (state.spec.gas = defaultObject("Gas"));
  root.replaceChildren();
  root.hidden = gas.kind !== "table";
  const upload = document.createElement("div");
  upload.className = "field";
  upload.innerHTML = `<label for="gas-upload">Pressure table CSV (one file per speed; crank_deg, pressure_bar or pressure_pa)</label>
    <input id="gas-upload" type="file" accept=".csv,text/csv" multiple><span class="err" id="gas-upload-err" aria-live="polite"></span>`;
  root.append(upload);
  const input = upload.querySelector("input");
  input.setAttribute("aria-describedby", "gas-upload-err");
  input.dataset.path = "gas.tables";
  input.dataset.target = "spec";
  input.addEventListener("change", async () => {
    const err = upload.querySelector(".err");
    err.textContent = "";
    try {
      for (const file of input.files) {
        gas.tables = [...(gas.tables ?? []), parsePressureCsv(await file.text(), file.name, state.spec.speed_rpm)];
      }
    } catch (e) {
      err.textContent = e.message;
    }
    renderGasTables(root, state, changed);
    changed("gas.tables");
  });
  (gas.tables ?? []).forEach((table, j) => {
    const row = document.createElement("div");
    row.className = "field table-row";
    const id = `f-spec-gas-tables-${j}-speed-rpm`;
    row.innerHTML = `<label for="${id}">Table ${j + 1} speed [rpm] (${table.crank_deg.length} points)</label>
      <span class="inline"><input id="${id}" type="number" step="any" value="${fmtInput(table.speed_rpm)}" data-path="gas.tables[${j}].speed_rpm" data-target="spec" aria-describedby="${id}-err">
      <button type="button" class="icon" aria-label="Remove table ${j + 1}" title="Remove table ${j + 1}">×</button></span>
      <span class="err" id="${id}-err" aria-live="polite"></span>`;
    row.querySelector("input").addEventListener("input", (e) => {
      table.speed_rpm = Number(e.target.value);
      changed("gas.tables");
    });
    row.querySelector("button").addEventListener("click", () => {
      gas.tables.splice(j, 1);
      renderGasTables(root, state, changed);
      changed("gas.tables");
    });
    root.append(row);
  });
}

// Reading result JSON: split a compare result into one part per model, find the Table-14 differences.
// A compare result (engines/studies/compare.py) holds series.shaft_deg, series.models.<model> (curves),
// scalars.<model> (each model's scalars) and scalars.differences (Table 14).

const isObj = (v) => v !== null && typeof v === "object" && !Array.isArray(v);

/** `[{model, series, scalars}]`: one entry for a plain result, one per model for a compare result. */
export function splitResult(result) {
  if (!result) return [];
  if (result.model !== "compare") return [{ model: result.model, series: result.series ?? {}, scalars: result.scalars ?? {} }];
  const shared = result.series?.shaft_deg;
  return Object.entries(result.series?.models ?? {}).map(([model, curves]) => ({
    model, series: { shaft_deg: shared, ...curves }, scalars: isObj(result.scalars?.[model]) ? result.scalars[model] : {},
  }));
}

/** Rows of the Table-14 difference metric, `[{quantity, ...numbers}]`, or [] when absent. */
export function differenceRows(result) {
  const rows = result?.scalars?.differences;
  return Array.isArray(rows) ? rows.filter(isObj) : [];
}

/** Critical speeds `[{order, mode, speed_rpm}]` of a sweep result. */
export function criticalSpeeds(part) {
  const list = part.scalars?.critical_speeds ?? part.series?.critical_speeds ?? [];
  return Array.isArray(list) ? list.filter((c) => isObj(c) && Number.isFinite(c.speed_rpm)) : [];
}

/** Natural frequencies [Hz] of a result part, a flat array (or []). */
export function naturalFrequencies(part) {
  const f = part.scalars?.natural_frequencies_hz ?? part.series?.natural_frequencies_hz;
  return Array.isArray(f) ? f.filter((x) => Number.isFinite(x)) : [];
}

/** Mode shapes: an array of modes, each an array of amplitudes per inertia (or []). */
export function modeShapes(part) {
  const m = part.scalars?.mode_shapes ?? part.series?.mode_shapes ?? part.series?.mode_shape ?? [];
  if (!Array.isArray(m) || !m.length) return [];
  return m.every((row) => Array.isArray(row)) ? m : [];
}

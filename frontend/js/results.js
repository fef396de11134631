// Reading result JSON defensively: split a compare result into one part per model, find the
// Table-14 differences, whatever exact shape the compare engine settles on. Render what is present.

/** The models a compare result holds curves of, in the server's order (series.models). */
const curveModels = (result) => Object.keys(result.series?.models ?? result.models ?? {});

const isObj = (v) => v !== null && typeof v === "object" && !Array.isArray(v);
const isSeriesLike = (v) => isObj(v) && Object.values(v).some((x) => Array.isArray(x));

/** `[{model, series, scalars}]`: one entry for a plain result, one per model for a compare result. */
export function splitResult(result) {
  if (!result) return [];
  if (result.model !== "compare") return [{ model: result.model, series: result.series ?? {}, scalars: result.scalars ?? {} }];
  const parts = [];
  const shared = result.series?.shaft_deg ?? result.shaft_deg ?? result.grid?.shaft_deg;
  for (const model of curveModels(result)) {
    // Known layout (engines/compare.py): series.models.<model> curves, scalars.<model> numbers.
    for (const holder of [result.series?.models, result.models, result.results, result.curves, result.series]) {
      let found = null;
      if (Array.isArray(holder)) found = holder.find((x) => x?.model === model);
      else if (isObj(holder) && isObj(holder[model])) found = holder[model];
      if (!found) continue;
      const series = isObj(found.series) ? found.series : isSeriesLike(found) ? found : {};
      const scalars = isObj(found.scalars) ? found.scalars : isObj(result.scalars?.[model]) ? result.scalars[model] : {};
      if (!series.shaft_deg && shared) parts.push({ model, series: { shaft_deg: shared, ...series }, scalars });
      else parts.push({ model, series, scalars });
      break;
    }
  }
  // Flat form: "mbs_torque_nm" / "torque_nm_mbs" keys in one series object.
  if (!parts.length && isObj(result.series)) {
    for (const model of curveModels(result)) {
      const tag = model.replace("-", "_");
      const series = { shaft_deg: shared };
      for (const [key, value] of Object.entries(result.series)) {
        if (key.startsWith(`${tag}_`)) series[key.slice(tag.length + 1)] = value;
        else if (key.endsWith(`_${tag}`)) series[key.slice(0, -tag.length - 1)] = value;
      }
      if (Object.keys(series).length > 1) parts.push({ model, series, scalars: {} });
    }
  }
  return parts;
}

/** Rows of the Table-14 difference metric, `[{quantity, ...numbers}]`, or [] when absent. */
export function differenceRows(result) {
  if (!result) return [];
  const s = result.scalars ?? {};
  const candidate = result.differences ?? result.table14 ?? result.table_14 ?? result.metrics
    ?? s.differences ?? s.table14 ?? s.table_14 ?? result.series?.differences;
  if (Array.isArray(candidate)) return candidate.filter(isObj).map((row) => ({ quantity: row.quantity ?? row.name ?? "", ...row }));
  if (isObj(candidate)) {
    return Object.entries(candidate).map(([quantity, value]) => (isObj(value) ? { quantity, ...value } : { quantity, value }));
  }
  // Scalars named like "<quantity>_relative_difference..." as a fallback.
  const rows = Object.entries(s).filter(([k, v]) => /difference/.test(k) && typeof v === "number").map(([k, v]) => ({ quantity: k, value: v }));
  return rows;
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

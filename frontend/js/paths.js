// Field paths of the description JSON, as the API names them: "geometry.rod_length_m", "cylinders[1].tdc_deg".

function tokens(path) {
  return path.replace(/\[(\d+)\]/g, ".$1").split(".").filter(Boolean);
}

export function getPath(obj, path) {
  let node = obj;
  for (const key of tokens(path)) {
    if (node === null || node === undefined) return undefined;
    node = node[key];
  }
  return node;
}

export function setPath(obj, path, value) {
  const keys = tokens(path);
  let node = obj;
  keys.slice(0, -1).forEach((key, i) => {
    if (node[key] === undefined || node[key] === null) node[key] = /^\d+$/.test(keys[i + 1]) ? [] : {};
    node = node[key];
  });
  node[keys.at(-1)] = value;
}

export function deletePath(obj, path) {
  const keys = tokens(path);
  const parent = getPath(obj, keys.slice(0, -1).join("."));
  if (parent && typeof parent === "object") delete parent[keys.at(-1)];
}

/** The API's path without a request-body prefix ("spec.geometry.x", "body.geometry.x" -> "geometry.x"). */
export function normalisePath(path) {
  return String(path ?? "").replace(/^(body|spec|description)(\.|(?=\[))/, "").replace(/^\./, "");
}

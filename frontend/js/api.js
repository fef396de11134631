// The REST API of cranksim (issue 7): every request the page makes goes through here.

export class ApiError extends Error {
  /** An error answer of the API: `{error, detail, fields: [{path, message}]}` and the HTTP status. */
  constructor(status, body) {
    super(body?.detail ? String(body.detail) : `HTTP ${status}`);
    this.status = status;
    this.body = body || {};
    this.fields = Array.isArray(body?.fields) ? body.fields : [];
  }
}

async function request(method, path, body) {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.headers["Content-Type"] = "application/json";
    init.body = JSON.stringify(body);
  }
  const response = await fetch(path, init);
  const text = await response.text();
  let data = null;
  try {
    data = text ? JSON.parse(text) : null;
  } catch {
    data = { error: "bad_response", detail: text.slice(0, 200) };
  }
  if (!response.ok) throw new ApiError(response.status, data);
  return data;
}

export const getHealth = () => request("GET", "/api/health");
export const getPresets = () => request("GET", "/api/presets");
export const getPreset = (name) => request("GET", `/api/presets/${encodeURIComponent(name)}`);
export const validate = (spec) => request("POST", "/api/validate", spec);
export const getSchema = () => request("GET", "/api/schema");
export const validateOptions = (model, options) => request("POST", `/api/models/${encodeURIComponent(model)}/validate`, options);
export const submitJob = (model, spec, options) => request("POST", "/api/jobs", { model, spec, options });
/** The job's status; with `waitS` the server answers as soon as the job is final, or after waitS seconds. */
export const getJob = (id, waitS = 0) => request("GET", `/api/jobs/${id}${waitS > 0 ? `?wait=${waitS}` : ""}`);
export const getResult = (id) => request("GET", `/api/jobs/${id}/result`);
export const cancelJob = (id) => request("DELETE", `/api/jobs/${id}`);
export const resultCsvUrl = (id) => `/api/jobs/${id}/result?format=csv`;

/** `[{name, description, options, options_schema}]`: the models the server offers, their option defaults and schemas. */
export const getModels = () => request("GET", "/api/models");

// The JSON API of the service (/v1 and /dashboard/api), with RFC 9457 problems as ApiError.

export class ApiError extends Error {
  constructor(status, problem, url) {
    const text = problem && (problem.detail || problem.title);
    super(text ? `${text} (HTTP ${status})` : `HTTP ${status} from ${url}`);
    this.status = status;
    this.problem = problem || {};
    this.url = url;
  }

  get type() {
    return this.problem.type || "";
  }
}

async function read(response, url) {
  const type = response.headers.get("content-type") || "";
  let body = null;
  if (type.includes("json")) body = await response.json();
  else body = await response.text();
  if (!response.ok) {
    const problem = body && typeof body === "object" ? body : { title: response.statusText, detail: body || null };
    throw new ApiError(response.status, problem, url);
  }
  return body;
}

export async function getJSON(url, { signal } = {}) {
  const response = await fetch(url, { headers: { Accept: "application/json" }, signal });
  return read(response, url);
}

export async function getText(url, { signal } = {}) {
  const response = await fetch(url, { headers: { Accept: "text/csv, text/plain, application/json" }, signal });
  return read(response, url);
}

export async function postJSON(url, data, headers = {}) {
  const response = await fetch(url, {
    method: "POST",
    headers: { "Content-Type": "application/json", Accept: "application/json", ...headers },
    body: data === undefined ? undefined : JSON.stringify(data),
  });
  return read(response, url);
}

// The fields of a problem as one line for people: detail, then each bad field.
export function describeError(error) {
  if (!(error instanceof ApiError)) return String(error && error.message ? error.message : error);
  const p = error.problem;
  let text = p.detail || p.title || error.message;
  if (Array.isArray(p.errors) && p.errors.length && !p.detail) {
    text += ": " + p.errors.map((e) => `${(e.loc || []).join(".")}: ${e.msg}`).join("; ");
  }
  return text;
}

export function idempotencyKey() {
  if (window.crypto && typeof window.crypto.randomUUID === "function") return window.crypto.randomUUID();
  const bytes = new Uint8Array(16);
  window.crypto.getRandomValues(bytes);
  return Array.from(bytes, (b) => b.toString(16).padStart(2, "0")).join("");
}

export const runURL = (id) => `/v1/runs/${encodeURIComponent(id)}`;

export function telemetryURL(id, { channels, startS, endS, maxPoints, format = "json" } = {}) {
  const q = new URLSearchParams({ format });
  if (channels && channels.length) q.set("channels", channels.join(","));
  if (startS !== undefined && startS !== null) q.set("start_s", String(startS));
  if (endS !== undefined && endS !== null) q.set("end_s", String(endS));
  if (maxPoints) q.set("max_points", String(maxPoints));
  return `${runURL(id)}/telemetry?${q}`;
}

export const getRun = (id) => getJSON(runURL(id));
export const getMetrics = (id) => getJSON(`${runURL(id)}/metrics`).then((doc) => doc.metrics);
export const getTelemetry = (id, options) => getJSON(telemetryURL(id, options));

export async function listRuns({ state = "", pageSize = 25, pageToken = "" } = {}) {
  const q = new URLSearchParams({ page_size: String(pageSize) });
  if (state) q.set("state", state);
  if (pageToken) q.set("page_token", pageToken);
  return getJSON(`/v1/runs?${q}`);
}

// Every event of a run (following next_page_token), optionally of some types and in a time window.
export async function getEvents(id, { types = [], startS, endS } = {}) {
  const events = [];
  let token = "";
  for (let page = 0; page < 1000; page++) {
    const q = new URLSearchParams({ page_size: "10000" });
    if (types.length) q.set("type", types.join(","));
    if (startS !== undefined) q.set("start_s", String(startS));
    if (endS !== undefined) q.set("end_s", String(endS));
    if (token) q.set("page_token", token);
    const doc = await getJSON(`${runURL(id)}/events?${q}`);
    events.push(...doc.events);
    token = doc.next_page_token;
    if (!token) break;
  }
  return events;
}

let capabilities = null;

// Optional parts of this server's API ({sweeps: bool}); asked once per page.
export function getCapabilities() {
  capabilities = capabilities || getJSON("/dashboard/api/capabilities");
  return capabilities;
}

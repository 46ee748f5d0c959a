// The JSON API of the service (/v1 and /dashboard/api), with RFC 9457 problems as ApiError.
//
// When the service has API keys, every call carries `Authorization: Bearer KEY`. The key is asked
// for on the first 401 and kept in sessionStorage (this tab only, gone when it closes); download
// links under /v1 are then fetched with the key too, since a plain link cannot send the header.

const KEY_STORAGE = "spinaxis.apiKey";

export function apiKey() {
  try {
    return window.sessionStorage.getItem(KEY_STORAGE) || "";
  } catch {
    return ""; // storage disabled: no key
  }
}

export function setApiKey(key) {
  if (key) window.sessionStorage.setItem(KEY_STORAGE, key);
  else window.sessionStorage.removeItem(KEY_STORAGE);
}

function authHeaders() {
  const key = apiKey();
  return key ? { Authorization: `Bearer ${key}` } : {};
}

let prompting = false;

// A small form above the page's content: the key is stored, then the page starts again with it.
export function showKeyPrompt(problem) {
  if (prompting || !document.body) return;
  prompting = true;
  const stored = Boolean(apiKey());
  const form = document.createElement("form");
  form.id = "key-prompt";
  form.className = "card key-prompt";
  form.setAttribute("autocomplete", "off");
  const title = document.createElement("h2");
  title.textContent = "API key needed";
  const note = document.createElement("p");
  note.className = "hint";
  note.textContent = stored
    ? `The stored key was refused${problem && problem.detail ? ` (${problem.detail})` : ""}. Enter another one.`
    : "This service requires an API key (made with `spinaxis keys create`). It is kept in this tab only.";
  const label = document.createElement("label");
  label.textContent = "API key ";
  const input = document.createElement("input");
  input.type = "password";
  input.id = "key-input";
  input.name = "api_key";
  input.required = true;
  input.spellcheck = false;
  label.append(input);
  const actions = document.createElement("div");
  actions.className = "actions";
  const use = document.createElement("button");
  use.type = "submit";
  use.id = "key-submit";
  use.textContent = "Use this key";
  actions.append(use);
  if (stored) {
    const forget = document.createElement("button");
    forget.type = "button";
    forget.id = "key-forget";
    forget.textContent = "Forget the stored key";
    forget.addEventListener("click", () => {
      setApiKey("");
      window.location.reload();
    });
    actions.append(forget);
  }
  form.append(title, note, label, actions);
  form.addEventListener("submit", (event) => {
    event.preventDefault();
    const key = input.value.trim();
    if (!key) return;
    setApiKey(key);
    window.location.reload();
  });
  const main = document.querySelector("main");
  if (main) main.prepend(form);
  else document.body.prepend(form);
  input.focus();
}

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
    if (response.status === 401) showKeyPrompt(problem);
    throw new ApiError(response.status, problem, url);
  }
  return body;
}

// A GET whose answer has not begun (no status and headers) within this long is given up with an
// error, so that one hung request does not hold a page's poll or retry: its caller handles the
// error as any other lost request and asks again. The body, once it comes, may take its time
// (a large sweep's runs.csv on a slow link).
export const REQUEST_TIMEOUT_MS = 30_000;

async function get(url, headers, signal) {
  const controller = new AbortController();
  let timedOut = false;
  const timer = setTimeout(() => {
    timedOut = true;
    controller.abort();
  }, REQUEST_TIMEOUT_MS);
  const forward = () => controller.abort(signal.reason);
  if (signal && signal.aborted) forward();
  else if (signal) signal.addEventListener("abort", forward, { once: true });
  try {
    let response;
    try {
      response = await fetch(url, { headers, signal: controller.signal });
    } catch (error) {
      if (timedOut && error && error.name === "AbortError") {
        throw new Error(`No answer from ${url} within ${REQUEST_TIMEOUT_MS / 1000} s`, { cause: error });
      }
      throw error;
    } finally {
      clearTimeout(timer);
    }
    return await read(response, url);
  } finally {
    if (signal) signal.removeEventListener("abort", forward);
  }
}

export function getJSON(url, { signal } = {}) {
  return get(url, { Accept: "application/json", ...authHeaders() }, signal);
}

export function getText(url, { signal } = {}) {
  return get(url, { Accept: "text/csv, text/plain, application/json", ...authHeaders() }, signal);
}

export async function postJSON(url, data, headers = {}) {
  const response = await fetch(url, {
    method: "POST",
    headers: { "Content-Type": "application/json", Accept: "application/json", ...authHeaders(), ...headers },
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

function downloadName(response, url) {
  const disposition = response.headers.get("content-disposition") || "";
  const named = /filename="?([^";]+)"?/.exec(disposition);
  if (named) return named[1];
  const last = new URL(url, window.location.href).pathname.split("/").filter(Boolean).pop() || "download";
  return /\.[a-z]+$/.test(last) ? last : `${last}.json`;
}

// With a key stored, a click on a link to the API downloads it with the key (a plain navigation
// would carry no Authorization header and get 401).
async function keyedDownload(event) {
  const link = event.target instanceof Element ? event.target.closest("a[href]") : null;
  if (!link || !apiKey() || event.defaultPrevented || event.button !== 0) return;
  if (event.metaKey || event.ctrlKey || event.shiftKey || event.altKey) return;
  const url = new URL(link.href, window.location.href);
  if (url.origin !== window.location.origin || !url.pathname.startsWith("/v1/") || url.pathname === "/v1/docs") return;
  event.preventDefault();
  try {
    const response = await fetch(url, { headers: authHeaders() });
    if (!response.ok) {
      await read(response, url.href);
      return;
    }
    const blob = await response.blob();
    const objectURL = URL.createObjectURL(blob);
    const save = document.createElement("a");
    save.href = objectURL;
    save.download = downloadName(response, url.href);
    document.body.append(save);
    save.click();
    save.remove();
    setTimeout(() => URL.revokeObjectURL(objectURL), 60000);
  } catch (err) {
    console.error(`download of ${url.pathname} failed: ${describeError(err)}`);
  }
}

if (typeof document !== "undefined") document.addEventListener("click", keyedDownload);

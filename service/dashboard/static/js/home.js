// The home page: runs (live progress while any is active), sweeps when the server has them, and the
// form that launches a preset with a few overrides.
import { describeError, getCapabilities, getJSON, getMetrics, idempotencyKey, listRuns, postJSON } from "./api.js";
import { $, clear, h, show } from "./dom.js";
import { ACTIVE_STATES, duration, durationShort, num, progressBar, stateBadge, when } from "./format.js";

const PAGE_SIZE = 25;
const POLL_MS = 1000;

const metricsCache = new Map(); // run id -> metrics promise (finished runs do not change)
let runs = [];
let nextToken = "";
let pollTimer = null;
let presets = [];

// --- runs ----------------------------------------------------------------------------------------

function presetLabel(run) {
  if (run.preset && run.preset !== run.scenario_name) return [h("strong", { text: run.preset }), h("span", { class: "sub", text: ` ${run.scenario_name}` })];
  return [h("strong", { text: run.preset || run.scenario_name })];
}

function metricCells(run) {
  const cells = [0, 1, 2, 3].map(() => h("td", { class: "num", text: "" }));
  if (!run.telemetry) {
    if (run.state === "failed" && run.error) cells[0].textContent = run.error.title || "failed";
    return cells;
  }
  if (!metricsCache.has(run.id)) metricsCache.set(run.id, getMetrics(run.id).catch(() => null));
  metricsCache.get(run.id).then((m) => {
    if (!m) return;
    cells[0].textContent = `${num(m.final_pointing_error_deg)}°`;
    cells[1].textContent = `${num(m.max_pointing_error_deg)}°`;
    cells[2].textContent = String(m.control_interval_count ?? "—");
    cells[3].textContent = `${num(m.propellant_kg)} kg`;
  });
  return cells;
}

function runRow(run) {
  const active = ACTIVE_STATES.has(run.state);
  const stateCell = h("td", {}, stateBadge(run.state));
  if (active) stateCell.append(" ", progressBar(run.progress, run.state));
  return h(
    "tr",
    { dataset: { runId: run.id, state: run.state } },
    h("td", {}, h("a", { href: `/runs/${encodeURIComponent(run.id)}`, class: "mono", text: run.id })),
    stateCell,
    h("td", {}, presetLabel(run)),
    h("td", { text: when(run.created_at) }),
    h("td", { class: "num", text: durationShort(run.duration_s), title: duration(run.duration_s) }),
    ...metricCells(run),
  );
}

function renderRuns() {
  const body = clear($("#runs-table tbody"));
  for (const run of runs) body.append(runRow(run));
  show($("#runs-empty"), runs.length === 0);
  show($("#more"), Boolean(nextToken));
  $("#runs-table").dataset.rows = String(runs.length);
}

async function loadRuns({ append = false } = {}) {
  const state = $("#state-filter").value;
  try {
    const page = await listRuns({ state, pageSize: PAGE_SIZE, pageToken: append ? nextToken : "" });
    runs = append ? runs.concat(page.runs) : page.runs;
    nextToken = page.next_page_token;
    show($("#runs-error"), false);
    renderRuns();
  } catch (err) {
    $("#runs-error").textContent = `Could not list the runs: ${describeError(err)}`;
    show($("#runs-error"), true);
  }
  schedulePoll();
}

// While a listed run is queued or running, refresh those rows every second.
function schedulePoll() {
  clearTimeout(pollTimer);
  if (!runs.some((r) => ACTIVE_STATES.has(r.state))) return;
  pollTimer = setTimeout(pollActive, POLL_MS);
}

async function pollActive() {
  const active = runs.filter((r) => ACTIVE_STATES.has(r.state));
  const fresh = await Promise.all(active.map((r) => getJSON(r.links.self).catch(() => r)));
  const byId = new Map(fresh.map((r) => [r.id, r]));
  runs = runs.map((r) => byId.get(r.id) || r);
  renderRuns();
  schedulePoll();
}

// --- sweeps --------------------------------------------------------------------------------------

async function loadSweeps() {
  const caps = await getCapabilities().catch(() => ({ sweeps: false }));
  if (!caps.sweeps) return;
  let doc;
  try {
    doc = await getJSON("/v1/sweeps");
  } catch {
    return; // listed only when GET /v1/sweeps answers
  }
  const sweeps = Array.isArray(doc) ? doc : doc.sweeps || [];
  const body = clear($("#sweeps-table tbody"));
  for (const s of sweeps) {
    const done = (s.completed || 0) + (s.failed || 0) + (s.cancelled || 0);
    body.append(
      h(
        "tr",
        { dataset: { sweepId: s.id } },
        h("td", {}, h("a", { href: `/sweeps/${encodeURIComponent(s.id)}`, class: "mono", text: s.id })),
        h("td", {}, stateBadge(s.state || "unknown")),
        h("td", { class: "num", text: `${s.count ?? "—"} (${s.failed || 0} failed)` }),
        h("td", {}, progressBar(Number.isFinite(s.progress) ? s.progress : s.count ? done / s.count : 0, s.state || "running", `${done} / ${s.count ?? "?"}`)),
      ),
    );
  }
  show($("#sweeps-section"), true);
}

// --- launch form ---------------------------------------------------------------------------------

function selectedPreset() {
  return presets.find((p) => p.name === $("#preset").value);
}

function onPresetChange() {
  const p = selectedPreset();
  if (!p) return;
  $("#duration").value = String(p.duration_s);
  $("#preset-description").textContent = p.description;
}

async function loadPresets() {
  try {
    presets = (await getJSON("/v1/presets")).presets;
  } catch (err) {
    $("#launch-status").textContent = `Could not load the presets: ${describeError(err)}`;
    return;
  }
  const select = clear($("#preset"));
  for (const p of presets) select.append(h("option", { value: p.name, text: p.scenario_name === p.name ? p.name : `${p.name} — ${p.scenario_name}` }));
  const wanted = new URLSearchParams(window.location.search).get("preset");
  if (wanted && presets.some((p) => p.name === wanted)) select.value = wanted;
  onPresetChange();
  $("#launch-form").dataset.ready = "true";
}

// "path = value" lines; a value that is not JSON is taken as a string.
export function parseOverrides(text) {
  const out = {};
  text.split("\n").forEach((line, k) => {
    const trimmed = line.trim();
    if (!trimmed || trimmed.startsWith("#")) return;
    const eq = trimmed.indexOf("=");
    if (eq <= 0) throw new Error(`line ${k + 1}: expected "dotted.path = value"`);
    const key = trimmed.slice(0, eq).trim();
    const raw = trimmed.slice(eq + 1).trim();
    let value;
    try {
      value = JSON.parse(raw);
    } catch {
      value = raw;
    }
    out[key] = value;
  });
  return out;
}

async function onLaunch(event) {
  event.preventDefault();
  const status = $("#launch-status");
  const button = $("#launch-button");
  let overrides;
  try {
    overrides = parseOverrides($("#extra").value);
  } catch (err) {
    status.textContent = `More overrides: ${err.message}`;
    status.className = "status error";
    return;
  }
  const p = selectedPreset();
  const durationS = Number($("#duration").value);
  if (!p || p.duration_s !== durationS) overrides.duration_s = durationS;
  for (const id of ["sample", "altitude"]) {
    const input = $(`#${id}`);
    if (input.value !== "") overrides[input.name] = Number(input.value);
  }
  button.disabled = true;
  status.className = "status";
  status.textContent = "Submitting…";
  try {
    const run = await postJSON("/v1/runs", { preset: $("#preset").value, overrides }, { "Idempotency-Key": idempotencyKey() });
    status.textContent = `Queued ${run.id}`;
    window.location.assign(`/runs/${encodeURIComponent(run.id)}`);
  } catch (err) {
    status.textContent = `Not launched: ${describeError(err)}`;
    status.className = "status error";
    button.disabled = false;
  }
}

// --- start ---------------------------------------------------------------------------------------

$("#preset").addEventListener("change", onPresetChange);
$("#launch-form").addEventListener("submit", onLaunch);
$("#state-filter").addEventListener("change", () => loadRuns());
$("#more").addEventListener("click", () => loadRuns({ append: true }));

Promise.all([loadPresets(), loadRuns(), loadSweeps()]).finally(() => (document.body.dataset.loaded = "true"));

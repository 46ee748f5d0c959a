// The sweep page: a sweep's progress, the aggregates of its member metrics, histograms and scatter
// plots of the members (GET /v1/sweeps/{id}/runs.csv, one row per member) and the failed members.
// Sweeps are an optional part of the API: where the server has none, the page says so.
import { ApiError, describeError, getCapabilities, getJSON, getText } from "./api.js";
import { histogramChart, scatterChart } from "./charts.js";
import { numericColumns, parseCSV } from "./csv.js";
import { $, clear, facts, h, idFromPath, show } from "./dom.js";
import { ACTIVE_STATES, num, progressBar, stateBadge } from "./format.js";

const POLL_MS = 2000;
const sweepId = idFromPath();
const sweepURL = `/v1/sweeps/${encodeURIComponent(sweepId)}`;
let table = null; // {header, rows, metrics, params}

function unavailable(text) {
  const box = $("#sweep-unavailable");
  box.textContent = text;
  show(box, true);
  document.body.dataset.loaded = "unavailable";
}

function renderSummary(sweep) {
  $("#sweep-title").textContent = "Sweep ";
  $("#sweep-title").append(h("span", { class: "mono sub", text: sweep.id }));
  clear($("#sweep-state")).append(stateBadge(sweep.state));
  const done = (sweep.completed || 0) + (sweep.failed || 0) + (sweep.cancelled || 0);
  const fraction = Number.isFinite(sweep.progress) ? sweep.progress : sweep.count ? done / sweep.count : 0;
  facts($("#sweep-facts"), [
    ...(sweep.name ? [["Name", sweep.name]] : []),
    ...(sweep.kind ? [["Kind", sweep.kind === "monte_carlo" ? `Monte Carlo (seed ${sweep.seed})` : sweep.kind]] : []),
    ["Members", String(sweep.count ?? "—")],
    ["Completed", String(sweep.completed ?? "—")],
    ["Failed", String(sweep.failed ?? "—")],
    ...(sweep.cancelled ? [["Cancelled", String(sweep.cancelled)]] : []),
  ]);
  const progress = clear($("#sweep-progress"));
  if (sweep.count) progress.append(progressBar(fraction, sweep.state, `${done} / ${sweep.count}`));
  $("#dl-csv").href = `${sweepURL}/runs.csv`;
  $("#dl-json").href = sweepURL;
  show($("#downloads"), true);
}

function renderAggregates(aggregates) {
  const body = clear($("#aggregates-table tbody"));
  for (const [metric, a] of Object.entries(aggregates || {})) {
    body.append(h("tr", {}, h("th", { text: metric }), ...["count", "min", "p5", "p50", "p90", "p95", "max", "mean"].map((k) => h("td", { class: "num", text: num(a && a[k], 4) }))));
  }
}

function column(name) {
  const k = table.header.indexOf(name);
  return table.rows.map((r) => (r[k] === "" || r[k] === undefined ? NaN : Number(r[k])));
}

function fillSelect(select, names, value) {
  clear(select);
  for (const n of names) select.append(h("option", { value: n, text: n }));
  if (value && names.includes(value)) select.value = value;
}

function drawHistogram() {
  const metric = $("#hist-metric").value;
  if (metric) histogramChart($("#chart-histogram"), { values: column(metric), xLabel: metric });
}

function drawScatter() {
  const x = $("#scatter-x").value;
  const y = $("#scatter-y").value;
  if (x && y) scatterChart($("#chart-scatter"), { xs: column(x), ys: column(y), xLabel: x, yLabel: y });
}

// A member that failed: its state says so (a queued, running or cancelled member has not failed),
// or, in a table without states, its error does.
function isFailure(row) {
  const state = table.header.indexOf("state");
  if (state >= 0) return row[state] === "failed";
  const error = table.header.findIndex((c) => c === "error" || c === "error_type" || c === "error_title");
  return error >= 0 && Boolean(row[error]);
}

const FAILURE_PAGE = 500; // failed members a request lists (the API's largest page)
const FAILURE_PAGES = 10; // at most 5,000 errors are read; the table lists every failed member
const FAILURE_RETRY_MS = [5000, 10000, 20000, 40000, 60000]; // a finished sweep's errors, read again
let failureErrors = { key: null, errors: new Map() }; // read again only when the failed members change
let failureRetry = { timer: null, attempt: 0 };
let sweepActive = true; // the last poll saw the sweep queued or running (its next poll reads again)
let loadedOnce = false; // a poll that fails after the first load is tried again

// The members in state "failed" (their run ids), as runs.csv lists them: null when it cannot tell.
function failedKey() {
  const state = table.header.indexOf("state");
  const runCol = table.header.indexOf("run_id");
  if (state < 0 || runCol < 0) return null;
  return table.rows.filter((row) => row[state] === "failed").map((row) => row[runCol]).join(",");
}

// The failed members' errors, from the sweep's failed runs a page at a time
// (GET /v1/runs?sweep_id=...&state=failed): {errors: run id -> "title: detail", problem}. A page
// that cannot be read ends the walk with the errors read so far and its problem, and is not kept:
// the next poll of a running sweep reads them again, and a finished sweep's page tries again later.
async function failureDetails(key) {
  if (key !== null && failureErrors.key === key) return { errors: failureErrors.errors, problem: null };
  const errors = new Map();
  let token = "";
  let pages = 0;
  try {
    do {
      const query = new URLSearchParams({ sweep_id: sweepId, state: "failed", page_size: String(FAILURE_PAGE) });
      if (token) query.set("page_token", token);
      const page = await getJSON(`/v1/runs?${query}`);
      for (const run of page.runs || []) {
        const e = run.error || {};
        errors.set(run.id, [e.title, e.detail].filter(Boolean).join(": "));
      }
      token = page.next_page_token || "";
      pages += 1;
    } while (token && pages < FAILURE_PAGES);
    failureErrors = { key, errors };
  } catch (err) {
    return { errors, problem: describeError(err) }; // not kept (see above)
  }
  return { errors, problem: null };
}

// Says which errors are missing and, on a finished sweep, reads them again a little later (the
// page does not poll it any more); a read that succeeds hides the note and ends the retries.
function noteFailureProblem(problem) {
  clearTimeout(failureRetry.timer);
  failureRetry.timer = null;
  const note = $("#failures-note");
  if (problem === null) {
    failureRetry.attempt = 0;
    show(note, false);
    return;
  }
  const intro = `Some failed members' errors could not be read: ${String(problem).replace(/\.$/, "")}.`;
  let text = intro;
  if (sweepActive) {
    text += " They are read again at the next update.";
  } else if (failureRetry.attempt < FAILURE_RETRY_MS.length) {
    const wait = FAILURE_RETRY_MS[failureRetry.attempt];
    failureRetry.attempt += 1;
    text += ` Trying again in ${wait / 1000} s.`;
    failureRetry.timer = setTimeout(() => {
      note.textContent = `${intro} Reading them again…`;
      renderFailures().catch((err) => noteFailureProblem(describeError(err)));
    }, wait);
  } else {
    text += " Reload the page to try again.";
  }
  note.textContent = text;
  show(note, true);
}

async function renderFailures() {
  const failed = table.rows.filter(isFailure);
  const runCol = table.header.indexOf("run_id");
  // The errors first: the table is redrawn at once, never left empty while they are read.
  const { errors, problem } = runCol >= 0 && failed.length ? await failureDetails(failedKey()) : { errors: new Map(), problem: null };
  noteFailureProblem(problem);
  const t = $("#failures-table");
  clear(t.tHead);
  clear(t.tBodies[0]);
  show($("#failures-empty"), failed.length === 0);
  t.dataset.rows = String(failed.length);
  if (!failed.length) return;
  const cols = table.header.filter((c) => !table.metrics.includes(c));
  const details = failed.map((row) => (runCol >= 0 ? errors.get(row[runCol]) || "" : ""));
  t.tHead.append(h("tr", {}, ...cols.map((c) => h("th", { text: c })), h("th", { text: "error" })));
  failed.forEach((row, i) => {
    const cells = cols.map((c) => {
      const v = row[table.header.indexOf(c)] ?? "";
      if ((c === "run_id" || c === "id") && v.startsWith("run_")) return h("td", {}, h("a", { class: "mono", href: `/runs/${encodeURIComponent(v)}`, text: v }));
      return h("td", { text: v });
    });
    const index = table.header.indexOf("index");
    t.tBodies[0].append(h("tr", { dataset: { member: index >= 0 ? row[index] : String(i) } }, ...cells, h("td", { class: "error", text: details[i] })));
  });
}

async function loadMembers(sweep) {
  const text = await getText(`${sweepURL}/runs.csv`);
  const { header, rows } = parseCSV(text);
  const numeric = numericColumns(header, rows);
  const aggregated = Object.keys(sweep.aggregates || {});
  const metrics = numeric.filter((c) => aggregated.includes(c));
  // The swept parameters first, the member index last (the default x of the scatter is a parameter).
  const params = numeric.filter((c) => !metrics.includes(c)).sort((a, b) => (a === "index") - (b === "index"));
  table = { header, rows, metrics: metrics.length ? metrics : numeric, params };
  // By default, the first metric that differs between the members (a constant one draws a single bar).
  const varies = (m) => { const a = (sweep.aggregates || {})[m]; return a ? a.max > a.min : new Set(column(m).filter(Number.isFinite)).size > 1; };
  const first = table.metrics.find(varies) || table.metrics[0];
  fillSelect($("#hist-metric"), table.metrics, $("#hist-metric").value || first);
  fillSelect($("#scatter-x"), [...params, ...table.metrics], $("#scatter-x").value || params[0]);
  fillSelect($("#scatter-y"), table.metrics, $("#scatter-y").value || first);
  show($("#results"), true);
  drawHistogram();
  drawScatter();
  await renderFailures();
}

async function load() {
  let sweep;
  try {
    sweep = await getJSON(sweepURL);
  } catch (err) {
    if (err instanceof ApiError && err.status === 404) unavailable(`No sweep with id ${sweepId} on this server.`);
    else if (loadedOnce) {
      // The page stays as it was, and says so; a running sweep's updates go on once it answers.
      $("#sweep-error").textContent = `Lost the sweep: ${describeError(err)}; retrying.`;
      show($("#sweep-error"), true);
      setTimeout(load, POLL_MS * 2);
    } else {
      $("#sweep-error").textContent = describeError(err);
      show($("#sweep-error"), true);
      document.body.dataset.loaded = "error";
    }
    return;
  }
  loadedOnce = true;
  show($("#sweep-error"), false);
  sweepActive = ACTIVE_STATES.has(sweep.state);
  renderSummary(sweep);
  renderAggregates(sweep.aggregates);
  let membersRead = true;
  try {
    await loadMembers(sweep);
  } catch (err) {
    membersRead = false;
    $("#sweep-error").textContent = `Members unavailable: ${describeError(err)}; retrying.`;
    show($("#sweep-error"), true);
  }
  document.body.dataset.loaded = "true";
  // A finished sweep whose members could not be read is read again too.
  if (ACTIVE_STATES.has(sweep.state) || !membersRead) setTimeout(load, membersRead ? POLL_MS : POLL_MS * 2);
}

$("#hist-metric").addEventListener("change", drawHistogram);
$("#scatter-x").addEventListener("change", drawScatter);
$("#scatter-y").addEventListener("change", drawScatter);

(async () => {
  $("#sweep-title").textContent = "Sweep ";
  $("#sweep-title").append(h("span", { class: "mono sub", text: sweepId }));
  let caps;
  try {
    caps = await getCapabilities();
  } catch (err) {
    caps = { sweeps: false };
  }
  if (!caps.sweeps) {
    unavailable("Sweeps are not available on this server: it has no /v1/sweeps API (GET /v1/sweeps answers 404). Runs are listed on the home page.");
    return;
  }
  await load();
})();

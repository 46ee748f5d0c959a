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
  const done = (sweep.completed || 0) + (sweep.failed || 0);
  facts($("#sweep-facts"), [
    ["Members", String(sweep.count ?? "—")],
    ["Completed", String(sweep.completed ?? "—")],
    ["Failed", String(sweep.failed ?? "—")],
  ]);
  const progress = clear($("#sweep-progress"));
  if (sweep.count) progress.append(progressBar(done / sweep.count, sweep.state, `${done} / ${sweep.count}`));
  $("#dl-csv").href = `${sweepURL}/runs.csv`;
  $("#dl-json").href = sweepURL;
  show($("#downloads"), true);
}

function renderAggregates(aggregates) {
  const body = clear($("#aggregates-table tbody"));
  for (const [metric, a] of Object.entries(aggregates || {})) {
    body.append(h("tr", {}, h("th", { text: metric }), ...["min", "p50", "p90", "max"].map((k) => h("td", { class: "num", text: num(a && a[k], 4) }))));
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

function isFailure(row) {
  const state = table.header.indexOf("state");
  const error = table.header.findIndex((c) => c === "error" || c === "error_type" || c === "error_title");
  if (state >= 0 && row[state] && row[state] !== "succeeded") return true;
  return error >= 0 && Boolean(row[error]);
}

function renderFailures() {
  const failed = table.rows.filter(isFailure);
  const t = $("#failures-table");
  clear(t.tHead);
  clear(t.tBodies[0]);
  show($("#failures-empty"), failed.length === 0);
  if (!failed.length) return;
  const cols = table.header.filter((c) => !table.metrics.includes(c));
  t.tHead.append(h("tr", {}, ...cols.map((c) => h("th", { text: c }))));
  for (const row of failed) {
    t.tBodies[0].append(h("tr", {}, ...cols.map((c) => {
      const v = row[table.header.indexOf(c)] ?? "";
      if ((c === "run_id" || c === "id") && v.startsWith("run_")) return h("td", {}, h("a", { class: "mono", href: `/runs/${encodeURIComponent(v)}`, text: v }));
      return h("td", { text: v });
    })));
  }
}

async function loadMembers(sweep) {
  const text = await getText(`${sweepURL}/runs.csv`);
  const { header, rows } = parseCSV(text);
  const numeric = numericColumns(header, rows);
  const aggregated = Object.keys(sweep.aggregates || {});
  const metrics = numeric.filter((c) => aggregated.includes(c));
  const params = numeric.filter((c) => !metrics.includes(c));
  table = { header, rows, metrics: metrics.length ? metrics : numeric, params };
  const hist = $("#hist-metric").value;
  fillSelect($("#hist-metric"), table.metrics, hist);
  fillSelect($("#scatter-x"), [...params, ...table.metrics], $("#scatter-x").value || params[0]);
  fillSelect($("#scatter-y"), table.metrics, $("#scatter-y").value);
  show($("#results"), true);
  drawHistogram();
  drawScatter();
  renderFailures();
}

async function load() {
  let sweep;
  try {
    sweep = await getJSON(sweepURL);
  } catch (err) {
    if (err instanceof ApiError && err.status === 404) unavailable(`No sweep with id ${sweepId} on this server.`);
    else {
      $("#sweep-error").textContent = describeError(err);
      show($("#sweep-error"), true);
      document.body.dataset.loaded = "error";
    }
    return;
  }
  renderSummary(sweep);
  renderAggregates(sweep.aggregates);
  try {
    await loadMembers(sweep);
  } catch (err) {
    $("#sweep-error").textContent = `Members unavailable: ${describeError(err)}`;
    show($("#sweep-error"), true);
  }
  document.body.dataset.loaded = "true";
  if (ACTIVE_STATES.has(sweep.state)) setTimeout(load, POLL_MS);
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

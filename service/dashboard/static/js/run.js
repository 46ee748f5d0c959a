// The run page: the run's state and progress (polled every second while it is queued or running),
// then the paper's figures from its telemetry (decimated with max_points), the metrics and downloads.
import { ApiError, describeError, getEvents, getMetrics, getRun, getTelemetry, postJSON, runURL, telemetryURL } from "./api.js";
import { COLORS, MODE_NAMES, laneChart, lineChart, locusChart } from "./charts.js";
import { $, clear, facts, h, idFromPath, show } from "./dom.js";
import { ACTIVE_STATES, duration, num, perAxis, progressBar, stateBadge, when } from "./format.js";

const POLL_MS = 1000;
const MAX_POINTS = 3000; // per long time-series chart: plenty for a screen, fast for a long run
const LOCUS_POINTS = 4000;
const INTERVAL_MARGIN_S = 20;

const runId = idFromPath();
let pollTimer = null;
let resultsShown = false;

// --- summary and live progress -------------------------------------------------------------------

function renderSummary(run) {
  document.title = `spinaxis · ${run.preset || run.scenario_name} · ${run.state}`;
  $("#run-title").textContent = `${run.preset || run.scenario_name} `;
  $("#run-title").append(h("span", { class: "mono sub", text: run.id }));
  clear($("#run-state")).append(stateBadge(run.state));
  const overrides = run.overrides && Object.keys(run.overrides).length ? Object.entries(run.overrides).map(([k, v]) => `${k} = ${JSON.stringify(v)}`).join(", ") : "none";
  facts($("#run-facts"), [
    ["Scenario", run.scenario_name],
    ["Preset", run.preset || "— (full scenario)"],
    ["Overrides", overrides],
    ["Simulated", `${duration(run.sim_time_s)} of ${duration(run.duration_s)}`],
    ["Created", when(run.created_at)],
    ["Started", when(run.started_at)],
    ["Finished", when(run.finished_at)],
    ["Attempts", String(run.attempt)],
    ["Telemetry", run.telemetry ? `${run.telemetry.samples.toLocaleString("en-US")} samples × ${run.telemetry.channels.length - 1} channels` : "—"],
  ]);
  const progress = clear($("#run-progress"));
  const active = ACTIVE_STATES.has(run.state);
  if (active) progress.append(progressBar(run.progress, run.state, `${run.state} · ${(100 * run.progress).toFixed(0)}%`));
  show($("#cancel"), active && !run.cancel_requested);
  const errorBox = $("#run-error");
  if (run.error) {
    errorBox.textContent = `${run.error.title}${run.error.detail ? `: ${run.error.detail}` : ""}`;
    show(errorBox, true);
  } else show(errorBox, false);
  let note = "";
  if (active) note = "Telemetry, metrics and figures appear here when the run finishes; this page follows it live.";
  else if (!run.telemetry) note = `This run ${run.state} without results.`;
  $("#run-note").textContent = note;
  document.body.dataset.state = run.state;
}

function renderDownloads(run) {
  const base = runURL(run.id);
  $("#dl-csv").href = telemetryURL(run.id, { format: "csv" });
  $("#dl-json").href = telemetryURL(run.id, { format: "json" });
  $("#dl-metrics").href = `${base}/metrics`;
  $("#dl-events").href = `${base}/events?page_size=10000`;
  $("#dl-run").href = base;
  show($("#downloads"), Boolean(run.telemetry));
}

async function poll() {
  let run;
  try {
    run = await getRun(runId);
  } catch (err) {
    pollTimer = setTimeout(poll, POLL_MS * 2);
    $("#run-note").textContent = `Lost the run: ${describeError(err)}; retrying.`;
    return;
  }
  await follow(run);
}

// Show the run; poll again while it is active, show its results once it has them.
async function follow(run) {
  renderSummary(run);
  renderDownloads(run);
  if (ACTIVE_STATES.has(run.state)) {
    pollTimer = setTimeout(poll, POLL_MS);
    return;
  }
  if (run.telemetry && !resultsShown) {
    resultsShown = true;
    try {
      await showResults(run);
    } catch (err) {
      $("#run-error").textContent = `Could not show the results: ${describeError(err)}`;
      show($("#run-error"), true);
      document.body.dataset.loaded = "error";
      return;
    }
  }
  document.body.dataset.loaded = "true";
}

async function onCancel() {
  $("#cancel").disabled = true;
  try {
    await postJSON(`${runURL(runId)}/cancel`);
  } catch (err) {
    $("#run-note").textContent = `Cancel failed: ${describeError(err)}`;
  }
  $("#cancel").disabled = false;
  clearTimeout(pollTimer);
  poll();
}

// --- results -------------------------------------------------------------------------------------

// The time unit of the long charts: seconds for short runs, minutes as in the paper, hours for long runs.
function timeAxis(durationS) {
  if (durationS <= 900) return { scale: 1, label: "time [s]", unit: "s" };
  if (durationS <= 48 * 3600) return { scale: 60, label: "time [min]", unit: "min" };
  return { scale: 3600, label: "time [h]", unit: "h" };
}

const scaled = (t, axis) => t.map((v) => (v === null ? null : v / axis.scale));
const MAX_LISTED = 8; // eclipses named in the timeline caption
const MAX_ROWS = 50; // control intervals in the table until "show all"

function caption(el, doc) {
  const text = doc.decimated
    ? `${doc.points.toLocaleString("en-US")} of ${doc.source_points.toLocaleString("en-US")} samples (min/max decimated)`
    : `${doc.points.toLocaleString("en-US")} samples`;
  const next = el.nextElementSibling;
  const cap = next && next.classList.contains("caption") ? next : el.insertAdjacentElement("afterend", h("p", { class: "caption" }));
  cap.textContent = text;
}

function pick(stored, wanted) {
  return wanted.filter((c) => stored.includes(c));
}

// Contiguous spans [t0, t1] where predicate(value) holds, from sampled (possibly decimated) data.
function spansOf(t, values, predicate) {
  const spans = [];
  let start = null;
  for (let i = 0; i < t.length; i++) {
    const on = values[i] !== null && predicate(values[i]);
    if (on && start === null) start = t[i];
    if (!on && start !== null) {
      spans.push([start, t[i]]);
      start = null;
    }
  }
  if (start !== null) spans.push([start, t[t.length - 1]]);
  return spans;
}

function deadzone(run) {
  const scan = run.scenario && run.scenario.control && run.scenario.control.scan;
  const roll = scan && scan.roll && scan.roll.deadzone_deg;
  const pitch = scan && scan.pitch && scan.pitch.deadzone_deg;
  return Math.max(roll || 0, pitch || 0) || null;
}

function errorSeries(doc, { showRef }) {
  const d = doc.data;
  const series = [];
  if (d.delta_x) series.push({ label: "δx [deg]", values: d.delta_x, color: COLORS.x });
  if (d.delta_y) series.push({ label: "δy [deg]", values: d.delta_y, color: COLORS.y });
  if (d.error) series.push({ label: "total error [deg]", values: d.error, color: COLORS.total, width: 1.1 });
  if (d.ref_error) series.push({ label: "error to reference [deg]", values: d.ref_error, color: COLORS.ref, width: 1.1, show: showRef });
  return series;
}

function rateSeries(doc, axes) {
  const colors = { x: COLORS.x, y: COLORS.y, z: COLORS.z };
  return axes.filter((a) => doc.data[`omega_${a}`]).map((a) => ({ label: `ω${a} [deg/s]`, values: doc.data[`omega_${a}`], color: colors[a] }));
}

async function showResults(run) {
  const stored = run.telemetry.channels;
  show($("#results"), true);
  const metricsP = getMetrics(run.id).catch((err) => {
    $("#run-note").textContent = `Metrics unavailable: ${describeError(err)}`;
    return {};
  });
  const errChannels = pick(stored, ["delta_x", "delta_y", "error", "ref_error"]);
  const laneChannels = pick(stored, ["mode", "control_active", "in_eclipse"]);
  const rateChannels = pick(stored, ["omega_x", "omega_y", "omega_z"]);
  const [metrics, errors, lanes, rates, locus] = await Promise.all([
    metricsP,
    errChannels.length ? getTelemetry(run.id, { channels: errChannels, maxPoints: MAX_POINTS }) : null,
    laneChannels.length ? getTelemetry(run.id, { channels: laneChannels, maxPoints: MAX_POINTS }) : null,
    rateChannels.length ? getTelemetry(run.id, { channels: rateChannels, maxPoints: MAX_POINTS }) : null,
    stored.includes("delta_x") && stored.includes("delta_y") ? getTelemetry(run.id, { channels: ["delta_x", "delta_y"], maxPoints: LOCUS_POINTS }) : null,
  ]);
  const intervals = (metrics.control_intervals || []).filter((iv) => iv.end_s !== null && iv.end_s !== undefined);
  const axis = timeAxis(run.duration_s);
  const spans = intervals.map((iv) => [iv.start_s / axis.scale, iv.end_s / axis.scale]);
  const modes = lanes && lanes.data.mode ? lanes.data.mode : [];
  const showRef = modes.some((m) => m === 3);

  if (errors) {
    const el = $("#chart-errors");
    lineChart(el, { x: scaled(errors.t, axis), series: errorSeries(errors, { showRef }), xLabel: axis.label, yLabel: "deg", spans, group: "run", height: 300 });
    caption(el, errors);
  }
  if (lanes) renderTimeline(lanes, intervals, axis);
  if (rates) {
    const xy = $("#chart-rates-xy");
    lineChart(xy, { x: scaled(rates.t, axis), series: rateSeries(rates, ["x", "y"]), xLabel: axis.label, yLabel: "deg/s", spans, group: "run" });
    const z = $("#chart-rates-z");
    lineChart(z, { x: scaled(rates.t, axis), series: rateSeries(rates, ["z"]), xLabel: axis.label, yLabel: "deg/s", spans, group: "run", height: 200 });
    caption(z, rates);
  }
  if (locus) renderLocus(locus);
  renderMetrics(metrics);
  renderIntervalPicker(run, intervals);
  const acqEnd = acquisitionEnd(metrics, lanes);
  if (acqEnd !== null && acqEnd + 60 < run.duration_s) await renderAcquisition(run, acqEnd);
  else if (acqEnd !== null) {
    // The whole run is the acquisition: the charts above are the paper's Fig. 4.
    $("#errors .fig").textContent = "(Fig. 4)";
    $("#rates .fig").textContent = "(Fig. 4)";
  }
}

function renderTimeline(doc, intervals, axis) {
  const d = doc.data;
  const lanes = [];
  if (d.mode) lanes.push({ label: "mode", values: d.mode, color: (v) => COLORS.modes[Math.round(v)] || "#999", format: (v) => MODE_NAMES[Math.round(v)] || String(v) });
  if (d.control_active) lanes.push({ label: "control", values: d.control_active, color: (v) => (v > 0.5 ? COLORS.control : null), format: (v) => (v > 0.5 ? "yes" : "no") });
  if (d.in_eclipse) lanes.push({ label: "eclipse", values: d.in_eclipse, color: (v) => (v > 0.5 ? COLORS.eclipse : null), format: (v) => (v > 0.5 ? "in shadow" : "sunlit") });
  const el = $("#chart-timeline");
  laneChart(el, { x: scaled(doc.t, axis), lanes, xLabel: axis.label, group: "run" });
  const eclipses = d.in_eclipse ? spansOf(doc.t, d.in_eclipse, (v) => v > 0.5) : [];
  const usedModes = d.mode ? [...new Set(d.mode.filter((v) => v !== null).map((v) => MODE_NAMES[Math.round(v)] || v))] : [];
  const legend = h("p", { class: "caption" });
  legend.append(`Modes: ${usedModes.join(", ") || "—"} · ${intervals.length} control interval(s) · ${eclipses.length} eclipse(s)`);
  if (eclipses.length) {
    const listed = eclipses.slice(0, MAX_LISTED).map(([a, b]) => `${num(a / axis.scale, 4)}–${num(b / axis.scale, 4)} ${axis.unit}`);
    if (eclipses.length > MAX_LISTED) listed.push("…");
    legend.append(` (${listed.join(", ")})`);
  }
  const next = el.nextElementSibling;
  if (next && next.classList.contains("caption")) next.replaceWith(legend);
  else el.insertAdjacentElement("afterend", legend);
}

function renderLocus(doc) {
  const el = $("#chart-locus");
  const xs = doc.data.delta_x;
  const ys = doc.data.delta_y;
  const first = xs.findIndex((v, i) => v !== null && ys[i] !== null);
  let last = xs.length - 1;
  while (last > 0 && (xs[last] === null || ys[last] === null)) last--;
  const marks = first >= 0 ? [
    { x: xs[first], y: ys[first], label: "start", color: COLORS.z },
    { x: xs[last], y: ys[last], label: "end", color: COLORS.y },
  ] : [];
  locusChart(el, { xs, ys, xLabel: "δx [deg]", yLabel: "δy [deg]", color: COLORS.x, marks, label: "Sun" });
  caption(el, doc);
}

// --- Fig. 4: acquisition -------------------------------------------------------------------------

function acquisitionEnd(metrics, lanes) {
  let end = null;
  if (lanes && lanes.data.mode) {
    lanes.data.mode.forEach((m, i) => {
      if (m === 1) end = lanes.t[i];
    });
  }
  if (end === null) return null;
  if (metrics.acquisition_time_s !== null && metrics.acquisition_time_s !== undefined) end = Math.max(end, metrics.acquisition_time_s);
  return end;
}

async function renderAcquisition(run, endS) {
  const channels = pick(run.telemetry.channels, ["delta_x", "delta_y", "error", "omega_x", "omega_y", "omega_z"]);
  const doc = await getTelemetry(run.id, { channels, startS: 0, endS: Math.max(600, endS + 60), maxPoints: MAX_POINTS });
  show($("#acquisition"), true);
  lineChart($("#chart-acq-errors"), { x: doc.t, series: errorSeries(doc, { showRef: false }), xLabel: "time [s]", yLabel: "deg", group: "acq" });
  const el = $("#chart-acq-rates");
  lineChart(el, { x: doc.t, series: rateSeries(doc, ["x", "y", "z"]), xLabel: "time [s]", yLabel: "deg/s", group: "acq", height: 220 });
  caption(el, doc);
}

// --- Fig. 7: one control interval ----------------------------------------------------------------

function renderIntervalPicker(run, intervals) {
  if (!intervals.length) {
    $("#interval-note").textContent = "No control interval in this run (control intervals start once the scan mode is armed, every half orbit).";
    for (const id of ["#chart-interval-errors", "#chart-interval-pulses"]) show($(id), false);
    return;
  }
  const select = clear($("#interval-select"));
  intervals.forEach((iv, k) => select.append(h("option", { value: String(k), text: `#${k + 1} at ${num(iv.start_s / 60, 4)} min` })));
  select.value = String(Math.min(1, intervals.length - 1)); // the paper shows one after the first
  select.onchange = () => renderInterval(run, intervals[Number(select.value)], Number(select.value));
  show($("#interval-picker"), intervals.length > 1);
  return renderInterval(run, intervals[Number(select.value)], Number(select.value));
}

// Stepped lanes of thruster pulses: lane + sign while a pulse of that axis is on.
function pulseLanes(pulses, t0, t1, origin) {
  const offsets = { x: 2.5, y: 0, z: -2.5 };
  const times = new Set([t0, t1]);
  for (const p of pulses) {
    times.add(p.t_s);
    times.add(p.t_s + p.width_s);
  }
  const xs = [...times].filter((t) => t >= t0 && t <= t1).sort((a, b) => a - b);
  const lanes = {};
  for (const axis of Object.keys(offsets)) {
    const mine = pulses.filter((p) => p.axis === axis);
    lanes[axis] = xs.map((t) => {
      const on = mine.find((p) => p.t_s <= t && t < p.t_s + p.width_s);
      return offsets[axis] + (on ? on.sign : 0);
    });
  }
  return { x: xs.map((t) => t - origin), lanes };
}

async function renderInterval(run, iv, index) {
  const t0 = Math.max(0, iv.start_s - INTERVAL_MARGIN_S);
  const t1 = iv.end_s + INTERVAL_MARGIN_S;
  const channels = pick(run.telemetry.channels, ["delta_x", "delta_y", "error"]);
  const [doc, pulses] = await Promise.all([
    getTelemetry(run.id, { channels, startS: t0, endS: t1, maxPoints: 5000 }),
    getEvents(run.id, { types: ["thruster_pulse"], startS: t0, endS: t1 }),
  ]);
  const origin = iv.start_s;
  const span = [[0, iv.end_s - iv.start_s]];
  const xRange = [t0 - origin, t1 - origin]; // both charts show the whole window, however sparse the samples
  const dz = deadzone(run);
  const errEl = $("#chart-interval-errors");
  lineChart(errEl, {
    x: doc.t.map((t) => t - origin),
    series: errorSeries(doc, { showRef: false }),
    xLabel: "time from interval start [s]",
    yLabel: "deg",
    spans: span,
    band: dz ? [-dz, dz] : null,
    group: "interval",
    xRange,
  });
  caption(errEl, doc);
  const { x, lanes } = pulseLanes(pulses, t0, Math.min(t1, doc.end_s), origin);
  const pulseEl = $("#chart-interval-pulses");
  lineChart(pulseEl, {
    x,
    series: [
      { label: "roll thruster x", values: lanes.x, color: COLORS.x, stepped: true, format: (v) => num(v - 2.5) },
      { label: "pitch thruster y", values: lanes.y, color: COLORS.y, stepped: true, format: (v) => num(v) },
      { label: "yaw thruster z", values: lanes.z, color: COLORS.z, stepped: true, format: (v) => num(v + 2.5) },
    ],
    xLabel: "time from interval start [s]",
    yLabel: "thruster pulses",
    spans: span,
    group: "interval",
    xRange,
    height: 220,
    yRange: [-4, 4],
    yTicks: [[2.5, "x (roll)"], [0, "y (pitch)"], [-2.5, "z (yaw)"]],
  });
  const counted = { x: 0, y: 0, z: 0 };
  for (const p of pulses) counted[p.axis] = (counted[p.axis] || 0) + 1;
  pulseEl.dataset.pulses = String(pulses.length);
  $("#interval-note").textContent = `Interval #${index + 1}: ${num(iv.start_s, 5)}–${num(iv.end_s, 5)} s, shaded; ${dz ? `the ±${num(dz)}° deadzone is grey; ` : ""}thruster pulses from the run's events at their true times and widths, one lane per axis (up: positive torque).`;
  facts($("#interval-facts"), [
    ["Error before", `${num(iv.error_before_deg)}°`],
    ["Error at start", `${num(iv.error_start_deg)}°`],
    ["Error at end", `${num(iv.error_end_deg)}°`],
    ["Pulses", `x ${counted.x} · y ${counted.y} · z ${counted.z}`],
    ["Impulse [N·m·s]", perAxis(iv.impulse_nms)],
    ["Efficiency", iv.efficiency === undefined ? undefined : num(iv.efficiency)],
    ["Efficiency (transverse)", iv.efficiency_transverse === undefined ? undefined : num(iv.efficiency_transverse)],
    ["Efficiency (secular)", iv.efficiency_secular === undefined ? undefined : num(iv.efficiency_secular)],
  ]);
}

// --- metrics -------------------------------------------------------------------------------------

const UNITS = [
  ["_deg_per_hr", "deg/h"],
  ["_deg_s", "deg/s"],
  ["_deg", "deg"],
  ["_rpm", "rpm"],
  ["_pct", "%"],
  ["_kg", "kg"],
  ["_nms", "N·m·s"],
  ["_nm", "N·m"],
  ["_s", "s"],
];

function labelAndUnit(key) {
  for (const [suffix, unit] of UNITS) {
    if (key.endsWith(suffix)) return [key.slice(0, -suffix.length).replaceAll("_", " "), unit];
  }
  return [key.replaceAll("_", " "), ""];
}

function valueText(value) {
  if (value === null || value === undefined) return "—";
  if (typeof value === "object" && !Array.isArray(value)) return perAxis(value);
  if (typeof value === "number") return num(value, 5);
  return String(value);
}

function renderMetrics(metrics) {
  const body = clear($("#metrics-table tbody"));
  for (const [key, value] of Object.entries(metrics)) {
    if (key === "control_intervals") continue;
    const [label, unit] = labelAndUnit(key);
    body.append(h("tr", { dataset: { metric: key } }, h("th", { text: label }), h("td", { class: "num", text: valueText(value) }), h("td", { class: "unit", text: unit })));
  }
  const intervals = metrics.control_intervals || [];
  const table = $("#intervals-table");
  clear(table.tHead);
  clear(table.tBodies[0]);
  show($("#intervals-empty"), intervals.length === 0);
  if (!intervals.length) return;
  const keys = Object.keys(intervals[0]);
  table.tHead.append(h("tr", {}, h("th", { text: "#" }), ...keys.map((k) => {
    const [label, unit] = labelAndUnit(k);
    return h("th", { class: "num", text: unit ? `${label} [${unit}]` : label });
  })));
  const rows = (count) => {
    clear(table.tBodies[0]);
    intervals.slice(0, count).forEach((iv, k) => table.tBodies[0].append(h("tr", {}, h("td", { text: String(k + 1) }), ...keys.map((key) => h("td", { class: "num", text: valueText(iv[key]) })))));
  };
  rows(MAX_ROWS);
  const more = $("#intervals-more");
  show(more, intervals.length > MAX_ROWS);
  more.textContent = `Show all ${intervals.length.toLocaleString("en-US")} intervals`;
  more.onclick = () => {
    rows(intervals.length);
    show(more, false);
  };
}

// --- start ---------------------------------------------------------------------------------------

$("#cancel").addEventListener("click", onCancel);

(async () => {
  let run;
  try {
    run = await getRun(runId);
  } catch (err) {
    const notFound = err instanceof ApiError && err.status === 404;
    $("#run-title").textContent = notFound ? "Run not found" : "Run unavailable";
    $("#run-error").textContent = notFound ? `No run with id ${runId} on this server.` : describeError(err);
    show($("#run-error"), true);
    document.body.dataset.loaded = "true";
    return;
  }
  await follow(run);
})().catch((err) => {
  $("#run-error").textContent = `Could not show the results: ${describeError(err)}`;
  show($("#run-error"), true);
  document.body.dataset.loaded = "error";
});

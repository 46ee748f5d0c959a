// Fig. 9: the normalised secular gravity-gradient torque Ts/(K I) against theta_s, one curve per node
// angle beta, for the inclination in the form (GET /dashboard/api/secular, engine.analysis.secular).
import { describeError, getJSON } from "./api.js";
import { PALETTE, lineChart } from "./charts.js";
import { $, clear, facts, h, show } from "./dom.js";
import { num } from "./format.js";

const form = $("#secular-form");

function readQuery() {
  const q = new URLSearchParams(window.location.search);
  if (q.has("inclination_deg")) $("#inclination").value = q.get("inclination_deg");
  if (q.has("theta_step_deg")) $("#theta-step").value = q.get("theta_step_deg");
}

async function plot() {
  const q = new URLSearchParams({ inclination_deg: $("#inclination").value, theta_step_deg: $("#theta-step").value });
  const status = $("#secular-status");
  status.textContent = "Computing…";
  let doc;
  try {
    doc = await getJSON(`/dashboard/api/secular?${q}`);
  } catch (err) {
    status.textContent = "";
    $("#secular-error").textContent = describeError(err);
    show($("#secular-error"), true);
    document.body.dataset.loaded = "error";
    return;
  }
  show($("#secular-error"), false);
  window.history.replaceState(null, "", `?${q}`);
  const series = doc.curves.map((c, k) => ({
    label: `β = ${num(c.beta_deg)}°`,
    values: c.ts_over_ki,
    color: PALETTE[k % PALETTE.length],
    dash: c.beta_deg >= 180 ? [6, 3] : undefined,
    width: 1.6,
  }));
  lineChart($("#chart-secular"), {
    x: doc.theta_s_deg,
    series,
    xLabel: "Sun angle θs [deg]",
    yLabel: "Ts / KI",
    height: 420,
    yRange: [0, 0.27],
    band: [doc.peak_ts_over_ki - 0.001, doc.peak_ts_over_ki + 0.001],
  });
  facts($("#secular-facts"), [
    ["Inclination ξ", `${num(doc.inclination_deg)}°`],
    ["Obliquity γ", `${num(doc.obliquity_deg)}°`],
    ["Peak Ts/KI", `${num(doc.peak_ts_over_ki)} (where |s| = cos 45° = ${num(doc.peak_condition_sine, 4)}; grey line)`],
    ["Maxima of the computer search", `${doc.maxima_count}${doc.maxima_count_paper !== null ? ` (paper: ${doc.maxima_count_paper})` : ""}`],
    ["Search rule", doc.maxima_rule],
  ]);
  const body = clear($("#zeros-table tbody"));
  for (const z of doc.zeros) {
    body.append(h("tr", {}, h("td", { class: "num", text: num(z.beta_deg) }), h("td", { class: "num", text: num(z.theta_s_deg, 4) }), h("td", { class: "num", text: num(z.theta_s_deg + 180, 4) })));
  }
  status.textContent = `${doc.curves.length} curves × ${doc.theta_s_deg.length} points; dashed: β ≥ 180° (β = 0° and 360° coincide)`;
  document.body.dataset.loaded = "true";
}

form.addEventListener("submit", (event) => {
  event.preventDefault();
  plot();
});
readQuery();
plot();

// Numbers, times and run states as text and small elements.
import { h } from "./dom.js";

export function num(value, digits = 3) {
  if (value === null || value === undefined || Number.isNaN(value)) return "—";
  if (typeof value !== "number") return String(value);
  if (value === 0) return "0";
  const abs = Math.abs(value);
  if (abs >= 1e6 && Number.isInteger(value)) return value.toLocaleString("en-US");
  if (abs >= 1e6 || abs < 1e-3) return value.toExponential(digits - 1);
  return Number(value.toPrecision(digits + 1)).toLocaleString("en-US", { maximumFractionDigits: 6 });
}

export function withUnit(value, unit, digits = 3) {
  const text = num(value, digits);
  return text === "—" || !unit ? text : `${text} ${unit}`;
}

function seconds(value) {
  return Number.isInteger(value) ? `${value.toLocaleString("en-US")} s` : `${num(value, 5)} s`;
}

export function duration(value) {
  if (value === null || value === undefined) return "—";
  const s = Math.abs(value);
  if (s < 120) return `${num(value, 3)} s`;
  if (s < 7200) return `${num(value / 60, 3)} min (${seconds(value)})`;
  if (s < 3 * 86400) return `${num(value / 3600, 3)} h (${seconds(value)})`;
  return `${num(value / 86400, 3)} d (${seconds(value)})`;
}

// The largest sensible unit only ("3.33 h"), for tables.
export function durationShort(value) {
  const full = duration(value);
  return full.replace(/ \(.*\)$/, "");
}

export function when(iso) {
  if (!iso) return "—";
  const d = new Date(iso);
  if (Number.isNaN(d.getTime())) return iso;
  return d.toLocaleString("en-GB", { year: "numeric", month: "short", day: "2-digit", hour: "2-digit", minute: "2-digit", second: "2-digit" });
}

export function stateBadge(state) {
  return h("span", { class: `badge state-${state}`, text: state, dataset: { state } });
}

export const ACTIVE_STATES = new Set(["queued", "running"]);

// A progress bar; ``fraction`` in [0, 1].
export function progressBar(fraction, state = "running", label = null) {
  const pct = Math.max(0, Math.min(1, Number(fraction) || 0)) * 100;
  const fill = h("span", { class: "fill" });
  fill.style.width = `${pct.toFixed(1)}%`;
  return h(
    "span",
    { class: `progress state-${state}`, role: "progressbar", "aria-valuemin": "0", "aria-valuemax": "100", "aria-valuenow": pct.toFixed(0) },
    fill,
    h("span", { class: "label", text: label ?? `${pct.toFixed(0)}%` }),
  );
}

// "x / y / z" of an {x, y, z} object.
export function perAxis(value, digits = 3) {
  if (!value || typeof value !== "object") return num(value, digits);
  return ["x", "y", "z"].map((k) => `${k} ${num(value[k], digits)}`).join(" · ");
}

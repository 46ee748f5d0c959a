// Charts on the vendored uPlot (window.uPlot, static/vendor/uplot): time series with shaded spans,
// lane timelines, scatter, histogram and an x-y locus. Every chart element gets data-points,
// data-series and (after its first draw) data-rendered="true", which the browser tests read.

const uPlot = window.uPlot;

export const COLORS = {
  x: "#1f6fb4",
  y: "#d4442b",
  z: "#2e9b4e",
  total: "#1d1d1f",
  ref: "#8c6bb1",
  shade: "rgba(255, 153, 0, 0.17)",
  band: "rgba(110, 110, 110, 0.10)",
  eclipse: "#3b3f52",
  control: "#f08c00",
  modes: ["#b8bcc6", "#7b61c9", "#1f6fb4", "#12a4a0"],
};

export const PALETTE = ["#1f6fb4", "#d4442b", "#2e9b4e", "#8c6bb1", "#f08c00", "#12a4a0", "#c2417b", "#6b6b6b", "#1d1d1f"];

export const MODE_NAMES = ["free", "sun acquisition", "celestial scan", "offset scan"];

const Y_AXIS_SIZE = 84; // the same for every time chart, so stacked charts share their plot area

const charts = new Map(); // element -> uPlot, so a redraw replaces the old chart

function widthOf(el) {
  const w = el.clientWidth || (el.parentElement && el.parentElement.clientWidth) || 800;
  return Math.max(280, Math.floor(w));
}

function finite(values) {
  let n = 0;
  for (const v of values) if (v !== null && v !== undefined && Number.isFinite(v)) n++;
  return n;
}

function mount(el, opts, data, { square = false } = {}) {
  const old = charts.get(el);
  if (old) old.destroy();
  el.dataset.rendered = "false";
  const width = widthOf(el);
  opts.width = width;
  opts.height = square ? Math.min(width, opts.height || width) : opts.height || 260;
  opts.hooks = opts.hooks || {};
  opts.hooks.draw = [...(opts.hooks.draw || []), () => (el.dataset.rendered = "true")];
  const u = new uPlot(opts, data, el);
  charts.set(el, u);
  if (!el._observer) {
    let pending = false;
    el._observer = new ResizeObserver(() => {
      if (pending) return;
      pending = true;
      requestAnimationFrame(() => {
        pending = false;
        const chart = charts.get(el);
        const w = widthOf(el);
        if (chart && Math.abs(chart.width - w) > 2) chart.setSize({ width: w, height: square ? Math.min(w, chart.height) : chart.height });
      });
    });
    el._observer.observe(el);
  }
  return u;
}

export function destroyChart(el) {
  const u = charts.get(el);
  if (u) u.destroy();
  charts.delete(el);
}

// Paint spans [x0, x1] of the x scale behind the series (control intervals, eclipses).
function shadeSpans(spans, color) {
  return (u) => {
    if (!spans || !spans.length) return;
    const { ctx, bbox } = u;
    ctx.save();
    ctx.fillStyle = color;
    for (const [a, b] of spans) {
      const x0 = Math.max(bbox.left, u.valToPos(a, "x", true));
      const x1 = Math.min(bbox.left + bbox.width, u.valToPos(b, "x", true));
      if (x1 > x0) ctx.fillRect(x0, bbox.top, Math.max(1, x1 - x0), bbox.height);
    }
    ctx.restore();
  };
}

// Paint a horizontal band [lo, hi] of the y scale (a deadzone).
function shadeBand(lo, hi, color) {
  return (u) => {
    const { ctx, bbox } = u;
    const y0 = u.valToPos(hi, "y", true);
    const y1 = u.valToPos(lo, "y", true);
    ctx.save();
    ctx.fillStyle = color;
    ctx.fillRect(bbox.left, Math.max(bbox.top, y0), bbox.width, Math.min(bbox.top + bbox.height, y1) - Math.max(bbox.top, y0));
    ctx.restore();
  };
}

// Charts of one group share the x zoom (drag to zoom one, double-click to reset).
const groups = new Map();

function joinGroup(name, u) {
  if (!name) return;
  const members = groups.get(name) || new Set();
  groups.set(name, members);
  members.add(u);
  u.hooks.destroy = [...(u.hooks.destroy || []), () => members.delete(u)];
}

function zoomHook(name) {
  let busy = false;
  return (u, key) => {
    if (!name || key !== "x" || busy) return;
    const members = groups.get(name);
    if (!members) return;
    const { min, max } = u.scales.x;
    busy = true;
    for (const other of members) {
      if (other !== u && (other.scales.x.min !== min || other.scales.x.max !== max)) other.setScale("x", { min, max });
    }
    busy = false;
  };
}

/**
 * A time-series chart.
 * spec: {x, series: [{label, values, color, width, dash, show, stepped, format}], xLabel, yLabel, height,
 *        spans: [[x0, x1]], band: [lo, hi], group, xRange: [lo, hi], yRange: [lo, hi], yTicks: [[value, label]]}
 */
export function lineChart(el, spec) {
  const series = [{ label: spec.xLabel || "x" }];
  for (const s of spec.series) {
    series.push({
      label: s.label,
      stroke: s.color,
      width: s.width ?? 1.4,
      dash: s.dash,
      show: s.show ?? true,
      spanGaps: false,
      points: { show: false },
      paths: s.stepped ? uPlot.paths.stepped({ align: 1 }) : undefined,
      value: s.format ? (u, v) => (v === null || v === undefined ? "—" : s.format(v)) : undefined,
    });
  }
  const hooks = { drawClear: [] };
  if (spec.spans) hooks.drawClear.push(shadeSpans(spec.spans, spec.spanColor || COLORS.shade));
  if (spec.band) hooks.drawClear.push(shadeBand(spec.band[0], spec.band[1], COLORS.band));
  if (spec.group) hooks.setScale = [zoomHook(spec.group)];
  const opts = {
    height: spec.height || 260,
    scales: { x: spec.xRange ? { time: false, range: spec.xRange } : { time: false }, y: spec.yRange ? { range: spec.yRange } : {} },
    axes: [
      { label: spec.xLabel, labelSize: 20, grid: { stroke: "rgba(0,0,0,0.07)" } },
      {
        label: spec.yLabel,
        labelSize: 20,
        size: Y_AXIS_SIZE,
        grid: { stroke: "rgba(0,0,0,0.07)" },
        splits: spec.yTicks ? () => spec.yTicks.map((t) => t[0]) : undefined,
        values: spec.yTicks ? () => spec.yTicks.map((t) => t[1]) : undefined,
      },
    ],
    series,
    cursor: spec.group ? { sync: { key: spec.group } } : {},
    legend: { live: true },
    hooks,
  };
  const data = [spec.x, ...spec.series.map((s) => s.values)];
  const u = mount(el, opts, data);
  joinGroup(spec.group, u);
  el.dataset.points = String(spec.x.length);
  el.dataset.series = String(spec.series.length);
  el.dataset.finite = String(spec.series.reduce((n, s) => n + finite(s.values), 0));
  return u;
}

/**
 * Lanes of on/off (or enumerated) states against time, e.g. mode, control and eclipse.
 * spec: {x, lanes: [{label, values, color(v) -> css or null, format(v)}], xLabel, group, height}
 */
export function laneChart(el, spec) {
  const n = spec.lanes.length;
  const laneOf = (k) => n - 1 - k; // first lane on top
  const drawLanes = (u) => {
    const { ctx, bbox } = u;
    const xs = u.data[0];
    ctx.save();
    spec.lanes.forEach((lane, k) => {
      const values = u.data[k + 1];
      const top = u.valToPos(laneOf(k) + 0.85, "y", true);
      const bottom = u.valToPos(laneOf(k) + 0.15, "y", true);
      // Runs of samples with one colour become one rectangle, in whole pixels (no seams).
      let runColor = null;
      let runStart = 0;
      const flush = (endX) => {
        if (!runColor) return;
        const x0 = Math.round(Math.max(bbox.left, u.valToPos(runStart, "x", true)));
        const x1 = Math.round(Math.min(bbox.left + bbox.width, u.valToPos(endX, "x", true)));
        if (x1 > bbox.left && x0 < bbox.left + bbox.width) {
          ctx.fillStyle = runColor;
          ctx.fillRect(x0, Math.round(top), Math.max(1, x1 - x0), Math.round(bottom - top));
        }
      };
      for (let i = 0; i < xs.length; i++) {
        const color = values[i] === null ? null : lane.color(values[i]);
        if (color === runColor) continue;
        flush(xs[i]);
        runColor = color;
        runStart = xs[i];
      }
      flush(xs[xs.length - 1]);
    });
    ctx.restore();
  };
  const series = [{ label: spec.xLabel || "x" }];
  for (const lane of spec.lanes) {
    series.push({
      label: lane.label,
      stroke: "transparent",
      width: 0,
      points: { show: false },
      paths: () => null,
      value: (u, v) => (v === null || v === undefined ? "—" : lane.format ? lane.format(v) : String(v)),
    });
  }
  const opts = {
    height: spec.height || 26 * n + 60,
    scales: { x: { time: false }, y: { range: [0, n] } },
    axes: [
      { label: spec.xLabel, labelSize: 20, grid: { stroke: "rgba(0,0,0,0.07)" } },
      {
        size: Y_AXIS_SIZE + 20, // no axis label: its 20 px go to the lane names
        grid: { show: false },
        ticks: { show: false },
        splits: () => spec.lanes.map((_, k) => laneOf(k) + 0.5),
        values: (u, splits) => splits.map((s) => spec.lanes[n - 1 - Math.floor(s)].label),
      },
    ],
    series,
    cursor: spec.group ? { sync: { key: spec.group }, y: false, points: { show: false } } : { y: false, points: { show: false } },
    legend: { live: true },
    hooks: { draw: [drawLanes], setScale: spec.group ? [zoomHook(spec.group)] : [] },
  };
  const data = [spec.x, ...spec.lanes.map((l) => l.values)];
  const u = mount(el, opts, data);
  joinGroup(spec.group, u);
  el.dataset.points = String(spec.x.length);
  el.dataset.series = String(n);
  el.dataset.finite = String(spec.lanes.reduce((c, l) => c + finite(l.values), 0));
  return u;
}

// A polyline through (xs[i], ys[i]) in the given order (uPlot's own paths expect sorted x).
function polyline(u, seriesIdx) {
  const [xs, ys] = u.data[seriesIdx];
  const path = new Path2D();
  let pen = false;
  for (let i = 0; i < xs.length; i++) {
    const x = xs[i];
    const y = ys[i];
    if (x === null || y === null || !Number.isFinite(x) || !Number.isFinite(y)) {
      pen = false;
      continue;
    }
    const px = u.valToPos(x, "x", true);
    const py = u.valToPos(y, "y", true);
    if (pen) path.lineTo(px, py);
    else path.moveTo(px, py);
    pen = true;
  }
  return { stroke: path, fill: null, clip: null, band: null, gaps: null, flags: 0 };
}

/**
 * An x-y locus in equal scales (the Sun seen from the spacecraft, Fig. 8).
 * spec: {xs, ys, xLabel, yLabel, color, marks: [{x, y, label, color}]}
 */
export function locusChart(el, spec) {
  let r = 0;
  for (let i = 0; i < spec.xs.length; i++) {
    if (Number.isFinite(spec.xs[i])) r = Math.max(r, Math.abs(spec.xs[i]));
    if (Number.isFinite(spec.ys[i])) r = Math.max(r, Math.abs(spec.ys[i]));
  }
  r = r > 0 ? r * 1.08 : 1;
  const drawMarks = (u) => {
    const { ctx } = u;
    ctx.save();
    ctx.font = `${Math.round(11 * devicePixelRatio)}px system-ui, sans-serif`;
    for (const m of spec.marks || []) {
      const px = u.valToPos(m.x, "x", true);
      const py = u.valToPos(m.y, "y", true);
      ctx.fillStyle = m.color;
      ctx.beginPath();
      ctx.arc(px, py, 4 * devicePixelRatio, 0, 2 * Math.PI);
      ctx.fill();
      ctx.fillText(m.label, px + 6 * devicePixelRatio, py - 6 * devicePixelRatio);
    }
    ctx.restore();
  };
  const opts = {
    mode: 2,
    height: spec.height || 520,
    scales: { x: { time: false, auto: false, range: [-r, r] }, y: { auto: false, range: [-r, r] } },
    axes: [
      { label: spec.xLabel, labelSize: 20, grid: { stroke: "rgba(0,0,0,0.07)" } },
      { label: spec.yLabel, labelSize: 20, size: 60, grid: { stroke: "rgba(0,0,0,0.07)" } },
    ],
    series: [
      {},
      {
        label: spec.label || "locus",
        stroke: spec.color || COLORS.x,
        width: 1,
        paths: polyline,
        points: { show: false },
        facets: [
          { scale: "x", auto: false },
          { scale: "y", auto: false },
        ],
      },
    ],
    cursor: { show: false },
    legend: { show: false },
    hooks: { draw: [drawMarks] },
  };
  const u = mount(el, opts, [null, [spec.xs, spec.ys]], { square: true });
  el.dataset.points = String(spec.xs.length);
  el.dataset.series = "1";
  el.dataset.finite = String(Math.min(finite(spec.xs), finite(spec.ys)));
  return u;
}

/** Points (x sorted for uPlot), no lines. spec: {xs, ys, xLabel, yLabel, color} */
export function scatterChart(el, spec) {
  const pairs = [];
  for (let i = 0; i < spec.xs.length; i++) {
    if (Number.isFinite(spec.xs[i]) && Number.isFinite(spec.ys[i])) pairs.push([spec.xs[i], spec.ys[i]]);
  }
  pairs.sort((a, b) => a[0] - b[0]);
  const opts = {
    height: spec.height || 320,
    scales: { x: { time: false } },
    axes: [
      { label: spec.xLabel, labelSize: 20, grid: { stroke: "rgba(0,0,0,0.07)" } },
      { label: spec.yLabel, labelSize: 20, size: 70, grid: { stroke: "rgba(0,0,0,0.07)" } },
    ],
    series: [
      { label: spec.xLabel },
      { label: spec.yLabel, stroke: spec.color || COLORS.x, fill: spec.color || COLORS.x, paths: () => null, points: { show: true, size: 7, fill: spec.color || COLORS.x } },
    ],
    legend: { live: true },
  };
  const u = mount(el, opts, [pairs.map((p) => p[0]), pairs.map((p) => p[1])]);
  el.dataset.points = String(pairs.length);
  el.dataset.series = "1";
  el.dataset.finite = String(pairs.length);
  return u;
}

/** Counts of values in equal bins. spec: {values, bins, xLabel, color} */
export function histogramChart(el, spec) {
  const values = spec.values.filter((v) => Number.isFinite(v));
  const lo = Math.min(...values);
  const hi = Math.max(...values);
  const bins = Math.max(1, Math.min(spec.bins || Math.ceil(Math.sqrt(values.length)) + 1, 40));
  const width = hi > lo ? (hi - lo) / bins : 1;
  const centers = Array.from({ length: bins }, (_, k) => (hi > lo ? lo + (k + 0.5) * width : lo));
  const counts = new Array(bins).fill(0);
  for (const v of values) counts[Math.min(bins - 1, Math.floor(hi > lo ? (v - lo) / width : 0))]++;
  const opts = {
    height: spec.height || 280,
    scales: { x: { time: false, range: hi > lo ? [lo, hi] : [lo - 1, lo + 1] }, y: { range: [0, Math.max(...counts) + 1] } },
    axes: [
      { label: spec.xLabel, labelSize: 20, grid: { stroke: "rgba(0,0,0,0.07)" } },
      { label: "members", labelSize: 20, size: 50, grid: { stroke: "rgba(0,0,0,0.07)" } },
    ],
    series: [
      { label: spec.xLabel },
      { label: "members", stroke: spec.color || COLORS.x, fill: "rgba(31, 111, 180, 0.35)", paths: uPlot.paths.bars({ size: [0.92, Infinity] }), points: { show: false } },
    ],
    legend: { live: true },
  };
  const u = mount(el, opts, [centers, counts]);
  el.dataset.points = String(values.length);
  el.dataset.series = "1";
  el.dataset.finite = String(values.length);
  return u;
}

// Non-transparent, saturated pixels on the chart's canvas: what data (not axes or grid) was drawn.
export function inkCount(el) {
  const canvas = el.querySelector("canvas");
  if (!canvas) return 0;
  const { data } = canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height);
  let n = 0;
  for (let i = 0; i < data.length; i += 4) {
    const max = Math.max(data[i], data[i + 1], data[i + 2]);
    const min = Math.min(data[i], data[i + 1], data[i + 2]);
    if (data[i + 3] > 128 && max - min > 60) n++;
  }
  return n;
}

// The x range a chart shows now ([min, max]), e.g. after a zoom.
export function xScale(el) {
  const u = charts.get(el);
  return u ? [u.scales.x.min, u.scales.x.max] : null;
}

window.spinaxisCharts = { inkCount, xScale };

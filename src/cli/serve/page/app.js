// The explorer page: sliders and fields -> the server's JSON API -> SVG drawings and a table.
// Every number shown comes from the server (the library); the page only draws.
"use strict";

const FIELDS = [
  // id, label, unit, slider min, max, step, default
  ["apex_height", "apex height", "m", 0.5, 3, 0.01, 1.2],
  ["apex_speed", "apex speed", "m/s", 0, 10, 0.01, 4],
  ["touchdown_angle", "touchdown angle", "rad", -1.2, 1.2, 0.001, 0.2],
  ["stiffness", "stiffness", "N/m", 50, 5000, 1, 500],
  ["mass", "mass", "kg", 0.1, 100, 0.1, 1],
  ["leg_length", "leg length", "m", 0.2, 3, 0.01, 1],
  ["gravity", "gravity", "m/s²", 0.5, 30, 0.01, 9.81],
];
const COLORS = {
  exact: "#000000", geyer: "#1f77b4", "gravity-corrected": "#ff7f0e",
  schwind: "#2ca02c", "gravity-averaged": "#d62728",
};
const DEBOUNCE_MS = 30;
const SVG_NS = "http://www.w3.org/2000/svg";

const state = {
  values: Object.fromEntries(FIELDS.map((f) => [f[0], String(f[6])])),
  angle_from: "neutral",
  methods: ["geyer", "gravity-corrected", "schwind", "gravity-averaged"],
  strides: "10",
};
// Slider-move-to-redraw times (ms), read by the browser test.
// `answered`: the same moves until both answers arrived (debounce and server included).
window.explorerTiming = { samples: [], answered: [], renders: 0 };
let inputAt = null;
let timer = null;
let generation = 0;

const $ = (id) => document.getElementById(id);

function el(name, attrs = {}, parent = null) {
  const node = document.createElementNS(SVG_NS, name);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (parent) parent.appendChild(node);
  return node;
}

function readHash() {
  const params = new URLSearchParams(location.hash.slice(1));
  for (const [id] of FIELDS) if (params.has(id)) state.values[id] = params.get(id);
  if (params.get("angle_from") === "vertical" || params.get("angle_from") === "neutral") {
    state.angle_from = params.get("angle_from");
  }
  if (params.has("methods")) state.methods = params.get("methods").split(",").filter((m) => m);
  if (params.has("strides")) state.strides = params.get("strides");
}

function writeHash() {
  const params = new URLSearchParams(state.values);
  params.set("angle_from", state.angle_from);
  params.set("methods", state.methods.join(","));
  params.set("strides", state.strides);
  history.replaceState(null, "", "#" + params.toString());
}

function buildControls(info) {
  const fields = $("fields");
  for (const [id, label, unit, min, max, step] of FIELDS) {
    const row = document.createElement("div");
    row.className = "row";
    row.innerHTML =
      `<label for="${id}">${label}</label>` +
      `<input type="range" id="${id}-slider" min="${min}" max="${max}" step="${step}" aria-label="${label} slider">` +
      `<input type="number" id="${id}" step="any">` +
      `<span class="unit">${unit}</span>`;
    fields.appendChild(row);
    const slider = row.querySelector("input[type=range]");
    const number = row.querySelector("input[type=number]");
    number.value = state.values[id];
    slider.value = state.values[id];
    slider.addEventListener("input", () => {
      number.value = slider.value;
      changed(id, slider.value);
    });
    number.addEventListener("input", () => {
      slider.value = number.value;
      changed(id, number.value);
    });
  }
  const methods = $("methods");
  for (const name of info.methods) {
    const label = document.createElement("label");
    label.innerHTML = `<input type="checkbox" value="${name}"> ${name}`;
    const box = label.querySelector("input");
    box.checked = state.methods.includes(name);
    box.addEventListener("change", () => {
      state.methods = [...methods.querySelectorAll("input:checked")].map((b) => b.value);
      changed();
    });
    methods.appendChild(label);
  }
  state.methods = state.methods.filter((m) => info.methods.includes(m));
  $("angle_from").value = state.angle_from;
  $("angle_from").addEventListener("change", () => {
    state.angle_from = $("angle_from").value;
    changed();
  });
  $("strides").max = info.max_strides;
  $("strides").value = state.strides;
  $("strides").addEventListener("input", () => {
    state.strides = $("strides").value;
    changed();
  });
}

function changed(id, value) {
  if (id) state.values[id] = value;
  inputAt = performance.now();
  clearTimeout(timer);
  timer = setTimeout(update, DEBOUNCE_MS);
}

function showError(message) {
  const box = $("error");
  box.hidden = !message;
  box.textContent = message || "";
}

// The numbers of the request, or a message naming the first field that is not a number.
function setup() {
  const out = {};
  for (const [id, label] of FIELDS) {
    const text = String(state.values[id]).trim();
    const v = Number(text);
    if (text === "" || !Number.isFinite(v)) return { error: `${label}: "${text}" is not a number` };
    out[id] = v;
  }
  const strides = Number(state.strides);
  if (!Number.isInteger(strides)) return { error: `strides: "${state.strides}" is not a whole number` };
  return { values: out, strides };
}

async function post(path, body, signal) {
  const response = await fetch(path, {
    method: "POST",
    headers: { "content-type": "application/json" },
    body: JSON.stringify(body),
    signal,
  });
  const json = await response.json();
  if (!response.ok) throw new Error(json.error || `HTTP ${response.status}`);
  return json;
}

let inflight = null;

async function update() {
  writeHash();
  const s = setup();
  if (s.error) {
    showError(s.error);
    return;
  }
  const v = s.values;
  const condition = {
    setup: {
      apex_height: v.apex_height, apex_speed: v.apex_speed, stiffness: v.stiffness,
      mass: v.mass, leg_length: v.leg_length, gravity: v.gravity,
    },
    touchdown_angle: v.touchdown_angle,
    angle_from: state.angle_from,
    methods: state.methods,
  };
  if (inflight) inflight.abort();
  inflight = new AbortController();
  const mine = ++generation;
  const started = inputAt;
  try {
    const [stride, run] = await Promise.all([
      post("/api/stride", { condition }, inflight.signal),
      post("/api/simulate", { condition, strides: s.strides }, inflight.signal),
    ]);
    if (mine !== generation) return;
    if (started !== null) window.explorerTiming.answered.push(performance.now() - started);
    showError(null);
    drawStride(stride);
    fillTable(stride);
    drawRun(run);
    requestAnimationFrame(() => {
      if (started !== null) window.explorerTiming.samples.push(performance.now() - started);
      window.explorerTiming.renders += 1;
      document.body.dataset.renders = String(window.explorerTiming.renders);
    });
  } catch (e) {
    if (e.name === "AbortError" || mine !== generation) return;
    showError(e.message);
    window.explorerTiming.renders += 1;
    document.body.dataset.renders = String(window.explorerTiming.renders);
  }
}

// A view mapping world (x, y) into an SVG box; equal scales when `equal`.
function view(points, box, equal) {
  let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
  for (const [x, y] of points) {
    x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
  }
  const padX = (x1 - x0) * 0.04 || 0.1;
  const padY = (y1 - y0) * 0.06 || 0.1;
  x0 -= padX; x1 += padX; y0 -= padY; y1 += padY;
  let sx = box.w / (x1 - x0);
  let sy = box.h / (y1 - y0);
  if (equal) {
    const s = Math.min(sx, sy);
    x0 -= (box.w / s - (x1 - x0)) / 2;
    y0 -= (box.h / s - (y1 - y0)) / 2;
    sx = sy = s;
  }
  return {
    x0, y0, x1: x0 + box.w / sx, y1: y0 + box.h / sy,
    px: (x) => box.x + (x - x0) * sx,
    py: (y) => box.y + box.h - (y - y0) * sy,
  };
}

function polyline(parent, points, v, attrs) {
  if (points.length < 2) return;
  const d = points.map(([x, y]) => `${v.px(x).toFixed(2)},${v.py(y).toFixed(2)}`).join(" ");
  el("polyline", { points: d, fill: "none", ...attrs }, parent);
}

function ticks(lo, hi, count) {
  const raw = (hi - lo) / count;
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= raw);
  const out = [];
  for (let t = Math.ceil(lo / step) * step; t <= hi; t += step) out.push(Math.abs(t) < step / 1e6 ? 0 : t);
  return out;
}

function axes(svg, v, box, xLabel, yLabel) {
  const g = el("g", { class: "axes" }, svg);
  el("rect", { x: box.x, y: box.y, width: box.w, height: box.h, fill: "none", stroke: "#bbb" }, g);
  for (const t of ticks(v.x0, v.x1, 8)) {
    el("line", { x1: v.px(t), x2: v.px(t), y1: box.y + box.h, y2: box.y + box.h + 4, stroke: "#888" }, g);
    el("text", { x: v.px(t), y: box.y + box.h + 16, "text-anchor": "middle" }, g).textContent = +t.toPrecision(6);
  }
  for (const t of ticks(v.y0, v.y1, 5)) {
    el("line", { x1: box.x - 4, x2: box.x, y1: v.py(t), y2: v.py(t), stroke: "#888" }, g);
    el("text", { x: box.x - 6, y: v.py(t) + 4, "text-anchor": "end" }, g).textContent = +t.toPrecision(6);
  }
  el("text", { x: box.x + box.w / 2, y: box.y + box.h + 32, "text-anchor": "middle" }, g).textContent = xLabel;
  el("text", { x: 12, y: box.y + box.h / 2, transform: `rotate(-90 12 ${box.y + box.h / 2})`, "text-anchor": "middle" }, g).textContent = yLabel;
}

function drawPaths(parent, stride, v, inset) {
  const width = inset ? 1.2 : 1.8;
  polyline(parent, [[v.x0, 0], [v.x1, 0]], v, { stroke: "#8a6d3b", "stroke-width": 1 });
  polyline(parent, stride.approach, v, { stroke: "#777", "stroke-width": width });
  const toe = [stride.toe_x, 0];
  polyline(parent, [toe, stride.touchdown], v, { stroke: "#555", "stroke-width": 1.4, "stroke-dasharray": "5 3", class: "leg-touchdown" });
  for (const m of [...stride.maps].reverse()) {
    const color = COLORS[m.key] || "#888";
    const dash = m.key === "exact" ? {} : { "stroke-dasharray": "6 3" };
    polyline(parent, m.stance, v, { stroke: color, "stroke-width": m.key === "exact" ? width + 0.8 : width, ...dash });
    polyline(parent, m.flight, v, { stroke: color, "stroke-width": m.key === "exact" ? width + 0.8 : width, ...dash });
    if (m.liftoff && !inset) {
      polyline(parent, [toe, m.liftoff], v, { stroke: color, "stroke-width": 1, class: "leg-liftoff", "data-key": m.key });
    }
  }
  // The exact apex last, as a ring around the others.
  for (const m of [...stride.maps.slice(1), stride.maps[0]]) {
    if (!m.next_apex) continue;
    const [x, y] = [m.next_apex.x, m.next_apex.height];
    const attrs = {
      cx: v.px(x), cy: v.py(y), r: (inset ? 4 : 3) + (m.key === "exact" ? 3 : 0),
      fill: m.key === "exact" ? "none" : COLORS[m.key] || "#888",
      stroke: COLORS[m.key] || "#888", "stroke-width": m.key === "exact" ? 2 : 1, "data-key": m.key,
      class: inset ? "apex-inset" : "next-apex",
    };
    if (!inset) {
      attrs["data-x"] = String(x);
      attrs["data-height"] = String(y);
    }
    el("circle", attrs, parent);
  }
}

// A colour sample of a map's line (styles set from script: the page's policy refuses inline ones).
function swatch(key) {
  const i = document.createElement("i");
  i.className = "swatch";
  i.style.background = COLORS[key] || "#888";
  return i;
}

function drawStride(stride) {
  const svg = $("stride");
  svg.replaceChildren();
  const box = { x: 50, y: 10, w: 730, h: 360 };
  const points = [...stride.approach, [stride.toe_x, 0]];
  for (const m of stride.maps) points.push(...m.stance, ...m.flight);
  const v = view(points, box, true);
  axes(svg, v, box, "x (m)", "y (m)");
  const clip = el("clipPath", { id: "main-clip" }, el("defs", {}, svg));
  el("rect", { x: box.x, y: box.y, width: box.w, height: box.h }, clip);
  const main = el("g", { "clip-path": "url(#main-clip)" }, svg);
  drawPaths(main, stride, v, false);
  drawInset(svg, stride, v, box);
  const legend = $("legend");
  legend.replaceChildren();
  for (const m of stride.maps) {
    const span = document.createElement("span");
    span.append(swatch(m.key), m.key);
    legend.appendChild(span);
  }
  const rel = stride.relative_angle === null ? "–" : stride.relative_angle.toFixed(4);
  const n = stride.neutral.angle === null ? `none (${stride.neutral.reason})` : stride.neutral.angle.toFixed(4);
  const angles = $("angles");
  angles.textContent = `θ_td = ${stride.touchdown_angle.toFixed(4)} rad, θ_n = ${n} rad, θ_rel = ${rel} rad`;
  angles.dataset.touchdownAngle = String(stride.touchdown_angle);
}

// The next apexes magnified, in the top right corner, with their box marked in the main view.
function drawInset(svg, stride, mainView, box) {
  const apexes = stride.maps.filter((m) => m.next_apex).map((m) => [m.next_apex.x, m.next_apex.height]);
  if (apexes.length === 0) return;
  let spread = 0;
  for (const [x, y] of apexes) {
    spread = Math.max(spread, Math.abs(x - apexes[0][0]), Math.abs(y - apexes[0][1]));
  }
  const half = Math.max(spread * 0.7, 1e-3 * stride.leg_length);
  const cx = apexes.reduce((s, p) => s + p[0], 0) / apexes.length;
  const cy = apexes.reduce((s, p) => s + p[1], 0) / apexes.length;
  // Bottom right: below the rising flight to the next apex, above the ground.
  const inset = { x: box.x + box.w - 196, y: box.y + box.h - 176, w: 190, h: 140 };
  const v = view([[cx - half, cy - half * 0.7], [cx + half, cy + half * 0.7]], inset, true);
  el("rect", {
    x: mainView.px(v.x0), y: mainView.py(v.y1), width: mainView.px(v.x1) - mainView.px(v.x0),
    height: mainView.py(v.y0) - mainView.py(v.y1), fill: "none", stroke: "#999", "stroke-dasharray": "2 2",
  }, svg);
  el("line", {
    x1: mainView.px(v.x1), y1: mainView.py(v.y0), x2: inset.x + inset.w / 2, y2: inset.y,
    stroke: "#999", "stroke-dasharray": "2 2",
  }, svg);
  const g = el("g", { id: "inset" }, svg);
  el("rect", { x: inset.x, y: inset.y, width: inset.w, height: inset.h, fill: "#fff", stroke: "#999" }, g);
  const clip = el("clipPath", { id: "inset-clip" }, el("defs", {}, g));
  el("rect", { x: inset.x, y: inset.y, width: inset.w, height: inset.h }, clip);
  const inner = el("g", { "clip-path": "url(#inset-clip)" }, g);
  drawPaths(inner, stride, v, true);
  el("text", { x: inset.x + 4, y: inset.y + inset.h - 4 }, g).textContent =
    `next apex, ${(inset.w / (v.px(1) - v.px(0)) * 1000).toPrecision(2)} mm wide`;
}

function cell(row, value, digits, field) {
  const td = document.createElement("td");
  if (value === null || value === undefined) {
    td.textContent = "–";
    td.className = "na";
  } else {
    td.textContent = value.toPrecision(digits);
    td.dataset.value = String(value);
  }
  td.dataset.field = field;
  row.appendChild(td);
}

function fillTable(stride) {
  const body = $("results").querySelector("tbody");
  body.replaceChildren();
  for (const m of stride.maps) {
    const row = document.createElement("tr");
    row.dataset.key = m.key;
    const name = document.createElement("td");
    name.append(swatch(m.key), m.key);
    row.appendChild(name);
    const outcome = document.createElement("td");
    outcome.textContent = m.outcome_words;
    outcome.dataset.field = "outcome";
    outcome.dataset.value = m.outcome;
    row.appendChild(outcome);
    cell(row, m.next_apex && m.next_apex.x, 7, "next_apex_x");
    cell(row, m.next_apex && m.next_apex.height, 7, "next_apex_height");
    cell(row, m.next_apex && m.next_apex.speed, 7, "next_apex_speed");
    cell(row, m.pe_ap, 3, "pe_ap");
    cell(row, m.pe_lov, 3, "pe_lov");
    body.appendChild(row);
  }
}

function drawRun(run) {
  const svg = $("run");
  svg.replaceChildren();
  const box = { x: 50, y: 10, w: 730, h: 200 };
  const points = [[0, 0]];
  for (const r of run.runs) points.push(...r.path);
  const v = view(points, box, false);
  axes(svg, v, box, "x (m)", "y (m)");
  const clip = el("clipPath", { id: "run-clip" }, el("defs", {}, svg));
  el("rect", { x: box.x, y: box.y, width: box.w, height: box.h }, clip);
  const g = el("g", { "clip-path": "url(#run-clip)" }, svg);
  polyline(g, [[v.x0, 0], [v.x1, 0]], v, { stroke: "#8a6d3b" });
  for (const r of [...run.runs].reverse()) {
    const color = COLORS[r.key] || "#888";
    polyline(g, r.path, v, { stroke: color, "stroke-width": r.key === "exact" ? 2 : 1.2, ...(r.key === "exact" ? {} : { "stroke-dasharray": "6 3" }) });
    for (const [x, y] of r.apexes) el("circle", { cx: v.px(x), cy: v.py(y), r: 2.5, fill: color, class: "run-apex", "data-key": r.key }, g);
  }
  const list = $("run-summary");
  list.replaceChildren();
  for (const r of run.runs) {
    const li = document.createElement("li");
    const reached = r.apexes.length - 1;
    const last = r.apexes[r.apexes.length - 1];
    const backwards = reached > 0 && last[2] < 0;
    const end = backwards ? "the last apex runs backwards (negative speed): the run ends there"
      : r.outcome !== "ok" ? `last stride: ${r.outcome_words}` : "";
    li.textContent = `${r.key}: ${reached} of ${run.strides} strides to an apex` +
      (reached > 0 ? `, last apex height ${last[1].toFixed(4)} m, speed ${last[2].toFixed(4)} m/s` : "") +
      (end ? `; ${end}` : "");
    li.dataset.key = r.key;
    list.appendChild(li);
  }
}

async function start() {
  readHash();
  let info;
  try {
    const response = await fetch("/api/info");
    info = await response.json();
  } catch (e) {
    showError(`the server does not answer: ${e.message}`);
    return;
  }
  buildControls(info);
  changed();
}

start();

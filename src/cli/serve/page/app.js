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
  ["damping_ratio", "damping ratio ζ", "–", 0, 1, 0.01, 0],
  ["energy_input", "energy input ΔE", "J", -5, 5, 0.01, 0],
];
const LIFTOFF_RULES = ["rest-length", "zero-force"];
const COLORS = {
  exact: "#000000", geyer: "#1f77b4", "gravity-corrected": "#ff7f0e",
  schwind: "#2ca02c", "gravity-averaged": "#d62728", damped: "#9467bd",
};
const DEBOUNCE_MS = 30;
const SVG_NS = "http://www.w3.org/2000/svg";

const state = {
  values: Object.fromEntries(FIELDS.map((f) => [f[0], String(f[6])])),
  angle_from: "neutral",
  liftoff: "rest-length",
  methods: ["geyer", "gravity-corrected", "schwind", "gravity-averaged"],
  strides: "10",
  // The stable-region / viability picture: its settings, and whether it is shown.
  region: {
    kind: "stable-region", method: "exact", shown: false, gait: false,
    k: ["200", "2000", "19"], s: ["0.1", "0.995", "60"], angle: ["0", "0.6", "41"], survival: "24",
  },
};
const REGION_AXES = ["k", "s", "angle"];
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
  if (LIFTOFF_RULES.includes(params.get("liftoff"))) state.liftoff = params.get("liftoff");
  if (params.has("methods")) state.methods = params.get("methods").split(",").filter((m) => m);
  if (params.has("strides")) state.strides = params.get("strides");
  const r = state.region;
  if (params.get("region") === "stable-region" || params.get("region") === "viability") {
    r.kind = params.get("region");
    r.shown = true;
  }
  if (params.has("region_method")) r.method = params.get("region_method");
  for (const axis of REGION_AXES) {
    const parts = (params.get(`region_${axis}`) || "").split(",");
    if (parts.length === 3) r[axis] = parts;
  }
  if (params.has("region_survival")) r.survival = params.get("region_survival");
  r.gait = params.get("region_gait") === "1";
}

function writeHash() {
  const params = new URLSearchParams(state.values);
  params.set("angle_from", state.angle_from);
  params.set("liftoff", state.liftoff);
  params.set("methods", state.methods.join(","));
  params.set("strides", state.strides);
  const r = state.region;
  if (r.shown) params.set("region", r.kind);
  params.set("region_method", r.method);
  for (const axis of REGION_AXES) params.set(`region_${axis}`, r[axis].join(","));
  params.set("region_survival", r.survival);
  if (r.gait) params.set("region_gait", "1");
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
  $("liftoff").value = state.liftoff;
  $("liftoff").addEventListener("change", () => {
    state.liftoff = $("liftoff").value;
    changed();
  });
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
  buildRegionControls(info);
}

// Sets a field of the condition as if typed: its number, its slider and the state.
function setField(id, value) {
  state.values[id] = String(value);
  $(id).value = String(value);
  $(`${id}-slider`).value = String(value);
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

// The request's `setup` from the numbers of `setup()`.
function setupBody(v) {
  return {
    apex_height: v.apex_height, apex_speed: v.apex_speed, stiffness: v.stiffness,
    mass: v.mass, leg_length: v.leg_length, gravity: v.gravity,
    damping_ratio: v.damping_ratio, energy_input: v.energy_input, liftoff: state.liftoff,
  };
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
// The last stride drawn: the region picture marks its condition.
let lastStride = null;

async function update() {
  writeHash();
  const s = setup();
  if (s.error) {
    showError(s.error);
    return;
  }
  const v = s.values;
  const condition = {
    setup: setupBody(v),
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
    lastStride = stride;
    drawRegionMarker();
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
    outcome.textContent = m.refused || m.outcome_words;
    outcome.dataset.field = "outcome";
    outcome.dataset.value = m.refused ? "refused" : m.outcome;
    if (m.refused) outcome.className = "refused";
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
    li.dataset.key = r.key;
    list.appendChild(li);
    if (r.refused) {
      li.textContent = `${r.key}: ${r.refused}`;
      continue;
    }
    const reached = r.apexes.length - 1;
    const last = r.apexes[r.apexes.length - 1];
    const backwards = reached > 0 && last[2] < 0;
    const end = backwards ? "the last apex runs backwards (negative speed): the run ends there"
      : r.outcome !== "ok" ? `last stride: ${r.outcome_words}` : "";
    li.textContent = `${r.key}: ${reached} of ${run.strides} strides to an apex` +
      (reached > 0 ? `, last apex height ${last[1].toFixed(4)} m, speed ${last[2].toFixed(4)} m/s` : "") +
      (end ? `; ${end}` : "");
  }
}

// ---- The stable-region / viability picture ---------------------------------------------------

const REGION_BOX = { x: 62, y: 10, w: 718, h: 318 };
const REGION_COLORS = {
  stable: "#1a7f37", survives: "#2b6cb0", viable: "#1a7f37", leaves: "#f6ad55", fails: "#e2e2e2",
};
const REGION_HELP = {
  "stable-region": "At the energy E of the apex above (held fixed, as in Seyfarth et al. 2002) each cell is a leg " +
    "stiffness k (N/m) and a touchdown angle θ_td (rad from the vertical; the angle of attack is α0 = 90° − θ_td). " +
    "Green: a self-stable periodic gait exists (|λ| < 1). Blue, darker the longer: strides survived from the apex " +
    "above without control, up to the limit. A click loads the cell's k and θ_td (from the vertical) into the stride view.",
  viability: "At the energy E and the stiffness above, each row is an apex of normalised height s = m g y_a / E " +
    "(its speed follows from E), each column a touchdown angle θ_td (rad from the vertical). Green: the step keeps the " +
    "runner in the viability kernel (Heim & Spröwitz 2019); orange: it reaches a next apex outside the kernel; grey: it " +
    "fails (falls, runs backwards or starts with the toe in the ground). A click loads that apex and θ_td into the stride view.",
};
// The last picture: its kind, the server's answer, the condition clicked.
let region = null;

function buildRegionControls(info) {
  const r = state.region;
  const method = $("region-method");
  for (const name of info.methods) {
    const option = document.createElement("option");
    option.value = option.textContent = name;
    method.appendChild(option);
  }
  if (![...method.options].some((o) => o.value === r.method)) r.method = "exact";
  method.value = r.method;
  method.addEventListener("change", () => { r.method = method.value; writeHash(); });
  $("region-kind").value = r.kind;
  $("region-kind").addEventListener("change", () => {
    r.kind = $("region-kind").value;
    showRegionKind();
    writeHash();
  });
  for (const axis of REGION_AXES) {
    ["min", "max", "count"].forEach((end, i) => {
      const input = $(`region-${axis}-${end}`);
      input.value = r[axis][i];
      input.addEventListener("input", () => { r[axis][i] = input.value; writeHash(); });
    });
  }
  $("region-angle-count").max = info.max_axis_count;
  $("region-survival").value = r.survival;
  $("region-survival").max = info.max_survival_limit;
  $("region-survival").addEventListener("input", () => { r.survival = $("region-survival").value; writeHash(); });
  $("region-gait").checked = r.gait;
  $("region-gait").addEventListener("change", () => { r.gait = $("region-gait").checked; writeHash(); });
  $("region-compute").addEventListener("click", computeRegion);
  const canvas = $("region");
  canvas.addEventListener("click", (e) => {
    const cell = regionCellAt(e);
    if (cell) loadRegionCell(cell.i, cell.j);
  });
  canvas.addEventListener("mousemove", (e) => {
    const cell = regionCellAt(e);
    $("region-hover").textContent = cell ? describeRegionCell(cell.i, cell.j) : "";
  });
  showRegionKind();
  if (r.shown) {
    computeRegion();
  } else {
    const ctx = regionContext(canvas);
    ctx.fillStyle = "#666";
    ctx.font = "14px system-ui, sans-serif";
    ctx.textAlign = "center";
    ctx.fillText("“compute” draws the picture for the condition above", 400, 190);
  }
}

function showRegionKind() {
  const kind = state.region.kind;
  for (const node of document.querySelectorAll("#region-controls [data-kind]")) {
    node.hidden = node.dataset.kind !== kind;
  }
  $("region-help").textContent = REGION_HELP[kind];
}

// An axis of the request from its three fields, or a message naming the one that is wrong.
function regionAxis(axis, label) {
  const [min, max, count] = state.region[axis].map((t) => String(t).trim());
  for (const [name, text] of [["from", min], ["to", max]]) {
    if (text === "" || !Number.isFinite(Number(text))) return { error: `${label} ${name}: "${text}" is not a number` };
  }
  if (!/^\d+$/.test(count)) return { error: `${label} count: "${count}" is not a whole number` };
  return { axis: { min: Number(min), max: Number(max), count: Number(count) } };
}

function regionDone(message) {
  const status = $("region-status");
  status.textContent = message;
  document.body.dataset.regionRenders = String(Number(document.body.dataset.regionRenders || "0") + 1);
}

async function computeRegion() {
  const r = state.region;
  const s = setup();
  const angle = regionAxis("angle", "touchdown angle");
  const other = r.kind === "stable-region" ? regionAxis("k", "stiffness") : regionAxis("s", "s");
  const problem = s.error || angle.error || other.error ||
    (r.kind === "stable-region" && !/^\d+$/.test(String(r.survival).trim()) && `strides counted: "${r.survival}" is not a whole number`);
  $("region-status").classList.toggle("error", Boolean(problem));
  if (problem) return regionDone(problem);
  const v = s.values;
  const body = {
    setup: setupBody(v),
    method: r.method,
    touchdown_angle: angle.axis,
  };
  if (r.kind === "stable-region") {
    body.stiffness = other.axis;
    body.survival_limit = Number(r.survival);
  } else {
    body.state = other.axis;
  }
  $("region-status").textContent = "computing…";
  const started = performance.now();
  try {
    const answer = await post(`/api/${r.kind}`, body);
    region = { kind: r.kind, answer, setup: body.setup, selected: null, ms: performance.now() - started };
    r.shown = true;
    writeHash();
    drawRegion();
    drawRegionMarker();
    $("region-status").classList.remove("error");
    const a = answer;
    const count = a.cells.length * a.touchdown_angle.length;
    const summary = r.kind === "stable-region"
      ? `${a.stable_cells} of ${count} cells hold a self-stable gait`
      : `${a.viable_states.filter((x) => x).length} of ${a.state.length} apex heights are viable`;
    regionDone(`${a.method} map at E = ${a.energy.toPrecision(6)} J: ${summary} (${region.ms.toFixed(0)} ms)`);
  } catch (e) {
    $("region-status").classList.add("error");
    regionDone(e.message);
  }
}

// The rows (y values) of the picture, their label and the cell's colour.
function regionLayout() {
  const a = region.answer;
  if (region.kind === "stable-region") {
    return {
      rows: a.stiffness, yLabel: "stiffness k (N/m)",
      color: (c) => c.stable ? REGION_COLORS.stable
        : c.survived_strides === 0 ? "#ffffff"
        : shade(REGION_COLORS.survives, 0.15 + 0.75 * c.survived_strides / a.survival_limit),
    };
  }
  return {
    rows: a.state, yLabel: "s = m g y_a / E",
    color: (c) => c.viable ? REGION_COLORS.viable : c.failure ? REGION_COLORS.fails : REGION_COLORS.leaves,
  };
}

// `hex` mixed with white: `amount` 0 is white, 1 the colour itself.
function shade(hex, amount) {
  const n = parseInt(hex.slice(1), 16);
  const mix = (c) => Math.round(255 - (255 - c) * amount);
  return `rgb(${mix(n >> 16)}, ${mix((n >> 8) & 255)}, ${mix(n & 255)})`;
}

// Pixel of a grid value along an axis whose `values` are evenly spaced cell centres.
function axisPx(values, value, start, length) {
  const n = values.length;
  const cell = length / n;
  if (n === 1) return start + length / 2;
  return start + ((value - values[0]) / (values[n - 1] - values[0]) * (n - 1) + 0.5) * cell;
}

function regionContext(canvas) {
  const ratio = window.devicePixelRatio || 1;
  if (canvas.width !== 800 * ratio) {
    canvas.width = 800 * ratio;
    canvas.height = 380 * ratio;
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  ctx.clearRect(0, 0, 800, 380);
  return ctx;
}

function drawRegion() {
  const canvas = $("region");
  const ctx = regionContext(canvas);
  const a = region.answer;
  const { rows, yLabel, color } = regionLayout();
  const cols = a.touchdown_angle;
  const box = REGION_BOX;
  const cw = box.w / cols.length;
  const ch = box.h / rows.length;
  a.cells.forEach((row, i) => row.forEach((c, j) => {
    ctx.fillStyle = color(c);
    // Cells overlap by a pixel fraction so that no seams show between them.
    ctx.fillRect(box.x + j * cw, box.y + box.h - (i + 1) * ch, cw + 0.5, ch + 0.5);
  }));
  ctx.strokeStyle = "#999";
  ctx.strokeRect(box.x, box.y, box.w, box.h);
  ctx.fillStyle = "#444";
  ctx.strokeStyle = "#888";
  ctx.font = "11px system-ui, sans-serif";
  ctx.textAlign = "center";
  for (const t of ticks(cols[0], cols[cols.length - 1], 8)) {
    const x = axisPx(cols, t, box.x, box.w);
    ctx.beginPath(); ctx.moveTo(x, box.y + box.h); ctx.lineTo(x, box.y + box.h + 4); ctx.stroke();
    ctx.fillText(String(+t.toPrecision(6)), x, box.y + box.h + 16);
  }
  ctx.fillText("touchdown angle θ_td (rad from the vertical; α0 = 90° − θ_td)", box.x + box.w / 2, box.y + box.h + 34);
  ctx.textAlign = "right";
  for (const t of ticks(rows[0], rows[rows.length - 1], 6)) {
    const y = box.y + box.h - axisPx(rows, t, 0, box.h);
    ctx.beginPath(); ctx.moveTo(box.x - 4, y); ctx.lineTo(box.x, y); ctx.stroke();
    ctx.fillText(String(+t.toPrecision(6)), box.x - 6, y + 4);
  }
  ctx.save();
  ctx.translate(12, box.y + box.h / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textAlign = "center";
  ctx.fillText(yLabel, 0, 0);
  ctx.restore();
  canvas.dataset.kind = region.kind;
  const legend = $("region-legend");
  legend.replaceChildren();
  const entries = region.kind === "stable-region"
    ? [[REGION_COLORS.stable, "self-stable gait"],
      [REGION_COLORS.survives, `survives all ${a.survival_limit} strides`],
      [shade(REGION_COLORS.survives, 0.3), "survives fewer"], ["#ffffff", "fails at the first stride"]]
    : [[REGION_COLORS.viable, "viable"], [REGION_COLORS.leaves, "next apex outside the kernel"],
      [REGION_COLORS.fails, "fails"]];
  for (const [c, text] of entries) {
    const span = document.createElement("span");
    const i = document.createElement("i");
    i.className = "swatch";
    i.style.background = c;
    i.style.height = "10px";
    i.style.border = "1px solid #bbb";
    span.append(i, text);
    legend.appendChild(span);
  }
}

// The page's current condition (a cross) and the clicked cell (a frame) on the picture.
function drawRegionMarker() {
  const ctx = regionContext($("region-marker"));
  if (!region) return;
  const a = region.answer;
  const { rows } = regionLayout();
  const cols = a.touchdown_angle;
  const box = REGION_BOX;
  const cw = box.w / cols.length;
  const ch = box.h / rows.length;
  if (region.selected) {
    const { i, j } = region.selected;
    ctx.strokeStyle = "#000";
    ctx.lineWidth = 2;
    ctx.strokeRect(box.x + j * cw, box.y + box.h - (i + 1) * ch, cw, ch);
  }
  const s = setup();
  if (!lastStride || s.error) return;
  const v = s.values;
  const energy = v.mass * v.gravity * v.apex_height + 0.5 * v.mass * v.apex_speed * v.apex_speed;
  const y = region.kind === "stable-region" ? v.stiffness
    : v.gravity * v.apex_height / (v.gravity * v.apex_height + 0.5 * v.apex_speed * v.apex_speed);
  const px = axisPx(cols, lastStride.touchdown_angle, box.x, box.w);
  const py = box.y + box.h - axisPx(rows, y, 0, box.h);
  if (px >= box.x && px <= box.x + box.w && py >= box.y && py <= box.y + box.h) {
    ctx.strokeStyle = "#d00";
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.moveTo(px - 7, py); ctx.lineTo(px + 7, py); ctx.moveTo(px, py - 7); ctx.lineTo(px, py + 7);
    ctx.stroke();
  }
  // The picture holds for its energy and body; the stable region for any stiffness too.
  const now = setupBody(v);
  const stale = Math.abs(energy - a.energy) > 1e-9 * a.energy ||
    (region.kind === "viability" && now.stiffness !== region.setup.stiffness) ||
    ["mass", "leg_length", "gravity", "damping_ratio", "energy_input", "liftoff"]
      .some((f) => now[f] !== region.setup[f]);
  $("region-stale").hidden = !stale;
  $("region-stale").textContent = stale
    ? `The condition above has changed since (E = ${energy.toPrecision(6)} J now): compute again for its picture.` : "";
}

// The cell under a mouse event, if any.
function regionCellAt(e) {
  if (!region) return null;
  const canvas = $("region");
  const rect = canvas.getBoundingClientRect();
  const x = (e.clientX - rect.left) * 800 / rect.width;
  const y = (e.clientY - rect.top) * 380 / rect.height;
  const a = region.answer;
  const box = REGION_BOX;
  const j = Math.floor((x - box.x) / (box.w / a.touchdown_angle.length));
  const i = Math.floor((box.y + box.h - y) / (box.h / a.cells.length));
  if (i < 0 || j < 0 || i >= a.cells.length || j >= a.touchdown_angle.length) return null;
  return { i, j };
}

function describeRegionCell(i, j) {
  const a = region.answer;
  const c = a.cells[i][j];
  const angle = `θ_td = ${a.touchdown_angle[j].toFixed(4)} rad`;
  if (region.kind === "stable-region") {
    const gait = c.stable
      ? `self-stable gait at apex ${c.stable.apex_height.toFixed(4)} m, ${c.stable.apex_speed.toFixed(4)} m/s, λ = ${c.stable.multiplier.toFixed(3)}`
      : `${c.gaits} periodic gait${c.gaits === 1 ? "" : "s"}, none self-stable`;
    return `k = ${+a.stiffness[i].toPrecision(6)} N/m, ${angle} (α0 = ${a.angle_of_attack_deg[j].toFixed(2)}°): ${gait}; ` +
      `survives ${c.survived_strides} of ${a.survival_limit} strides`;
  }
  // A failure is "backwards", "toe_in_ground" or {"outcome": why}.
  const why = (f) => (typeof f === "string" ? f : Object.values(f)[0]).replaceAll("_", " ");
  const fate = c.viable ? "viable" : c.failure ? `fails (${why(c.failure)})` : "next apex outside the kernel";
  return `s = ${a.state[i].toFixed(4)} (apex ${a.apex_height[i].toFixed(4)} m, ${a.apex_speed[i].toFixed(4)} m/s), ${angle}: ${fate}`;
}

// Loads the condition of cell (i, j) into the stride view (the angle from the vertical).
function loadRegionCell(i, j) {
  const a = region.answer;
  if (region.kind === "stable-region") {
    setField("stiffness", a.stiffness[i]);
    const gait = a.cells[i][j].stable;
    if (state.region.gait && gait) {
      setField("apex_height", gait.apex_height);
      setField("apex_speed", gait.apex_speed);
    }
  } else {
    setField("apex_height", a.apex_height[i]);
    setField("apex_speed", a.apex_speed[i]);
  }
  setField("touchdown_angle", a.touchdown_angle[j]);
  state.angle_from = "vertical";
  $("angle_from").value = "vertical";
  region.selected = { i, j };
  drawRegionMarker();
  changed();
}

// For the browser test: the last answer, and the centre of cell (i, j) in CSS pixels from the
// picture's top left corner.
window.explorerRegion = {
  answer: () => region && region.answer,
  cellCenter(i, j) {
    const rect = $("region").getBoundingClientRect();
    const a = region.answer;
    const box = REGION_BOX;
    const x = box.x + (j + 0.5) * box.w / a.touchdown_angle.length;
    const y = box.y + box.h - (i + 0.5) * box.h / a.cells.length;
    return [x * rect.width / 800, y * rect.height / 380];
  },
};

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

// The explorer in headless Chromium: load the page, move a slider, check the drawn next apex
// and the table against `slipmap map` for the same condition, check an invalid value shows the
// library's message, compute the stable region and the viability grid and click a cell into the
// stride view, save the README's screenshot. Run by scripts/e2e.sh.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { spawn, execFileSync } from "node:child_process";
import { mkdirSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const root = join(dirname(fileURLToPath(import.meta.url)), "..");
const binary = process.env.SLIPMAP_BIN || join(root, "target", "release", "slipmap");
const chromiumPath = process.env.CHROMIUM || "/usr/bin/chromium";
const outDir = join(root, "target", "e2e");

let server;
let url;
let browser;

before(async () => {
  server = spawn(binary, ["serve", "--port", "0"], { stdio: ["ignore", "pipe", "inherit"] });
  url = await new Promise((resolve, reject) => {
    let seen = "";
    server.stdout.on("data", (chunk) => {
      seen += chunk;
      const m = seen.match(/http:\/\/[^\s]+/);
      if (m) resolve(m[0]);
    });
    server.on("exit", (code) => reject(new Error(`slipmap serve exited with ${code}: ${seen}`)));
  });
  browser = await chromium.launch({
    executablePath: chromiumPath,
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
  mkdirSync(outDir, { recursive: true });
});

after(async () => {
  if (browser) await browser.close();
  if (server) server.kill();
});

/// `slipmap map` for one row and one method: the output row as an object of strings.
function slipmapMap(method, row) {
  const header = Object.keys(row).join(",");
  const values = Object.values(row).join(",");
  const csv = execFileSync(binary, ["map", "--method", method, "--input", "-", "--output", "-", "--quiet"], {
    input: `${header}\n${values}\n`,
  }).toString();
  const [head, line] = csv.trim().split("\n");
  const names = head.split(",");
  // The message column is last and may hold commas; it is quoted by the CSV writer then.
  const cells = line.match(/("([^"]|"")*"|[^,]*)(,|$)/g).map((c) => c.replace(/,$/, ""));
  return Object.fromEntries(names.map((n, i) => [n, cells[i].replace(/^"|"$/g, "").replace(/""/g, '"')]));
}

const percentageError = (t, a) => (100 * Math.hypot(t[0] - a[0], t[1] - a[1])) / Math.hypot(t[0], t[1]);

async function renders(page) {
  return Number(await page.evaluate(() => document.body.dataset.renders || "0"));
}

async function waitForRender(page, count) {
  await page.waitForFunction((n) => Number(document.body.dataset.renders || "0") > n, count);
}

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

/// Moves a slider `steps` steps with the keyboard, one redraw per step, and reports the page's
/// slider-move-to-redraw times of those moves.
async function moveSlider(page, id, steps) {
  await page.focus(`#${id}-slider`);
  for (let i = 0; i < steps; i++) {
    const before = await renders(page);
    await page.keyboard.press("ArrowRight");
    await waitForRender(page, before);
  }
  const timing = await page.evaluate((n) => ({
    redrawn: window.explorerTiming.samples.slice(-n),
    answered: window.explorerTiming.answered.slice(-n),
  }), steps);
  return {
    moves: timing.redrawn.length,
    debounce_ms: 30,
    redrawn_ms: timing.redrawn,
    answered_ms: timing.answered,
    median_redrawn_ms: median(timing.redrawn),
    max_redrawn_ms: Math.max(...timing.redrawn),
    median_answered_ms: median(timing.answered),
  };
}

/// Checks the table's next apex of `keys` against `slipmap map` for `row`; returns the exact one.
async function assertTableIsSlipmapMap(page, row, keys) {
  const truth = slipmapMap("exact", row);
  for (const key of keys) {
    const expected = key === "exact" ? truth : slipmapMap(key, row);
    const cells = await page.$$eval(`#results tr[data-key="${key}"] td[data-field]`, (tds) =>
      Object.fromEntries(tds.map((td) => [td.dataset.field, { text: td.textContent, value: td.dataset.value }])));
    assert.equal(cells.outcome.value, expected.outcome, key);
    for (const field of ["next_apex_x", "next_apex_height", "next_apex_speed"]) {
      assert.equal(Number(cells[field].value), Number(expected[field]), `${key} ${field}`);
      assert.equal(cells[field].text, Number(expected[field]).toPrecision(7), `${key} ${field} text`);
    }
    const drawn = await page.$eval(`circle.next-apex[data-key="${key}"]`, (c) => [c.dataset.x, c.dataset.height]);
    assert.deepEqual(drawn.map(Number), [Number(expected.next_apex_x), Number(expected.next_apex_height)], `${key} drawn apex`);
    if (key !== "exact") {
      const peAp = percentageError(
        [Number(truth.next_apex_x), Number(truth.next_apex_height)],
        [Number(expected.next_apex_x), Number(expected.next_apex_height)]);
      const peLov = percentageError(
        [Number(truth.liftoff_vx), Number(truth.liftoff_vy)],
        [Number(expected.liftoff_vx), Number(expected.liftoff_vy)]);
      assert.ok(Math.abs(Number(cells.pe_ap.value) - peAp) <= 1e-9 * peAp, `${key} PE_ap ${cells.pe_ap.value} vs ${peAp}`);
      assert.ok(Math.abs(Number(cells.pe_lov.value) - peLov) <= 1e-9 * peLov, `${key} PE_lov ${cells.pe_lov.value} vs ${peLov}`);
    }
  }
  return truth;
}

test("a slider move redraws the stride and the table with the library's values", async () => {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  const condition = {
    apex_height: "1.2", apex_speed: "4", touchdown_angle: "0.27", stiffness: "500",
    mass: "1", leg_length: "1", gravity: "9.81",
  };
  const hash = new URLSearchParams({ ...condition, angle_from: "vertical", methods: "geyer,gravity-averaged", strides: "8" });
  await page.goto(`${url}#${hash}`);
  await waitForRender(page, 0);

  const report = await moveSlider(page, "stiffness", 10);
  assert.equal(await page.inputValue("#stiffness"), "510");
  assert.match(page.url(), /stiffness=510/);
  writeFileSync(join(outDir, "timing.json"), JSON.stringify(report, null, 2));
  console.log(
    `slider move to redrawn stride over ${report.moves} moves (30 ms debounce included): ` +
    `median ${report.median_redrawn_ms.toFixed(1)} ms, max ${report.max_redrawn_ms.toFixed(1)} ms; ` +
    `answers in by a median ${report.median_answered_ms.toFixed(1)} ms`);

  const row = { ...condition, stiffness: "510" };
  await assertTableIsSlipmapMap(page, row, ["exact", "geyer", "gravity-averaged"]);
  assert.equal(await page.locator("#run-summary li").count(), 3);
  assert.ok(await page.locator("#inset circle").count() >= 3, "zoom inset with the next apexes");
  await page.screenshot({ path: join(outDir, "explorer-stride.png"), fullPage: true });
  assert.deepEqual(errors, []);
  await page.close();
});

test("an invalid value shows the library's message and a valid one clears it", async () => {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  await page.goto(`${url}#angle_from=vertical&touchdown_angle=0.25`);
  await waitForRender(page, 0);
  const before = await renders(page);
  await page.fill("#mass", "-2");
  await waitForRender(page, before);
  const expected = slipmapMap("exact", {
    apex_height: "1.2", apex_speed: "4", touchdown_angle: "0.25", stiffness: "500", mass: "-2",
  });
  assert.equal(expected.outcome, "invalid_input");
  const shown = await page.textContent("#error");
  assert.ok(await page.isVisible("#error"));
  assert.ok(shown.includes(expected.message), `page: ${shown}; slipmap map: ${expected.message}`);
  await page.screenshot({ path: join(outDir, "explorer-invalid.png") });
  const again = await renders(page);
  await page.fill("#mass", "1");
  await waitForRender(page, again);
  assert.equal(await page.isVisible("#error"), false);
  await page.close();
});

test("the address holds the state: a copied URL shows the same stride", async () => {
  const page = await browser.newPage();
  await page.goto(`${url}#apex_speed=5&touchdown_angle=-0.1&angle_from=neutral&methods=schwind`);
  await waitForRender(page, 0);
  assert.equal(await page.inputValue("#apex_speed"), "5");
  assert.equal(await page.inputValue("#angle_from"), "neutral");
  const keys = await page.$$eval("#results tr", (rows) => rows.map((r) => r.dataset.key).filter(Boolean));
  assert.deepEqual(keys, ["exact", "schwind"]);
  const copied = page.url();
  const other = await browser.newPage();
  await other.goto(copied);
  await waitForRender(other, 0);
  const angle = (p) => p.$eval("#angles", (e) => e.dataset.touchdownAngle);
  assert.equal(await angle(other), await angle(page));
  await other.close();
  await page.close();
});

async function regionRenders(page) {
  return Number(await page.evaluate(() => document.body.dataset.regionRenders || "0"));
}

/// Presses "compute" and waits for the picture; returns the server's answer.
async function computeRegion(page) {
  const before = await regionRenders(page);
  await page.click("#region-compute");
  await page.waitForFunction((n) => Number(document.body.dataset.regionRenders || "0") > n, before, { timeout: 60_000 });
  assert.equal(await page.$eval("#region-status", (e) => e.classList.contains("error")), false,
    await page.textContent("#region-status"));
  return page.evaluate(() => window.explorerRegion.answer());
}

/// Where cell (i, j) of the picture is, for a mouse event on it.
async function cellPosition(page, i, j) {
  const [x, y] = await page.evaluate(([i, j]) => window.explorerRegion.cellCenter(i, j), [i, j]);
  return { position: { x, y } };
}

/// Clicks cell (i, j) of the picture with the mouse and waits for the stride view to redraw.
async function clickCell(page, i, j) {
  const before = await renders(page);
  await page.locator("#region").click(await cellPosition(page, i, j));
  await waitForRender(page, before);
}

const FIELD_IDS = ["apex_height", "apex_speed", "touchdown_angle", "stiffness", "mass", "leg_length", "gravity"];

/// The condition in the page's number fields, as `slipmap map` reads it.
async function fields(page) {
  const out = {};
  for (const id of FIELD_IDS) out[id] = await page.inputValue(`#${id}`);
  return out;
}

test("a click on the stable region loads its stiffness and angle into the stride view", async () => {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  // The relative angle is the page's default: a click switches it to the vertical.
  await page.goto(`${url}#methods=geyer,gravity-averaged`);
  await waitForRender(page, 0);
  assert.equal(await page.inputValue("#angle_from"), "neutral");
  const answer = await computeRegion(page);
  assert.equal(answer.cells.length, 19);
  assert.equal(answer.touchdown_angle.length, 41);
  assert.ok(answer.stable_cells > 0, "the default picture holds a stable region");
  assert.match(page.url(), /region=stable-region/);
  // A stable cell from whose apex the runner survives every counted stride, in the upper half.
  const full = (c) => c.stable && c.survived_strides === answer.survival_limit;
  const i = answer.cells.findIndex((row, r) => r >= 9 && row.some(full));
  assert.ok(i >= 0, "a stable cell that survives every stride");
  const j = answer.cells[i].findIndex(full);
  await clickCell(page, i, j);
  assert.equal(await page.inputValue("#stiffness"), String(answer.stiffness[i]));
  assert.equal(await page.inputValue("#touchdown_angle"), String(answer.touchdown_angle[j]));
  assert.equal(await page.inputValue("#angle_from"), "vertical");
  const params = new URLSearchParams(new URL(page.url()).hash.slice(1));
  assert.equal(params.get("stiffness"), String(answer.stiffness[i]));
  assert.equal(params.get("touchdown_angle"), String(answer.touchdown_angle[j]));
  assert.equal(params.get("angle_from"), "vertical");
  assert.equal(await page.$eval("#angles", (e) => e.dataset.touchdownAngle), String(answer.touchdown_angle[j]));
  const loaded = await fields(page);
  assert.equal(loaded.apex_height, "1.2", "the apex is kept");
  await assertTableIsSlipmapMap(page, loaded, ["exact", "geyer", "gravity-averaged"]);
  // It survives the survival limit (24) from this apex, so the 10-stride run reaches every apex.
  const summary = await page.textContent('#run-summary li[data-key="exact"]');
  assert.match(summary, /^exact: 10 of 10 strides/, summary);

  // With the gait's apex loaded too, the stride is the periodic gait: its next apex height is
  // the apex height (a fixed point of the reduced map, to its root tolerance).
  await page.check("#region-gait");
  await clickCell(page, i, j);
  const gait = answer.cells[i][j].stable;
  assert.equal(await page.inputValue("#apex_height"), String(gait.apex_height));
  assert.equal(await page.inputValue("#apex_speed"), String(gait.apex_speed));
  const next = await page.$eval('#results tr[data-key="exact"] td[data-field="next_apex_height"]', (td) => Number(td.dataset.value));
  assert.ok(Math.abs(next - gait.apex_height) < 1e-9, `next apex ${next} vs gait ${gait.apex_height}`);
  await assertTableIsSlipmapMap(page, await fields(page), ["exact"]);

  // Slider moves with the picture shown: the marker is redrawn too.
  const report = await moveSlider(page, "stiffness", 10);
  writeFileSync(join(outDir, "timing-region.json"), JSON.stringify(report, null, 2));
  console.log(
    `with the stable region shown: slider move to redrawn stride over ${report.moves} moves: ` +
    `median ${report.median_redrawn_ms.toFixed(1)} ms, max ${report.max_redrawn_ms.toFixed(1)} ms`);
  await clickCell(page, i, j);
  await page.locator("#region").hover(await cellPosition(page, i, j));
  await page.screenshot({ path: join(root, "docs", "figures", "explorer.png"), fullPage: true });
  assert.deepEqual(errors, []);
  await page.close();
});

test("a click on the viability grid loads its apex and angle; a viable one reaches its next apex", async () => {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(`${url}#region=viability&region_s=0.2,0.99,30&region_angle=-0.2,0.8,40&methods=schwind`);
  await waitForRender(page, 0);
  await page.waitForFunction(() => window.explorerRegion.answer() !== null, null, { timeout: 60_000 });
  const answer = await page.evaluate(() => window.explorerRegion.answer());
  assert.equal(await page.inputValue("#region-kind"), "viability");
  assert.equal(answer.state.length, 30);
  const viable = [];
  answer.cells.forEach((row, i) => row.forEach((c, j) => c.viable && viable.push([i, j])));
  assert.ok(viable.length > 0, "some pairs are viable");
  const [i, j] = viable[Math.floor(viable.length / 2)];
  await clickCell(page, i, j);
  const loaded = await fields(page);
  assert.equal(loaded.apex_height, String(answer.apex_height[i]));
  assert.equal(loaded.apex_speed, String(answer.apex_speed[i]));
  assert.equal(loaded.touchdown_angle, String(answer.touchdown_angle[j]));
  assert.equal(await page.inputValue("#angle_from"), "vertical");
  const truth = await assertTableIsSlipmapMap(page, loaded, ["exact", "schwind"]);
  assert.equal(truth.outcome, "ok");
  assert.ok(Number(truth.next_apex_speed) > 0, "a viable step runs forwards");
  // A failing pair shows its failure in the stride view too.
  const failing = answer.cells.flatMap((row, r) => row.map((c, col) => [r, col, c])).find(([, , c]) => c.failure && c.failure.outcome);
  if (failing) {
    await clickCell(page, failing[0], failing[1]);
    const outcome = await page.$eval('#results tr[data-key="exact"] td[data-field="outcome"]', (td) => td.dataset.value);
    assert.equal(outcome, failing[2].failure.outcome);
  }
  await page.screenshot({ path: join(outDir, "explorer-viability.png"), fullPage: true });
  assert.deepEqual(errors, []);
  await page.close();
});

test("a grid beyond the server's limits shows the server's message", async () => {
  const page = await browser.newPage();
  await page.goto(`${url}#region_k=200,2000,60&region_angle=0,0.6,60`);
  await waitForRender(page, 0);
  const before = await regionRenders(page);
  await page.click("#region-compute");
  await page.waitForFunction((n) => Number(document.body.dataset.regionRenders || "0") > n, before);
  const shown = await page.textContent("#region-status");
  assert.ok(shown.includes("invalid grid = 60 × 60 cells: must hold at most 2500 cells"), shown);
  assert.ok(await page.$eval("#region-status", (e) => e.classList.contains("error")));
  await page.close();
});

test("damping and an energy input reach the exact map; the maps that do not model them say so", async () => {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(`${url}#angle_from=vertical&touchdown_angle=0.25&methods=geyer,schwind`);
  await waitForRender(page, 0);
  const exactApex = () => page.$$eval('#results tr[data-key="exact"] td[data-field^="next_apex"]',
    (tds) => Object.fromEntries(tds.map((td) => [td.dataset.field, Number(td.dataset.value)])));
  // Per unit mass (1 kg): E = g y + ẋ²/2 at an apex.
  const energy = (y, v) => 9.81 * y + v * v / 2;
  const start = energy(1.2, 4);
  const lossless = await exactApex();
  assert.ok(Math.abs(energy(lossless.next_apex_height, lossless.next_apex_speed) - start) < 1e-8);

  // An energy input of 0.5 J per stance and no damping: the next apex has 0.5 J more.
  let before = await renders(page);
  await page.fill("#energy_input", "0.5");
  await waitForRender(page, before);
  assert.match(page.url(), /energy_input=0.5/);
  const pushed = await exactApex();
  const gained = energy(pushed.next_apex_height, pushed.next_apex_speed) - start;
  assert.ok(Math.abs(gained - 0.5) < 1e-8, `energy gained ${gained} J`);
  for (const key of ["geyer", "schwind"]) {
    const outcome = await page.$eval(`#results tr[data-key="${key}"] td[data-field="outcome"]`,
      (td) => ({ value: td.dataset.value, text: td.textContent }));
    assert.equal(outcome.value, "refused", key);
    assert.match(outcome.text, /^invalid energy_input = 0\.5: method \S+ does not model an energy input/, outcome.text);
    const run = await page.textContent(`#run-summary li[data-key="${key}"]`);
    assert.ok(run.includes(outcome.text), run);
  }

  // Damping alone loses energy in the stance.
  before = await renders(page);
  await page.fill("#energy_input", "0");
  await waitForRender(page, before);
  before = await renders(page);
  await page.fill("#damping_ratio", "0.1");
  await waitForRender(page, before);
  const damped = await exactApex();
  const lost = start - energy(damped.next_apex_height, damped.next_apex_speed);
  assert.ok(lost > 0.01, `energy lost ${lost} J`);
  assert.match(await page.textContent('#results tr[data-key="geyer"] td[data-field="outcome"]'), /does not model leg damping/);
  assert.equal(await page.isVisible("#error"), false);
  await page.screenshot({ path: join(outDir, "explorer-damping.png"), fullPage: true });
  assert.deepEqual(errors, []);
  await page.close();
});

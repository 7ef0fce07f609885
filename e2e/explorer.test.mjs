// The explorer in headless Chromium: load the page, move a slider, check the drawn next apex
// and the table against `slipmap map` for the same condition, check an invalid value shows the
// library's message, save the README's screenshot. Run by scripts/e2e.sh.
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

  // Move the stiffness slider ten steps with the keyboard, one redraw per step.
  await page.focus("#stiffness-slider");
  for (let i = 0; i < 10; i++) {
    const before = await renders(page);
    await page.keyboard.press("ArrowRight");
    await waitForRender(page, before);
  }
  assert.equal(await page.inputValue("#stiffness"), "510");
  assert.match(page.url(), /stiffness=510/);
  const timing = await page.evaluate(() => ({
    redrawn: window.explorerTiming.samples.slice(-10),
    answered: window.explorerTiming.answered.slice(-10),
  }));
  const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  const report = {
    moves: timing.redrawn.length,
    debounce_ms: 30,
    redrawn_ms: timing.redrawn,
    answered_ms: timing.answered,
    median_redrawn_ms: median(timing.redrawn),
    max_redrawn_ms: Math.max(...timing.redrawn),
    median_answered_ms: median(timing.answered),
  };
  writeFileSync(join(outDir, "timing.json"), JSON.stringify(report, null, 2));
  console.log(
    `slider move to redrawn stride over ${report.moves} moves (30 ms debounce included): ` +
    `median ${report.median_redrawn_ms.toFixed(1)} ms, max ${report.max_redrawn_ms.toFixed(1)} ms; ` +
    `answers in by a median ${report.median_answered_ms.toFixed(1)} ms`);

  const row = { ...condition, stiffness: "510" };
  const truth = slipmapMap("exact", row);
  for (const key of ["exact", "geyer", "gravity-averaged"]) {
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
  assert.equal(await page.locator("#run-summary li").count(), 3);
  assert.ok(await page.locator("#inset circle").count() >= 3, "zoom inset with the next apexes");
  await page.screenshot({ path: join(root, "docs", "figures", "explorer.png"), fullPage: true });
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

// The browser test of view.html (proofs/view.md §5): Debian's chromium opens the pages that
// `sordalen simulate` and `sordalen demo` write, from file:// with the network off, and checks what
// is drawn against the CSV the same run wrote. Run from the repository's root after building the
// binary (`cargo build -p sordalen-cli`, or any `cargo test`) and `npm ci --prefix cli/view/test`:
//
//     node --test cli/view/test/
//
// $SORDALEN names the binary (default target/debug/sordalen).
import { execFileSync } from "node:child_process";
import { mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { after, before, describe, test } from "node:test";
import assert from "node:assert/strict";
import { fileURLToPath } from "node:url";
import { launch, open } from "./browser.mjs";

const root = resolve(dirname(fileURLToPath(import.meta.url)), "../../..");
const bin = process.env.SORDALEN || join(root, "target/debug/sordalen");
const scratch = mkdtempSync(join(tmpdir(), "sordalen-view-test-"));

/** One pixel: the tolerance of the drawn pose (proofs/view.md §5). */
const PIXEL = 1;
/** The size bound of a 10-minute run at 1 kHz (proofs/view.md §3). */
const LONG_RUN_MAX_BYTES = 5 * 1024 * 1024;
/** The load-time bound of that page, from navigation to the script's first frame (proofs/view.md §5). */
const LONG_RUN_MAX_LOAD_MS = 10_000;

function sordalen(...args) {
  return execFileSync(bin, args, { stdio: ["ignore", "pipe", "inherit"] }).toString();
}

/** A CSV file as rows of {column: text}. */
function readCsv(file) {
  const [head, ...lines] = readFileSync(file, "utf8").trimEnd().split("\n");
  const names = head.split(",");
  return lines.map((l) => Object.fromEntries(l.split(",").map((v, i) => [names[i], v])));
}

function wrap(a) {
  const w = a - 2 * Math.PI * Math.floor((a + Math.PI) / (2 * Math.PI));
  return w === -Math.PI ? Math.PI : w;
}

/** The drawn pose of every cart: its pixel (X, Y), its heading θ [rad], and the plane's scale. */
async function drawn(page) {
  return page.evaluate(() => {
    const svg = document.getElementById("plane");
    const carts = [...document.querySelectorAll("#carts g.cart")].map((g) => {
      const m = /translate\(([^ ]+) ([^)]+)\) rotate\(([^)]+)\)/.exec(g.getAttribute("transform"));
      return {
        run: Number(g.dataset.run),
        X: Number(m[1]),
        Y: Number(m[2]),
        theta: (-Number(m[3]) * Math.PI) / 180,
        length: Number(g.dataset.length),
      };
    });
    return {
      s: Number(svg.dataset.scale),
      ox: Number(svg.dataset.ox),
      oy: Number(svg.dataset.oy),
      carts,
      phase: document.getElementById("ro-phase").textContent,
      index: document.getElementById("ro-index").textContent,
      t: window.sordalenView.state.t,
    };
  });
}

/** The last row with t <= time: the run's sample at that time (rows in increasing t). */
function rowAt(rows, time) {
  let lo = 0;
  let hi = rows.length - 1;
  if (Number(rows[hi].t) <= time) return rows[hi];
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (Number(rows[mid].t) <= time) lo = mid;
    else hi = mid;
  }
  return rows[lo];
}

/** Moves the time scrubber to t as a user does: sets its value and fires `input`. */
async function scrub(page, t) {
  await page.evaluate((t) => {
    const s = document.getElementById("scrubber");
    s.value = String(t);
    s.dispatchEvent(new Event("input", { bubbles: true }));
  }, t);
}

/** The worst pixel error of any assertAt, position or nose, printed at the end. */
let worst = 0;

/** Asserts that cart `d` is drawn at the CSV sample `row` within one pixel, heading included. */
function assertAt(d, cart, row, what) {
  const X = d.ox + d.s * Number(row.x);
  const Y = d.oy - d.s * Number(row.y);
  const err = Math.hypot(cart.X - X, cart.Y - Y);
  assert.ok(err <= PIXEL, `${what}: cart drawn ${err.toFixed(3)} px from the CSV's sample`);
  // The heading's error moves the nose, half a body length from the axle, by this many pixels.
  const nose = (Math.abs(wrap(cart.theta - Number(row.theta))) * cart.length) / 2;
  worst = Math.max(worst, err, nose);
  assert.ok(nose <= PIXEL, `${what}: heading off by ${nose.toFixed(3)} px at the nose`);
}

let browser;
before(async () => {
  browser = await launch();
});
after(async () => {
  console.log(`# worst drawn error: ${worst.toFixed(4)} px (bound ${PIXEL} px)`);
  await browser.close();
  rmSync(scratch, { recursive: true, force: true });
  assert.deepEqual(browser.blocked, [], "the pages requested something other than a file");
});

describe("simulate scenarios/corridor.toml", () => {
  const out = join(scratch, "corridor");
  let page;
  let errors;
  let rows;
  let switches;
  before(async () => {
    sordalen("simulate", join(root, "scenarios/corridor.toml"), "--out", out);
    rows = readCsv(join(out, "trajectory.csv"));
    switches = readCsv(join(out, "switches.csv"));
    ({ page, errors } = await open(browser.context, join(out, "view.html")));
  });
  after(() => page.close());

  test("opens offline with no console error and no request", () => {
    assert.deepEqual(errors, []);
    assert.deepEqual(browser.blocked, []);
  });

  test("the cart at a scrubbed time is trajectory.csv's sample there, within one pixel", async () => {
    // Times between the page's kept samples, at kept samples and at every switch.
    const picks = [1, 2345, 7777, 12001, 20000, 25003, rows.length - 1]
      .map((i) => rows[Math.min(i, rows.length - 1)])
      .concat(switches.map((s) => rows.find((r) => r.t === s.t)));
    for (const pick of picks) {
      // The scrubber holds its value to about 15 digits: the page's time is read back, and the
      // CSV's sample at that time is the last row at or before it.
      await scrub(page, Number(pick.t));
      const d = await drawn(page);
      assert.ok(Math.abs(d.t - Number(pick.t)) < 1e-9, `scrubbed to ${pick.t}, the page is at ${d.t}`);
      const row = rowAt(rows, d.t);
      assertAt(d, d.carts[0], row, `t = ${d.t}`);
      assert.equal(d.phase, row.phase, `the readout's phase at t = ${d.t}`);
      assert.equal(d.index, row.index, `the readout's index at t = ${d.t}`);
    }
  });

  test("play advances the time; space pauses; the arrow keys step and change the speed", async () => {
    await scrub(page, 3);
    await page.click("#play");
    await page.waitForTimeout(600);
    const playing = await drawn(page);
    assert.ok(playing.t > 3.2, `after 0.6 s of play at 1x the time is ${playing.t}`);
    await page.keyboard.press(" ");
    const paused = (await drawn(page)).t;
    await page.waitForTimeout(300);
    assert.equal((await drawn(page)).t, paused, "space paused the play");
    await page.keyboard.press("ArrowRight");
    assert.ok((await drawn(page)).t > paused, "→ steps forward");
    await page.keyboard.press("ArrowLeft");
    await page.keyboard.press("ArrowLeft");
    assert.ok((await drawn(page)).t < paused, "← steps back");
    await page.keyboard.press("ArrowUp");
    assert.equal(await page.evaluate(() => window.sordalenView.state.speed), 2, "↑ doubles 1×");
    await page.keyboard.press("ArrowDown");
    assert.equal(await page.locator("#speed").inputValue(), "1", "↓ back to 1×");
    assert.deepEqual(errors, []);
    assert.deepEqual(browser.blocked, []);
  });

  test("the v(t) and ω(t) panels have a cursor at the current time and a line per switch", async () => {
    const lines = await page.evaluate(() => ({
      switches: document.querySelectorAll("#panel-v line.switch").length,
      cursor: document.getElementById("cursor-v").getAttribute("x1") !== null,
    }));
    assert.equal(lines.switches, switches.length);
    assert.ok(lines.cursor);
  });
});

describe("simulate scenarios/cusp.toml", () => {
  test("the path: a leg per pair of poses, an ε circle per waypoint, the stops, the cusp and the goal", async () => {
    const out = join(scratch, "cusp");
    sordalen("simulate", join(root, "scenarios/cusp.toml"), "--out", out);
    const { page, errors } = await open(browser.context, join(out, "view.html"));
    const marks = await page.evaluate(() => ({
      legs: document.querySelectorAll("#path polyline.leg").length,
      eps: document.querySelectorAll("#path circle.eps").length,
      stops: document.querySelectorAll("#marks rect.stop").length,
      cusps: document.querySelectorAll("#marks polygon.cusp").length,
      goals: document.querySelectorAll("#marks circle.goal").length,
      headings: document.querySelectorAll("#marks line.heading").length,
    }));
    // p1..p5: p1 is a stop (v = 0, the legs on either side driven forward), p3 the cusp (forward
    // into it, reversing out of it), p5 the goal; four legs, an ε circle at p1..p4.
    assert.deepEqual(marks, { legs: 4, eps: 4, stops: 1, cusps: 1, goals: 1, headings: 5 });
    assert.deepEqual(errors, []);
    assert.deepEqual(browser.blocked, []);
    await page.close();
  });

  test("zoom and pan keep one scale on both axes and the cart at its sample", async () => {
    const out = join(scratch, "cusp");
    const rows = readCsv(join(out, "trajectory.csv"));
    const { page, errors } = await open(browser.context, join(out, "view.html"));
    const row = rows[Math.floor(rows.length / 3)];
    await scrub(page, Number(row.t));
    const before = await drawn(page);
    await page.keyboard.press("+");
    const box = await page.locator("#plane").boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.wheel(0, -200);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 80, box.y + box.height / 2 - 40, { steps: 4 });
    await page.mouse.up();
    const d = await drawn(page);
    assert.ok(d.s > before.s * 1.2, `zoomed from ${before.s} to ${d.s} px/m`);
    assert.ok(Math.abs(d.ox - before.ox) > 1 || Math.abs(d.oy - before.oy) > 1, "panned");
    assertAt(d, d.carts[0], rowAt(rows, d.t), "after zoom and pan");
    await page.keyboard.press("0");
    assert.ok(Math.abs((await drawn(page)).s - before.s) < 1e-9 * before.s, "0 fits the scene again");
    assert.deepEqual(errors, []);
    assert.deepEqual(browser.blocked, []);
    await page.close();
  });
});

describe("a 10-minute run at 1 kHz", () => {
  const out = join(scratch, "long");
  test("its page is within the size bound and loads within the time bound", async () => {
    const scenario = join(scratch, "long.toml");
    const point = readFileSync(join(root, "scenarios/point.toml"), "utf8");
    writeFileSync(
      scenario,
      point.replace(/\[simulation\][^]*$/, '[simulation]\nduration = 600.0\nmode = "sampled"\nstep = 0.001\n'),
    );
    sordalen("simulate", scenario, "--out", out);
    assert.equal(readCsv(join(out, "trajectory.csv")).length, 600_001);
    const bytes = statSync(join(out, "view.html")).size;
    assert.ok(bytes <= LONG_RUN_MAX_BYTES, `view.html is ${bytes} bytes`);
    const { page, errors, loadMs } = await open(browser.context, join(out, "view.html"));
    console.log(`# 10-minute run at 1 kHz: view.html ${bytes} bytes, loaded in ${loadMs.toFixed(0)} ms`);
    assert.ok(loadMs <= LONG_RUN_MAX_LOAD_MS, `loaded in ${loadMs} ms`);
    assert.deepEqual(errors, []);
    assert.deepEqual(browser.blocked, []);
    await page.close();
  });
});

describe("simulate under noise", () => {
  test("the measured pose is drawn beside the true one", async () => {
    const out = join(scratch, "noise");
    const scenario = join(scratch, "noise.toml");
    const corridor = readFileSync(join(root, "scenarios/corridor.toml"), "utf8");
    writeFileSync(
      scenario,
      corridor.replace(
        /\[simulation\][^]*$/,
        '[simulation]\nduration = 40.0\nmode = "sampled"\nstep = 0.01\nnoise = { seed = 7, position = 0.02, heading = 0.05 }\n',
      ),
    );
    sordalen("simulate", scenario, "--out", out);
    const rows = readCsv(join(out, "trajectory.csv"));
    const { page, errors } = await open(browser.context, join(out, "view.html"));
    await scrub(page, Number(rows[900].t));
    const d = await drawn(page);
    assertAt(d, d.carts[0], rows[900], "under noise");
    const measured = await page.evaluate(() => ({
      transform: document.getElementById("measured").getAttribute("transform"),
      shown: !document.querySelector("#readout tr.noise").hidden,
    }));
    assert.ok(measured.shown, "the readout shows the measured pose");
    assert.notEqual(measured.transform, null);
    assert.deepEqual(errors, []);
    assert.deepEqual(browser.blocked, []);
    await page.close();
  });
});

describe("demo", () => {
  test("Fig. 4's 16 runs move together, each at fig4.csv's pose at the current time", async () => {
    const out = join(scratch, "demo");
    sordalen("demo", "--out", out);
    const rows = readCsv(join(out, "fig4.csv"));
    const { page, errors } = await open(browser.context, join(out, "view.html"));
    for (const t of [0.5, 2, 6]) {
      await scrub(page, t);
      const d = await drawn(page);
      assert.equal(d.carts.length, 16);
      for (const cart of d.carts) {
        // fig4.csv keeps the same samples as the page: its pose at d.t, linear between its rows.
        const run = rows.filter((r) => Number(r.run) === cart.run);
        const a = rowAt(run, d.t);
        const b = run[Math.min(run.indexOf(a) + 1, run.length - 1)];
        const f = b === a ? 0 : Math.min(1, (d.t - Number(a.t)) / (Number(b.t) - Number(a.t)));
        const lerp = (k) => Number(a[k]) + f * (Number(b[k]) - Number(a[k]));
        const theta = Number(a.theta) + f * wrap(Number(b.theta) - Number(a.theta));
        assertAt(d, cart, { x: lerp("x"), y: lerp("y"), theta }, `run ${cart.run} at t = ${d.t}`);
      }
    }
    assert.deepEqual(errors, []);
    assert.deepEqual(browser.blocked, []);
    await page.close();
  });
});

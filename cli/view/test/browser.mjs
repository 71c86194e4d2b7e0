// Debian's chromium, driven by playwright-core, with the network off: what the browser test and
// the screenshot script share (proofs/view.md §5).
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { pathToFileURL } from "node:url";
import { chromium } from "playwright-core";

export const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";

const ARGS = [
  "--headless",
  "--no-sandbox",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
];

/**
 * Launches chromium with a fresh user-data-dir. Returns { context, close }; every request of the
 * context that is not file:// is aborted and recorded in `blocked`.
 */
export async function launch({ width = 1280, height = 860 } = {}) {
  const profile = mkdtempSync(join(tmpdir(), "sordalen-view-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    args: ARGS,
    headless: true,
    offline: true,
    viewport: { width, height },
  });
  const blocked = [];
  await context.route("**/*", (route) => {
    const url = route.request().url();
    if (url.startsWith("file://")) return route.continue();
    blocked.push(url);
    return route.abort();
  });
  const close = async () => {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
  };
  return { context, blocked, close };
}

/**
 * Opens `file` (a path) in a new page; collects console errors and page errors in `errors`.
 * Resolves when the page's script has set body[data-ready].
 */
export async function open(context, file) {
  const page = await context.newPage();
  const errors = [];
  page.on("console", (m) => {
    if (m.type() === "error") errors.push(m.text());
  });
  page.on("pageerror", (e) => errors.push(String(e)));
  const started = performance.now();
  await page.goto(pathToFileURL(file).href, { waitUntil: "load" });
  await page.waitForSelector("body[data-ready=true]", { timeout: 30_000 });
  const loadMs = performance.now() - started;
  return { page, errors, loadMs };
}

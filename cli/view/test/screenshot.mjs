// Regenerates docs/view_corridor.png: the page of `sordalen simulate scenarios/corridor.toml`
// at t = 12 s. Run from the repository's root after `npm ci --prefix cli/view/test`:
//
//     node cli/view/test/screenshot.mjs
//
// It builds nothing itself: it runs target/debug/sordalen (build it with
// `cargo build -p sordalen-cli`), or the binary named by $SORDALEN.
import { execFileSync } from "node:child_process";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { launch, open } from "./browser.mjs";

const root = resolve(dirname(fileURLToPath(import.meta.url)), "../../..");
const bin = process.env.SORDALEN || join(root, "target/debug/sordalen");
const out = mkdtempSync(join(tmpdir(), "sordalen-shot-"));
execFileSync(bin, ["simulate", join(root, "scenarios/corridor.toml"), "--out", out], { stdio: ["ignore", "pipe", "inherit"] });
const { context, blocked, close } = await launch({ width: 1280, height: 820 });
const { page, errors } = await open(context, join(out, "view.html"));
await page.evaluate(() => window.sordalenView.seek(12));
const png = join(root, "docs/view_corridor.png");
await page.screenshot({ path: png });
await close();
rmSync(out, { recursive: true, force: true });
if (errors.length || blocked.length) {
  console.error("console errors:", errors, "blocked requests:", blocked);
  process.exit(1);
}
console.log(`wrote ${png}`);

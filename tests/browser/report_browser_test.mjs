// SPDX-License-Identifier: GPL-3.0-or-later
// Drives a report.html in Debian's Chromium, headless: the page loads without console errors,
// the 3D canvas draws a non-blank image, a layer toggle changes what is drawn, a pick on the scan
// in correction mode moves a landmark, and the downloaded override file is valid JSON in the
// format `exofit design --override` reads. Saves a screenshot as the test's artefact.
//   node report_browser_test.mjs REPORT.html SCREENSHOT.png
// Environment: EXOFIT_NODE_MODULES (the build's node_modules with playwright-core),
// EXOFIT_CHROMIUM (default /usr/bin/chromium).
import { createRequire } from "node:module";
import { existsSync, readFileSync } from "node:fs";
import { pathToFileURL } from "node:url";
import path from "node:path";

const [reportPath, screenshotPath] = process.argv.slice(2);
if (!reportPath || !screenshotPath) {
  console.error("usage: node report_browser_test.mjs REPORT.html SCREENSHOT.png");
  process.exit(2);
}
const chromiumPath = process.env.EXOFIT_CHROMIUM || "/usr/bin/chromium";
if (!existsSync(chromiumPath)) {
  console.error(`${chromiumPath} not found: install Debian's chromium (scripts/setup.sh does)`);
  process.exit(1);
}
const require = createRequire(path.resolve(process.env.EXOFIT_NODE_MODULES || ".", "noop.js"));
const { chromium } = require("playwright-core");

const failures = [];
function check(condition, message) {
  console.log(`${condition ? "ok  " : "FAIL"} ${message}`);
  if (!condition) failures.push(message);
}

const browser = await chromium.launch({
  executablePath: chromiumPath,
  headless: true,
  // WebGL without a GPU: SwiftShader. No sandbox when CI runs as root.
  args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--ignore-gpu-blocklist"],
});
let exitCode = 0;
try {
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 },
                                             acceptDownloads: true });
  const page = await context.newPage();
  const consoleErrors = [];
  page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(m.text()); });
  page.on("pageerror", (e) => consoleErrors.push(String(e)));
  // Any network request would mean the report is not self-contained.
  const requests = [];
  page.on("request", (r) => { if (!r.url().startsWith("file:") && !r.url().startsWith("data:") &&
                                   !r.url().startsWith("blob:")) requests.push(r.url()); });

  await page.goto(pathToFileURL(path.resolve(reportPath)).href, { waitUntil: "load" });
  await page.waitForFunction(() => window.exofitViewer && window.exofitViewer.frames() > 3,
                             null, { timeout: 60000 });

  // Fraction of canvas pixels that differ from the background colour.
  const inkShare = () => page.evaluate(() => {
    const gl = document.querySelector(".viewer-canvas canvas");
    const c = document.createElement("canvas");
    c.width = gl.width; c.height = gl.height;
    const ctx = c.getContext("2d");
    ctx.drawImage(gl, 0, 0);
    const px = ctx.getImageData(0, 0, c.width, c.height).data;
    let ink = 0;
    for (let i = 0; i < px.length; i += 4) {
      const d = Math.abs(px[i] - 0xf4) + Math.abs(px[i + 1] - 0xf6) + Math.abs(px[i + 2] - 0xf8);
      if (d > 24) ink += 1;
    }
    return ink / (px.length / 4);
  });
  const nextFrames = async () => {
    const start = await page.evaluate(() => window.exofitViewer.frames());
    await page.waitForFunction((s) => window.exofitViewer.frames() > s + 2, start);
  };

  // The page as it opens (before the toggles and the pick below change it).
  await page.screenshot({ path: screenshotPath.replace(/\.png$/, "") + "_initial.png" });
  const ink = await inkShare();
  check(ink > 0.02, `3D view is not blank (${(ink * 100).toFixed(1)} % of pixels drawn)`);
  const layers = await page.evaluate(() => window.exofitViewer.layers());
  check(Object.keys(layers).includes("scan"), `layers offered: ${Object.keys(layers).join(", ")}`);

  // Toggle the scan off and on: the drawn object count and the picture must change.
  const drawnBefore = await page.evaluate(() => window.exofitViewer.drawnObjects());
  await page.locator('.viewer-toggles input[data-layer="scan"]').click();
  await nextFrames();
  const drawnOff = await page.evaluate(() => window.exofitViewer.drawnObjects());
  const inkOff = await inkShare();
  check(drawnOff < drawnBefore, `scan toggle hides objects (${drawnBefore} → ${drawnOff})`);
  check(Math.abs(inkOff - ink) > 0.005, `scan toggle changes the picture (${(ink * 100).toFixed(1)} % → ${(inkOff * 100).toFixed(1)} %)`);
  await page.locator('.viewer-toggles input[data-layer="scan"]').click();
  await nextFrames();
  check((await page.evaluate(() => window.exofitViewer.drawnObjects())) === drawnBefore,
        "scan toggle back on restores the view");

  // Landmark correction: pick mode, choose a landmark, click on the scan, download.
  await page.locator(".override-mode").check();
  const options = await page.locator(".override-landmark option").allTextContents();
  check(options.length > 0, `landmarks offered for correction: ${options.join(", ")}`);
  const chosen = options.includes("P7") ? "P7" : options[0];
  await page.locator(".override-landmark").selectOption(chosen);
  // Click where the scan is drawn: the canvas pixel nearest the centre that has ink.
  const target = await page.evaluate(() => {
    const gl = document.querySelector(".viewer-canvas canvas");
    const rect = gl.getBoundingClientRect();
    const c = document.createElement("canvas");
    c.width = gl.width; c.height = gl.height;
    const ctx = c.getContext("2d");
    ctx.drawImage(gl, 0, 0);
    const px = ctx.getImageData(0, 0, c.width, c.height).data;
    let best = null;
    for (let y = 0; y < c.height; y += 4)
      for (let x = 0; x < c.width; x += 4) {
        const i = (y * c.width + x) * 4;
        const d = Math.abs(px[i] - 0xf4) + Math.abs(px[i + 1] - 0xf6) + Math.abs(px[i + 2] - 0xf8);
        if (d <= 24) continue;
        const r = Math.hypot(x - c.width / 2, y - c.height / 2);
        if (!best || r < best.r) best = { r, x, y };
      }
    if (!best) return null;
    return { x: rect.left + best.x * rect.width / c.width, y: rect.top + best.y * rect.height / c.height };
  });
  check(target !== null, "found a drawn pixel to click");
  if (target) await page.mouse.click(target.x, target.y);
  const status = await page.locator(".override-status").textContent();
  check(status.includes(chosen), `pick moved ${chosen} (status: "${status}")`);
  const [download] = await Promise.all([
    page.waitForEvent("download", { timeout: 15000 }),
    page.locator(".override-download").click(),
  ]);
  const downloaded = await download.path();
  let doc = null;
  try { doc = JSON.parse(readFileSync(downloaded, "utf8")); } catch (e) { check(false, `override is JSON: ${e}`); }
  if (doc) {
    check(doc.schema === "exofit.landmark_overrides" && doc.schema_version === 1,
          `override schema ${doc.schema} v${doc.schema_version}`);
    check(doc.units === "mm" && doc.frame === "scan", `override units ${doc.units}, frame ${doc.frame}`);
    const p = doc.landmarks_mm && doc.landmarks_mm[chosen];
    check(Array.isArray(p) && p.length === 3 && p.every(Number.isFinite),
          `override holds ${chosen} = ${JSON.stringify(p)}`);
  }
  await page.screenshot({ path: screenshotPath, fullPage: false });
  console.log(`screenshot: ${screenshotPath}`);
  check(consoleErrors.length === 0, `no console errors${consoleErrors.length ? ": " + consoleErrors.join(" | ") : ""}`);
  check(requests.length === 0, `no network requests${requests.length ? ": " + requests.join(", ") : ""}`);
  if (failures.length) exitCode = 1;
} catch (e) {
  console.error(`FAIL ${e.stack || e}`);
  exitCode = 1;
} finally {
  await browser.close();
}
process.exit(exitCode);

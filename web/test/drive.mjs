// Drives the skydome page in headless Chromium (WebGPU on SwiftShader) for tools/tests/browser.rs,
// which serves the page, renders the same scene natively and judges what this writes.
//
//   node drive.mjs URL OUT_DIR CASES_JSON [BAKES FRAMES]
//
// It waits for the page to bake and draw, reads the canvas back (OUT_DIR/canvas.rgba), types
// each case's values into the page's controls (restoring them after), reads the canvas again
// (OUT_DIR/canvas-after.rgba), times re-bakes and frames, and writes OUT_DIR/report.json.
// It judges nothing itself: a failure to load or to draw is written down for the test to report.
import { chromium } from "playwright-core";
import { writeFileSync } from "node:fs";
import { join } from "node:path";

const [url, out, casesJson, bakes = "3", frames = "10"] = process.argv.slice(2);
const cases = JSON.parse(casesJson);
const executablePath = process.env.CHROMIUM ?? "/usr/lib/chromium/chromium";

// WebGPU with a working canvas on SwiftShader needs the Vulkan pair as well as the ANGLE one;
// the rest keeps Chromium off the network this machine does not have.
const browser = await chromium.launch({
  executablePath,
  headless: true,
  args: [
    "--headless=new", "--no-sandbox", "--enable-unsafe-webgpu", "--enable-features=Vulkan",
    "--use-vulkan=swiftshader", "--use-angle=swiftshader", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
  ],
});
const result = { console: [], cases: [] };
try {
  const page = await browser.newPage();
  page.on("console", (m) => result.console.push(`${m.type()}: ${m.text()}`));
  page.on("pageerror", (e) => result.console.push(`pageerror: ${e.message}`));
  await page.goto(url);
  const report = () => page.evaluate(() => JSON.parse(window.skydome.report()));
  // Frames drawn once the page has baked: SwiftShader takes seconds per bake.
  const drawn = async (after, timeout = 180_000) => {
    await page.waitForFunction(
      (n) => { try { return JSON.parse(window.skydome.report()).frames > n; } catch { return false; } },
      after, { timeout, polling: 100 });
    return report();
  };
  const canvas = async (name) => {
    const bytes = await page.evaluate(async () => {
      const px = await window.skydome.capture();
      if (typeof px === "string") throw new Error(px);
      return Array.from(px);
    });
    writeFileSync(join(out, name), Buffer.from(bytes));
  };
  const status = () => page.locator("#status").textContent();

  try {
    result.before = await drawn(2);
  } catch (e) {
    result.error = `the page never drew: ${e.message}; its status: ${await status()}`;
    throw e;
  }
  await canvas("canvas.rgba");

  for (const c of cases) {
    const touched = [];
    for (const [id, value] of c.set) {
      const el = page.locator(`#${id}`);
      const tag = await el.evaluate((e) => e.tagName);
      touched.push([id, tag, tag === "SELECT" ? await el.inputValue() : await el.inputValue()]);
      if (tag === "SELECT") await el.selectOption(value);
      else { await el.fill(value); await el.dispatchEvent("change"); }
    }
    const frames = (await report()).frames;
    const seen = await drawn(frames + 2);
    const invalid = await page.locator("input.invalid").evaluateAll((els) => els.map((e) => e.id));
    for (const [id, tag, value] of touched.reverse()) {
      const el = page.locator(`#${id}`);
      if (tag === "SELECT") await el.selectOption(value);
      else { await el.fill(value); await el.dispatchEvent("change"); }
    }
    const restored = await drawn((await report()).frames + 1);
    result.cases.push({
      set: c.set, message: seen.message, frames_before: frames, frames_after: seen.frames,
      invalid, message_restored: restored.message,
    });
  }
  await canvas("canvas-after.rgba");
  result.after = await report();
  result.measure = JSON.parse(
    await page.evaluate(([b, f]) => window.skydome.measure(b, f), [Number(bakes), Number(frames)]));
  await page.screenshot({ path: join(out, "page.png") });
} catch (e) {
  result.error ??= e.message;
} finally {
  writeFileSync(join(out, "report.json"), JSON.stringify(result, null, 1));
  await browser.close();
}

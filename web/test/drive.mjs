// Drives the skydome page in headless Chromium (WebGPU on SwiftShader).
//
//   node drive.mjs test URL OUT_DIR CASES_JSON [BAKES FRAMES SIZES]
//   node drive.mjs screenshot URL PNG [WIDTH HEIGHT]
//   node drive.mjs fallback URL OUT_FILE
//
// `test` is for web/tests/browser.rs, which serves the page, renders the same scene natively
// and judges what this writes. It waits for the page to bake and draw, reads the canvas back (OUT_DIR/canvas.rgba), types
// each case's values into the page's controls (restoring them after), reads the canvas again
// (OUT_DIR/canvas-after.rgba), times re-bakes and frames at each of SIZES (`160x90,640x480`),
// and writes OUT_DIR/report.json.
// It judges nothing itself: a failure to load or to draw is written down for the test to report.
// `fallback` loads the page in a Chromium without a WebGPU adapter and writes what it says.
import { chromium } from "playwright-core";
import { writeFileSync } from "node:fs";
import { join } from "node:path";

const [mode, url, ...rest] = process.argv.slice(2);
const executablePath = process.env.CHROMIUM ?? "/usr/lib/chromium/chromium";

// WebGPU with a working canvas on SwiftShader needs the Vulkan pair as well as the ANGLE one;
// the rest keeps Chromium off the network this machine does not have.
const webgpu = mode === "fallback" ? [] : [
  "--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-vulkan=swiftshader",
  "--use-angle=swiftshader",
];
const browser = await chromium.launch({
  executablePath,
  headless: true,
  args: [
    "--headless=new", "--no-sandbox", ...webgpu, "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
  ],
});
const report = (page) => page.evaluate(() => JSON.parse(window.skydome.report()));
// The report once the page has drawn more than `after` frames (SwiftShader takes seconds to bake).
const drawn = async (page, after, timeout = 180_000) => {
  await page.waitForFunction(
    (n) => { try { return JSON.parse(window.skydome.report()).frames > n; } catch { return false; } },
    after, { timeout, polling: 100 });
  return report(page);
};

try {
  if (mode === "screenshot") await screenshot(...rest);
  else if (mode === "test") await test(...rest);
  else if (mode === "fallback") await fallback(...rest);
  else throw new Error(`unknown mode ${mode}: test or screenshot`);
} finally {
  await browser.close();
}

async function screenshot(png, width = "1280", height = "640") {
  const page = await browser.newPage({ viewport: { width: Number(width), height: Number(height) } });
  await page.goto(url);
  // Until the figures line has every figure (it is refreshed every 15 frames).
  await page.waitForFunction(() => {
    try {
      const r = JSON.parse(window.skydome.report());
      return r.frames > 32 && r.bake_ms !== null && r.sky_ms !== null;
    } catch { return false; }
  }, null, { timeout: 300_000, polling: 200 });
  await page.screenshot({ path: png });
}

async function fallback(file) {
  const page = await browser.newPage();
  await page.goto(url);
  // The page's own message replaces "Loading" once it knows there is no adapter.
  await page.waitForFunction(
    () => !document.getElementById("status").textContent.startsWith("Loading"), null,
    { timeout: 60_000 });
  // What it says, and the controls still live (none should be: nothing would follow them).
  const live = await page.locator("input:not([disabled]), select:not([disabled]), button:not([disabled])").count();
  writeFileSync(file, JSON.stringify({ status: await page.locator("#status").textContent(), live }));
}

async function test(out, casesJson, bakes = "3", frames = "10", sizes = "160x90") {
  const cases = JSON.parse(casesJson);
  const result = { console: [], cases: [] };
  try {
    const page = await browser.newPage();
    page.on("console", (m) => result.console.push(`${m.type()}: ${m.text()}`));
    page.on("pageerror", (e) => result.console.push(`pageerror: ${e.message}`));
    await page.goto(url);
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
      result.before = await drawn(page, 2);
    } catch (e) {
      result.error = `the page never drew: ${e.message}; its status: ${await status()}`;
      throw e;
    }
    await canvas("canvas.rgba");
    // The frame rate the page reports against the frames it drew over the same seconds.
    {
      const f0 = (await report(page)).frames, t0 = Date.now();
      await page.waitForTimeout(4000);
      const r = await report(page);
      result.rate = { drawn_per_s: (r.frames - f0) / ((Date.now() - t0) / 1000), fps: r.fps };
    }

    for (const c of cases) {
      const touched = [];
      for (const [id, value] of c.set) {
        const el = page.locator(`#${id}`);
        const tag = await el.evaluate((e) => e.tagName);
        touched.push([id, tag, await el.inputValue()]);
        if (tag === "SELECT") await el.selectOption(value);
        else { await el.fill(value); await el.dispatchEvent("change"); }
      }
      const frames = (await report(page)).frames;
      const seen = await drawn(page, frames + 2);
      const invalid = await page.locator("input.invalid").evaluateAll((els) => els.map((e) => e.id));
      for (const [id, tag, value] of touched.reverse()) {
        const el = page.locator(`#${id}`);
        if (tag === "SELECT") await el.selectOption(value);
        else { await el.fill(value); await el.dispatchEvent("change"); }
      }
      const restored = await drawn(page, (await report(page)).frames + 1);
      result.cases.push({
        set: c.set, message: seen.message, frames_before: frames, frames_after: seen.frames,
        invalid, message_restored: restored.message,
      });
    }
    await canvas("canvas-after.rgba");
    result.after = await report(page);
    result.measure = [];
    for (const size of sizes.split(",")) {
      const [w, h] = size.split("x").map(Number);
      const times = await page.evaluate(
        ([b, f, w, h]) => window.skydome.measure(b, f, w, h), [Number(bakes), Number(frames), w, h]);
      result.measure.push({ size: [w, h], ...JSON.parse(times) });
    }
    await page.screenshot({ path: join(out, "page.png") });
  } catch (e) {
    result.error ??= e.message;
  } finally {
    writeFileSync(join(out, "report.json"), JSON.stringify(result, null, 1));
  }
}

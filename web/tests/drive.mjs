// Drives the system Chromium (headless, over the DevTools protocol, with playwright-core) through the web
// viewer for tests/web.rs, and writes what it saw: `node drive.mjs BASE_URL webgl2|webgpu OUT_DIR`.
// It asserts nothing itself: OUT_DIR/report.json holds the page's status at each step, the widgets it used,
// the page's messages and console, and the screenshots and downloads beside it; tests/web.rs judges them.
// A fourth argument names a scenario file to open through the page's file picker; a fifth a recording, served
// by the test under BASE_URL/runs/ with the same name, to open by a run= link and through the picker.
import { chromium } from "playwright-core";

const headlessEnv = { ...process.env };
delete headlessEnv.DISPLAY;
delete headlessEnv.WAYLAND_DISPLAY;
import { writeFileSync, mkdirSync } from "node:fs";
import { join } from "node:path";

const [base, backend, out, pick, recording] = process.argv.slice(2);
if (!base || !["webgl2", "webgpu"].includes(backend) || !out) {
  console.error("usage: node drive.mjs BASE_URL webgl2|webgpu OUT_DIR [SCENARIO.toml [RUN.mcap]]");
  process.exit(2);
}
mkdirSync(out, { recursive: true });

// The flags that give headless Chromium each API on a machine without a GPU (the README's Web section).
const apiFlags = {
  webgl2: ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
  // Without --use-vulkan=swiftshader the GPU process has no Vulkan for the canvas's swap chain, and the
  // device is lost at the first frame presented.
  webgpu: ["--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-vulkan=swiftshader",
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
};
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", ...apiFlags[backend]],
  // Headless needs no display; with one (Xvfb under the test suite) Chromium may try X11's GL and lose WebGL2.
  env: headlessEnv,
});
// MECANUM_WEB_DPR=2 emulates a HiDPI screen. Headless Chromium 156 does not emulate it consistently (the
// canvas's devicePixelContentBoxSize stays at CSS size while devicePixelRatio is 2), so the tests run at 1.
const context = await browser.newContext({
  viewport: { width: 1280, height: 800 },
  deviceScaleFactor: Number(process.env.MECANUM_WEB_DPR || 1),
  acceptDownloads: true,
});
const report = { backend, steps: {}, console: [], wasm: [] };
// Which build each page of this context downloads (index.html picks webgpu/ where WebGPU has an adapter):
// the page's backend= (null for none), the .wasm's path, and whether the download finished.
const wasmRequest = (finished) => (r) => {
  if (!r.url().endsWith(".wasm")) return;
  let link = null;
  try {
    link = new URL(r.frame().url()).searchParams.getAll("backend").pop() ?? null;
  } catch {
    link = "?";
  }
  report.wasm.push({ link, path: new URL(r.url()).pathname, finished });
};
context.on("requestfinished", wasmRequest(true));
context.on("requestfailed", wasmRequest(false));
const save = () => writeFileSync(join(out, "report.json"), JSON.stringify(report, null, 1));
const status = async (page) => JSON.parse(await page.evaluate(() => window.mecanumStatus()));
const widgets = async (page) => JSON.parse(await page.evaluate(() => window.mecanumWidgets()));
// Polls the status until `ok` holds (or the time is up: the last status is returned either way).
async function until(page, ok, timeoutMs = 90000) {
  const deadline = Date.now() + timeoutMs;
  let s = await status(page);
  while (!ok(s) && Date.now() < deadline) {
    await page.waitForTimeout(100);
    s = await status(page);
  }
  return s;
}
async function widget(page, role, label, timeoutMs = 30000) {
  const deadline = Date.now() + timeoutMs;
  for (;;) {
    const found = (await widgets(page)).find((w) => w.role === role && w.label === label);
    if (found || Date.now() > deadline) return found ?? null;
    await page.waitForTimeout(100);
  }
}
// Waits until `n` more frames have been presented: widgets read after that describe the page as it is now.
async function settled(page, n = 2) {
  const frames = (await status(page)).frames;
  await until(page, (s) => s.frames >= frames + n || s.errors.length > 0, 10000);
}
// The widget, scrolled into view with the mouse wheel over its panel if it is outside the viewport, and
// returned once two readings a few frames apart agree on where it is.
async function reveal(page, role, label) {
  const height = page.viewportSize().height;
  for (let i = 0; i < 40; i++) {
    await settled(page);
    const w = await widget(page, role, label);
    if (!w) return null;
    const [x0, y0, x1, y1] = w.rect;
    if (y0 >= 0 && y1 <= height) {
      await settled(page);
      const again = await widget(page, role, label);
      if (again && again.rect.every((v, k) => v === w.rect[k])) return again;
      continue;
    }
    await page.mouse.move((x0 + x1) / 2, height / 2);
    await page.mouse.wheel(0, y1 > height ? 200 : -200);
  }
  return null;
}
async function open(query) {
  const page = await context.newPage();
  page.on("console", (m) => report.console.push(`${m.type()}: ${m.text()}`));
  page.on("pageerror", (e) => report.console.push(`pageerror: ${e.message}`));
  const started = Date.now();
  await page.goto(`${base}${query}`);
  return { page, started };
}
const messages = (page) => page.$$eval("#messages .message .text", (items) => items.map((i) => i.textContent));
// Clicks `button` until the browser's file picker opens (up to three times: a software-rendered frame may
// miss the browser's user-activation window, about 5 s in Chromium) and gives it `file`; the clicks taken.
async function pickWith(page, button, file) {
  const [x0, y0, x1, y1] = button.rect;
  let chooser = null;
  let clicks = 0;
  while (!chooser && clicks < 3) {
    const waiting = page.waitForEvent("filechooser", { timeout: 15000 }).catch(() => null);
    await page.mouse.click((x0 + x1) / 2, (y0 + y1) / 2);
    clicks += 1;
    chooser = await waiting;
  }
  if (!chooser) throw new Error(`no file picker after ${clicks} clicks on "${button.label}"`);
  await chooser.setFiles(file);
  return clicks;
}

try {
  const query = `?scenario=circle-slope&backend=${backend}`;
  // The page loads and draws, and time advances.
  {
    const { page, started } = await open(query);
    const first = await until(page, (s) => s.frames >= 3 || s.errors.length > 0, 60000);
    const loadedMs = Date.now() - started;
    await page.waitForTimeout(1500);
    const later = await status(page);
    await page.screenshot({ path: join(out, "load.png") });
    const dpr = await page.evaluate(() => window.devicePixelRatio);
    report.steps.load = { first, later, loaded_ms: loadedMs, dpr, messages: await messages(page) };
    save();

    // The α slider dragged with the mouse.
    const slider = await reveal(page, "Slider", "slope α (°)");
    const before = await status(page);
    if (slider) {
      const [x0, y0, x1, y1] = slider.rect;
      const y = (y0 + y1) / 2;
      await page.mouse.move(x0 + 0.5 * (x1 - x0), y);
      await page.mouse.down();
      await page.mouse.move(x0 + 0.7 * (x1 - x0), y, { steps: 8 });
      await page.mouse.move(x0 + 0.9 * (x1 - x0), y, { steps: 8 });
      await page.mouse.up();
    }
    // Two frames after the button is let go.
    const released = (await status(page)).frames;
    const after = await until(page, (s) => s.frames >= released + 2, 10000);
    const sliderAfter = await widget(page, "Slider", "slope α (°)");
    report.steps.slider = { slider, before, after, slider_after: sliderAfter };
    save();

    // "Copy link" writes the changed slope into the address bar.
    const copy = await reveal(page, "Button", "Copy link");
    if (copy) {
      const [x0, y0, x1, y1] = copy.rect;
      await page.mouse.click((x0 + x1) / 2, (y0 + y1) / 2);
      await until(page, (s) => s.status.startsWith("link copied"), 10000);
      await settled(page);
    }
    report.steps.copy_link = { button: copy, url: page.url(), status: await status(page) };
    save();

    // A screenshot with the viewer's own key, as a download (Escape first: a text field with the keyboard
    // takes letters as text, not as shortcuts).
    await page.locator("#mecanum-canvas").focus();
    await page.keyboard.press("Escape");
    await settled(page);
    const download = page.waitForEvent("download", { timeout: 30000 });
    await page.keyboard.press("s");
    const file = await download;
    await file.saveAs(join(out, "download.png"));
    report.steps.download = { name: file.suggestedFilename(), status: await status(page) };
    save();

    // "Save as TOML (download)" downloads the settings as edited.
    const saveButton = await reveal(page, "Button", "Save as TOML (download)");
    if (saveButton) {
      const [x0, y0, x1, y1] = saveButton.rect;
      const saved = page.waitForEvent("download", { timeout: 30000 });
      await page.mouse.click((x0 + x1) / 2, (y0 + y1) / 2);
      const toml = await saved;
      await toml.saveAs(join(out, "saved.toml"));
      report.steps.save = { button: saveButton, name: toml.suggestedFilename(), status: await status(page) };
    }
    save();

    // "Open TOML…" through the browser's file picker, given the file the test wrote.
    const openButton = pick ? await reveal(page, "Button", "Open TOML…") : null;
    if (openButton) {
      const clicks = await pickWith(page, { ...openButton, label: "Open TOML…" }, pick);
      const opened = await until(page, (s) => s.status.startsWith("loaded") || s.status.includes("picked"), 10000);
      report.steps.open = { button: openButton, status: opened, clicks };
    }
    const timing = await until(page, (s) => s.frames >= 120, 60000);
    report.steps.timing = { status: timing };
    save();
    await page.close();
  }
  // A run= link to a recording beside the site opens it, paused at t = 0; "Copy link" gives that link back;
  // "Open run…" opens the same file from this computer.
  if (recording) {
    const name = recording.split("/").pop();
    const { page } = await open(`?run=runs/${name}&backend=${backend}`);
    await widgets(page);
    const opened = await until(page, (s) => s.status.startsWith("opened") || s.errors.length > 0, 90000);
    await settled(page, 3);
    await page.screenshot({ path: join(out, "run.png") });
    const step = { opened, messages: await messages(page) };
    // Played, so that frames keep coming for the widget list (a paused page draws only on input); playing
    // changes no setting, so the link stays the recording's.
    await page.locator("#mecanum-canvas").focus();
    await page.keyboard.press("Escape");
    await page.keyboard.press("Space");
    step.played = await until(page, (s) => s.playing, 10000);
    const copy = await reveal(page, "Button", "Copy link");
    if (copy) {
      const [x0, y0, x1, y1] = copy.rect;
      await page.mouse.click((x0 + x1) / 2, (y0 + y1) / 2);
      step.copied = await until(page, (s) => s.status.startsWith("link copied"), 10000);
      step.url = page.url();
    }
    const openRun = await reveal(page, "Button", "Open run…");
    if (openRun) {
      step.clicks = await pickWith(page, { ...openRun, label: "Open run…" }, recording);
      step.picked = await until(page, (s) => s.status.startsWith("opened"), 60000);
    }
    report.steps.run_link = step;
    save();
    await page.close();
    // A run= link to nothing there says so in the page.
    const missing = await open(`?run=runs/missing.mcap&backend=${backend}`);
    const s = await until(missing.page, (s) => s.errors.length > 0, 60000);
    report.steps.run_missing = { status: s, messages: await messages(missing.page) };
    save();
    await missing.page.close();
  }
  // A link with set= applies it.
  {
    const { page } = await open(`${query}&set=terrain.slope=0.25&set=controller.k=[120,120,120]`);
    const s = await until(page, (s) => s.frames >= 1 || s.errors.length > 0);
    report.steps.link = { status: s, messages: await messages(page) };
    save();
    await page.close();
  }
  // An invalid set= is shown in the page and listed in errors.
  {
    const { page } = await open(`${query}&set=terrain.slope=5&set=terrain.slop=0.1`);
    const s = await until(page, (s) => s.frames >= 1);
    await page.screenshot({ path: join(out, "invalid.png") });
    report.steps.invalid = { status: s, messages: await messages(page) };
    save();
    await page.close();
  }
  // A link without backend=: WebGPU where this browser gives it an adapter, else WebGL2.
  {
    const { page } = await open("?scenario=circle-slope");
    const s = await until(page, (s) => s.errors.length > 0 || s.frames > 0, 60000);
    report.steps.auto = { status: s };
    save();
    await page.close();
  }
  // Without WebGPU (this browser's flags give WebGL2 only), a link that asks for WebGPU explains in the page.
  if (backend === "webgl2") {
    const { page } = await open("?scenario=circle-slope&backend=webgpu");
    const s = await until(page, (s) => s.errors.length > 0 || s.frames > 0, 60000);
    await page.waitForTimeout(300);
    const fatal = page.locator("#messages .message.fatal");
    report.steps.no_adapter = {
      status: s,
      messages: await messages(page),
      visible: (await fatal.count()) === 1 && (await fatal.isVisible()),
      box: await fatal.first().boundingBox().catch(() => null),
    };
    await page.screenshot({ path: join(out, "no-adapter.png") });
    save();
    await page.close();
  }
  // A phone: 390×844 CSS px at 3 device pixels per CSS pixel, with touch. The scene fills the width, one
  // finger dragged over it orbits, and the drawer opens with a tap.
  {
    const phone = await browser.newContext({
      viewport: { width: 390, height: 844 }, deviceScaleFactor: 3, isMobile: true, hasTouch: true,
    });
    const page = await phone.newPage();
    page.on("console", (m) => report.console.push(`phone ${m.type()}: ${m.text()}`));
    page.on("pageerror", (e) => report.console.push(`phone pageerror: ${e.message}`));
    // Playing, so that frames keep coming (a paused page draws only on input, and the widget list fills
    // from the frame after it is first asked for).
    await page.goto(`${base}?scenario=paper-slope&backend=${backend}`);
    await widgets(page);
    const first = await until(page, (s) => s.frames >= 3 || s.errors.length > 0, 60000);
    await settled(page, 3);
    const before = await status(page);
    await page.screenshot({ path: join(out, "phone.png") });
    const [x0, y0, x1, y1] = before.scene_px || [0, 0, 390, 844];
    const [cx, cy] = [(x0 + x1) / 2, (y0 + y1) / 2];
    const cdp = await phone.newCDPSession(page);
    await cdp.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: [{ x: cx, y: cy }] });
    for (let k = 1; k <= 10; k++) {
      await cdp.send("Input.dispatchTouchEvent", { type: "touchMove", touchPoints: [{ x: cx + 10 * k, y: cy }] });
      await page.waitForTimeout(20);
    }
    await cdp.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
    await settled(page, 3);
    const dragged = await status(page);
    const button = await widget(page, "Button", "≡ controls");
    if (button) {
      const [bx0, by0, bx1, by1] = button.rect;
      await page.touchscreen.tap((bx0 + bx1) / 2, (by0 + by1) / 2);
    }
    await until(page, (s) => s.drawer_open, 10000);
    await settled(page, 3);
    const slider = await widget(page, "Slider", "slope α (°)", 10000);
    const opened = await status(page);
    await page.screenshot({ path: join(out, "phone-drawer.png") });
    const dpr = await page.evaluate(() => window.devicePixelRatio);
    const canvas = await page.evaluate(() => {
      const c = document.getElementById("mecanum-canvas");
      return { css_width: c.getBoundingClientRect().width, width: c.width, height: c.height };
    });
    report.steps.phone = { first, before, dragged, button, slider, opened, dpr, canvas };
    save();
    await phone.close();
  }
} catch (e) {
  report.failure = String(e && e.stack ? e.stack : e);
} finally {
  save();
  await browser.close();
}

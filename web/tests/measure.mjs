// Time to first frame and frame time of the web viewer in headless Chromium, for benches/web.sh:
// `node measure.mjs BASE_URL ROUNDS`. Prints one line per round and backend. MEASURE_BACKENDS=webgl2 (or
// webgpu) measures one API only; MEASURE_FIRST_FRAME_ONLY=1 stops each page at its first frame.
import { chromium } from "playwright-core";

const headlessEnv = { ...process.env };
delete headlessEnv.DISPLAY;
delete headlessEnv.WAYLAND_DISPLAY;

const [base, roundsText] = process.argv.slice(2);
const rounds = Number(roundsText || 3);
const flags = {
  webgl2: ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
  webgpu: ["--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-vulkan=swiftshader",
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
};
for (let round = 1; round <= rounds; round++) {
  for (const backend of (process.env.MEASURE_BACKENDS || "webgl2,webgpu").split(",")) {
    const browser = await chromium.launch({
      executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
      headless: true,
      args: ["--no-sandbox", "--disable-quic", "--no-first-run", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", ...flags[backend]],
      // Headless needs no display; with one (Xvfb) Chromium may try X11's GL and lose WebGL2.
      env: headlessEnv,
    });
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await page.goto(`${base}?scenario=circle-slope&backend=${backend}`);
    let s;
    const deadline = Date.now() + 120000;
    // Ten simulated seconds first (plots as full as the native run's --start-at 10), then 120 frames more.
    let mark = null;
    for (;;) {
      s = JSON.parse(await page.evaluate(() => window.mecanumStatus()));
      if (s.errors.length || Date.now() > deadline) break;
      if (process.env.MEASURE_FIRST_FRAME_ONLY && s.first_frame_ms != null) break;
      if (mark === null && s.t_s >= 10) mark = s.frames;
      if (mark !== null && s.frames >= mark + 120) break;
      await page.waitForTimeout(200);
    }
    const frames = process.env.MEASURE_FIRST_FRAME_ONLY ? "" :
      `, median frame ${s.frame_ms_median?.toFixed(1)} ms over the last 120 (t = ${s.t_s.toFixed(1)} s)`;
    console.log(`round ${round} ${backend}: first frame ${s.first_frame_ms?.toFixed(0)} ms after navigation` + frames +
      (s.errors.length ? `, errors: ${s.errors.join("; ")}` : ""));
    await browser.close();
  }
}

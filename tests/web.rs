//! The web viewer in a real browser: the site `web/build.sh` built (at `MECANUM_WEB_SITE`, default
//! `target/web-site`) served on 127.0.0.1 from this test, Debian's Chromium driven headless by
//! `web/tests/drive.mjs` (playwright-core) on WebGL2 (SwiftShader) and on WebGPU, and judged here from what it
//! saw. A missing site, Node.js, playwright-core or Chromium fails these tests; nothing is skipped.

mod common;

use mecanum_mrac::viewer::link;
use serde_json::Value;
use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The built site; its absence fails with the command that builds it.
fn site() -> PathBuf {
    let dir = std::env::var_os("MECANUM_WEB_SITE")
        .map_or_else(|| repo().join("target/web-site"), PathBuf::from);
    assert!(
        dir.join("index.html").is_file()
            && dir.join("mecanum_mrac_bg.wasm").is_file()
            && dir.join("webgpu/mecanum_mrac_bg.wasm").is_file(),
        "no web site at {} (index.html, mecanum_mrac_bg.wasm and webgpu/): build it with `bash web/build.sh {}`",
        dir.display(),
        dir.display()
    );
    dir
}

/// Serves `root` on 127.0.0.1 (a port of the system's choosing) for the rest of the test process.
fn serve(root: PathBuf, runs: PathBuf) -> String {
    let listener = TcpListener::bind("127.0.0.1:0").expect("bind 127.0.0.1");
    let port = listener.local_addr().expect("address").port();
    std::thread::spawn(move || {
        for stream in listener.incoming().flatten() {
            let (root, runs) = (root.clone(), runs.clone());
            std::thread::spawn(move || {
                // A browser that hangs up mid-answer is nothing to report.
                let _ = answer(&root, &runs, stream);
            });
        }
    });
    format!("http://127.0.0.1:{port}/")
}

/// `runs/NAME` is `runs`' file NAME (recordings beside the site); any other path is `root`'s.
fn answer(root: &Path, runs: &Path, mut stream: TcpStream) -> std::io::Result<()> {
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request = String::new();
    reader.read_line(&mut request)?;
    // The headers, up to the empty line; only the encodings accepted matter here.
    let mut line = String::new();
    let mut accepted = String::new();
    while reader.read_line(&mut line)? > 2 {
        let lower = line.to_ascii_lowercase();
        if let Some(encodings) = lower.strip_prefix("accept-encoding:") {
            accepted = encodings.to_string();
        }
        line.clear();
    }
    let accepts = |encoding: &str| accepted.split(',').any(|e| e.trim() == encoding);
    let target = request.split_whitespace().nth(1).unwrap_or("/");
    let path = target.split(['?', '#']).next().unwrap_or("/");
    let name = if path == "/" {
        "index.html"
    } else {
        path.trim_start_matches('/')
    };
    let (root, name) = match name.strip_prefix("runs/") {
        Some(run) => (runs, run),
        None => (root, name),
    };
    let file = root.join(name);
    // What a static server with pre-compression on does (Caddy `precompressed br gzip`, nginx
    // `brotli_static` and `gzip_static`): the `.br` or `.gz` that web/build.sh wrote beside a file, Brotli
    // first, to a browser that accepts it (Chromium does, on 127.0.0.1 too).
    let precompressed = [("br", "br"), ("gzip", "gz")]
        .into_iter()
        .map(|(encoding, suffix)| (encoding, root.join(format!("{name}.{suffix}"))))
        .find(|(encoding, path)| accepts(encoding) && !name.contains("..") && path.is_file());
    let body = (!name.contains(".."))
        .then(|| std::fs::read(precompressed.as_ref().map_or(&file, |(_, path)| path)).ok())
        .flatten();
    let encoding = match &precompressed {
        Some((encoding, _)) if body.is_some() => {
            format!("Content-Encoding: {encoding}\r\nVary: Accept-Encoding\r\n")
        }
        _ => String::new(),
    };
    let (status, mime, body) = match body {
        Some(body) => {
            let mime = match file.extension().and_then(|e| e.to_str()) {
                Some("html") => "text/html; charset=utf-8",
                Some("js") => "text/javascript",
                Some("wasm") => "application/wasm",
                Some("css") => "text/css",
                _ => "application/octet-stream",
            };
            ("200 OK", mime, body)
        }
        None => ("404 Not Found", "text/plain", b"not found".to_vec()),
    };
    write!(
        stream,
        "HTTP/1.1 {status}\r\nContent-Type: {mime}\r\n{encoding}Content-Length: {}\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n",
        body.len()
    )?;
    stream.write_all(&body)?;
    stream.flush()
}

/// What the browser saw on one backend: the report and the folder with its screenshots and downloads.
struct Run {
    report: Value,
    dir: PathBuf,
}

impl Run {
    fn step(&self, name: &str) -> &Value {
        let step = &self.report["steps"][name];
        assert!(
            !step.is_null(),
            "{} run has no step `{name}`: {}\nconsole:\n{}",
            self.report["backend"],
            self.report["failure"],
            self.console()
        );
        step
    }

    fn console(&self) -> String {
        self.report["console"]
            .as_array()
            .map(|lines| {
                lines
                    .iter()
                    .filter_map(Value::as_str)
                    .take(40)
                    .collect::<Vec<_>>()
                    .join("\n")
            })
            .unwrap_or_default()
    }
}

/// One browser at a time: two at once on two cores slow each other's frames into the driver's timeouts.
static ONE_BROWSER: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn drive(backend: &str) -> Run {
    let _turn = ONE_BROWSER
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let dir = std::env::temp_dir().join(format!("mecanum-web-{backend}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    // The recording the page opens by a run= link and through "Open run…": paper-slope at another slope, so
    // that only a page that read its attached scenario shows that slope.
    let runs = dir.join("runs");
    std::fs::create_dir_all(&runs).expect("runs dir");
    let recording = runs.join(RUN_NAME);
    let written = Command::new(env!("CARGO_BIN_EXE_mecanum-mrac"))
        .args(["simulate", "-s", "paper-slope", "--set", "sim.duration=5"])
        .args(["--set", "terrain.slope=0.2", "--out"])
        .arg(&recording)
        .output()
        .expect("simulate runs");
    assert!(written.status.success(), "{written:?}");
    let base = serve(site(), runs);
    let script = repo().join("web/tests/drive.mjs");
    assert!(
        repo()
            .join("web/tests/node_modules/playwright-core")
            .is_dir(),
        "playwright-core is not installed: run `npm ci --prefix web/tests`"
    );
    // The file "Open TOML…" is given: circle-slope with another slope, under a name of its own.
    std::fs::create_dir_all(&dir).expect("out dir");
    let pick = dir.join("picked-robot.toml");
    std::fs::write(&pick, PICKED_TOML).expect("scenario to pick");
    let output = Command::new("node")
        .arg(&script)
        .arg(&base)
        .arg(backend)
        .arg(&dir)
        .arg(&pick)
        .arg(&recording)
        .output()
        .unwrap_or_else(|e| panic!("cannot run node (install Debian's nodejs): {e}"));
    assert!(
        output.status.success(),
        "drive.mjs {backend} exited {:?}: {}",
        output.status.code(),
        String::from_utf8_lossy(&output.stderr)
    );
    let text = std::fs::read_to_string(dir.join("report.json")).expect("report.json");
    let report: Value = serde_json::from_str(&text).expect("report is JSON");
    Run { report, dir }
}

/// The recording the page opens.
const RUN_NAME: &str = "slope-0.2.mcap";

/// The scenario the tests open through the file picker.
const PICKED_TOML: &str = "name = \"picked robot\"\n[terrain]\nslope = 0.3\n[robot]\nmass = 30.0\n";

fn run(backend: &str) -> &'static Run {
    static WEBGL2: OnceLock<Run> = OnceLock::new();
    static WEBGPU: OnceLock<Run> = OnceLock::new();
    match backend {
        "webgl2" => WEBGL2.get_or_init(|| drive(backend)),
        "webgpu" => WEBGPU.get_or_init(|| drive(backend)),
        other => panic!("no backend {other}"),
    }
}

fn f(value: &Value) -> f64 {
    value
        .as_f64()
        .unwrap_or_else(|| panic!("not a number: {value}"))
}

fn errors(status: &Value) -> Vec<String> {
    status["errors"]
        .as_array()
        .map(|list| {
            list.iter()
                .filter_map(|e| e.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default()
}

/// A deck-coloured pixel: the chassis's blue-grey, lit or shaded, not the grey plane or the pale sky.
fn deck_like([r, g, b]: [u8; 3]) -> bool {
    let (r, g, b) = (i32::from(r), i32::from(g), i32::from(b));
    b > r + 25 && b >= g && (40..=170).contains(&b)
}

fn loads_and_draws(backend: &str) {
    let run = run(backend);
    let load = run.step("load");
    let later = &load["later"];
    assert_eq!(later["backend"], backend, "{}", run.console());
    assert!(
        errors(later).is_empty(),
        "the page shows errors: {:?}",
        errors(later)
    );
    assert_eq!(later["scenario"], "circle-slope");
    let image = image::open(run.dir.join("load.png"))
        .expect("screenshot")
        .to_rgb8();
    let dpr = f(&load["dpr"]);
    let [x, y] = [f(&later["robot_px"][0]), f(&later["robot_px"][1])].map(|v| v * dpr);
    // The canvas is not one colour.
    let colours: std::collections::HashSet<[u8; 3]> = image.pixels().map(|p| p.0).collect();
    assert!(
        colours.len() > 500,
        "only {} colours in the page",
        colours.len()
    );
    // The robot's colours are where the camera puts the robot: deck pixels gather around it.
    let (mut near, mut sum, mut count) = (0, [0.0_f64; 2], 0);
    for (px, py, p) in image.enumerate_pixels() {
        if !deck_like(p.0) {
            continue;
        }
        let (dx, dy) = (f64::from(px) - x, f64::from(py) - y);
        if dx.hypot(dy) < 40.0 * dpr {
            near += 1;
        }
        // The left panel has blue-grey widgets of its own, and the scene legend deck-coloured swatches (in the
        // scene's bottom-left corner): only the scene around the robot counts.
        if f64::from(px) > 400.0 * dpr && f64::from(py) < 460.0 * dpr && dx.hypot(dy) < 200.0 * dpr
        {
            sum = [sum[0] + f64::from(px), sum[1] + f64::from(py)];
            count += 1;
        }
    }
    assert!(
        near >= 150,
        "{near} deck-coloured pixels within 40 px of the robot at ({x:.0}, {y:.0})"
    );
    let centre = [sum[0] / f64::from(count), sum[1] / f64::from(count)];
    assert!(
        (centre[0] - x).hypot(centre[1] - y) < 60.0 * dpr,
        "the scene's deck-coloured pixels centre on {centre:?}, the robot is at ({x:.0}, {y:.0})"
    );
}

fn time_advances(backend: &str) {
    let load = run(backend).step("load");
    let (first, later) = (&load["first"], &load["later"]);
    assert!(f(&first["frames"]) >= 3.0);
    // 1.5 s of wall time at speed ×1.
    assert!(
        f(&later["t_s"]) > f(&first["t_s"]) + 0.5,
        "t went from {} to {}",
        first["t_s"],
        later["t_s"]
    );
    assert!(f(&later["frames"]) > f(&first["frames"]));
}

fn slider_changes_the_slope(backend: &str) {
    let step = run(backend).step("slider");
    assert!(
        !step["slider"].is_null(),
        "no slider labelled `slope α (°)` among the widgets"
    );
    let circle = common::scenario("circle-slope", &[]);
    assert_eq!(
        f(&step["before"]["slope_rad"]),
        circle.config.plant.slope_rad
    );
    let after = f(&step["after"]["slope_rad"]);
    assert!(
        after > circle.config.plant.slope_rad + 0.05,
        "dragging the slider right left α at {after} rad"
    );
    // The plant has the slider's value (degrees on the slider, radians inside).
    let shown_deg = f(&step["slider_after"]["value"]);
    assert!(
        (shown_deg.to_radians() - after).abs() < 1e-9,
        "slider {shown_deg}° vs plant {after} rad"
    );
}

fn copy_link_reopens_the_settings(backend: &str) {
    let run = run(backend);
    let step = run.step("copy_link");
    let slope = f(&run.step("slider")["after"]["slope_rad"]);
    let url = step["url"].as_str().expect("url");
    let query = url.split_once('?').map_or("", |(_, q)| q);
    let (scenario, errors) = link::scenario_from_link(&link::parse_query(query));
    assert!(errors.is_empty(), "{url}: {errors:?}");
    assert_eq!(scenario.slug, "circle-slope", "{url}");
    assert_eq!(scenario.config.plant.slope_rad, slope, "{url}");
    assert!(
        step["status"]["status"]
            .as_str()
            .unwrap_or("")
            .starts_with("link copied: ")
    );
}

fn link_with_set_applies(backend: &str) {
    let status = &run(backend).step("link")["status"];
    assert!(errors(status).is_empty(), "{:?}", errors(status));
    assert_eq!(status["scenario"], "circle-slope");
    assert_eq!(f(&status["slope_rad"]), 0.25);
    assert!(f(&status["frames"]) >= 1.0, "nothing drawn: {status}");
}

/// What the command line prints after `error: ` for `--set` on circle-slope.
fn cli_message(set: &str) -> String {
    let output = common::bin()
        .args(["simulate", "-s", "circle-slope", "--set", set, "--out", "-"])
        .output()
        .expect("run the command line");
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    stderr
        .trim()
        .strip_prefix("error: ")
        .unwrap_or_else(|| panic!("unexpected stderr: {stderr}"))
        .to_string()
}

fn invalid_set_is_shown(backend: &str) {
    let step = run(backend).step("invalid");
    let expected = [
        cli_message("terrain.slope=5"),
        cli_message("terrain.slop=0.1"),
    ];
    assert_eq!(errors(&step["status"]), expected);
    let shown: Vec<&str> = step["messages"]
        .as_array()
        .expect("messages")
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert_eq!(
        shown,
        expected.iter().map(String::as_str).collect::<Vec<_>>()
    );
    // The viewer still opens, on the scenario as it is.
    assert_eq!(
        f(&step["status"]["slope_rad"]),
        common::scenario("circle-slope", &[]).config.plant.slope_rad
    );
}

fn screenshot_downloads_a_png(backend: &str) {
    let run = run(backend);
    let step = run.step("download");
    let name = step["name"].as_str().expect("name");
    assert!(
        name.starts_with("mecanum-mrac-t") && name.ends_with(".png"),
        "{name}"
    );
    let png = image::open(run.dir.join("download.png"))
        .expect("the download is a PNG")
        .to_rgb8();
    let dpr = f(&run.step("load")["dpr"]);
    assert_eq!(
        png.dimensions(),
        ((1280.0 * dpr) as u32, (800.0 * dpr) as u32)
    );
    let colours: std::collections::HashSet<[u8; 3]> = png.pixels().map(|p| p.0).collect();
    assert!(
        colours.len() > 500,
        "only {} colours in the screenshot",
        colours.len()
    );
}

/// The page's download: web/build.sh writes each build's `.wasm` gzipped and Brotli-compressed beside it (what
/// the server above and a static server with pre-compression send), each within its budget and equal to the
/// `.wasm` once decompressed. The build without WebGL2 (`webgpu/`, what a browser with WebGPU downloads) is
/// held to the goal of 1.5 MB gzipped; the whole build's budgets are today's sizes (1,943,517 bytes gzipped
/// and 1,530,856 with Brotli on 2026-12-18) with 2 % to spare, so that they cannot grow unnoticed
/// (docs/PERFORMANCE.md says where the bytes are).
#[test]
fn the_wasm_is_precompressed_within_its_budget() {
    let site = site();
    for (build, gz_budget, br_budget) in [
        ("", 1_984_000, 1_563_000),
        ("webgpu/", 1_500_000, 1_200_000),
    ] {
        let path = site.join(format!("{build}mecanum_mrac_bg.wasm"));
        let wasm = std::fs::read(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (web/build.sh writes it)", path.display()));
        for (suffix, tool, budget_bytes) in [("gz", "gzip", gz_budget), ("br", "brotli", br_budget)]
        {
            let path = site.join(format!("{build}mecanum_mrac_bg.wasm.{suffix}"));
            let packed = std::fs::read(&path)
                .unwrap_or_else(|e| panic!("{}: {e} (web/build.sh writes it)", path.display()));
            assert!(
                packed.len() <= budget_bytes,
                "{build}mecanum_mrac_bg.wasm is {} bytes as .{suffix} ({} raw), over the budget of {budget_bytes}",
                packed.len(),
                wasm.len()
            );
            let unpacked = Command::new(tool)
                .arg("-dc")
                .arg(&path)
                .output()
                .unwrap_or_else(|e| panic!("{tool}: {e} (.ci/run installs it)"));
            assert!(unpacked.status.success(), "{tool} -dc failed");
            assert!(unpacked.stdout == wasm, "the .{suffix} is not the .wasm");
        }
    }
}

/// Which build each page downloads: a link with `backend=webgpu` the build without WebGL2 (`webgpu/`), one
/// with `backend=webgl2` the whole build; a link without `backend=` `webgpu/` where WebGPU gives an adapter,
/// else the whole build (after the page has dropped the `webgpu/` it fetched while it asked), and it draws
/// with that API.
#[test]
fn each_page_downloads_its_build() {
    for backend in ["webgpu", "webgl2"] {
        let report = &run(backend).report;
        let fetched = report["wasm"]
            .as_array()
            .expect("the report lists the .wasm downloads");
        let finished = |link: Option<&str>| -> Vec<&str> {
            fetched
                .iter()
                .filter(|r| r["link"].as_str() == link && r["finished"] == true)
                .filter_map(|r| r["path"].as_str())
                .collect()
        };
        // The links with backend= that this browser opens (the WebGPU one opens none asking for WebGL2).
        let links: &[(&str, &str)] = match backend {
            "webgpu" => &[("webgpu", "/webgpu/mecanum_mrac_bg.wasm")],
            _ => &[
                ("webgpu", "/webgpu/mecanum_mrac_bg.wasm"),
                ("webgl2", "/mecanum_mrac_bg.wasm"),
            ],
        };
        for &(link, wanted) in links {
            let link = Some(link);
            let paths = finished(link);
            assert!(
                !paths.is_empty() && paths.iter().all(|p| *p == wanted),
                "{backend} browser, backend={link:?} pages: downloaded {paths:?}, expected only {wanted}"
            );
        }
        let auto = &run(backend).step("auto")["status"];
        assert!(errors(auto).is_empty(), "{:?}", errors(auto));
        assert_eq!(
            auto["backend"], backend,
            "a link without backend= draws with {}",
            auto["backend"]
        );
        let wanted = if backend == "webgpu" {
            "/webgpu/mecanum_mrac_bg.wasm"
        } else {
            "/mecanum_mrac_bg.wasm"
        };
        assert!(
            finished(None).contains(&wanted),
            "{backend} browser, a link without backend=: downloaded {:?}, not {wanted}",
            finished(None)
        );
        if backend == "webgpu" {
            assert!(
                finished(None).iter().all(|p| *p == wanted),
                "the WebGPU browser downloaded {:?} for a link without backend=",
                finished(None)
            );
        }
    }
}

/// A browser without WebGPU, on a link that asks for it: the page says so, never a blank canvas.
#[test]
fn no_adapter_is_explained_in_the_page() {
    let step = run("webgl2").step("no_adapter");
    let shown = errors(&step["status"]);
    assert_eq!(shown.len(), 1, "{shown:?}");
    assert!(
        shown[0].starts_with("this browser gave the page no graphics adapter (tried WebGPU:"),
        "{}",
        shown[0]
    );
    for what in ["WebGL2", "--enable-unsafe-webgpu", "backend="] {
        assert!(shown[0].contains(what), "no `{what}` in: {}", shown[0]);
    }
    assert_eq!(step["messages"][0].as_str(), Some(shown[0].as_str()));
    assert_eq!(step["visible"], true, "the message is not visible");
    assert_eq!(f(&step["status"]["frames"]), 0.0);
}

fn save_downloads_the_edited_scenario(backend: &str) {
    let run = run(backend);
    let step = run.step("save");
    assert_eq!(step["name"], "circle-slope-edited.toml");
    assert_eq!(
        step["status"]["status"],
        "downloaded circle-slope-edited.toml"
    );
    let text = std::fs::read_to_string(run.dir.join("saved.toml")).expect("saved.toml");
    let saved = mecanum_mrac::scenario::Scenario::from_toml("saved", "saved.toml", &text, &[])
        .unwrap_or_else(|e| panic!("the download is not a valid scenario: {e}\n{text}"));
    // The slope the slider set (the last edit before saving).
    let slope = f(&run.step("slider")["after"]["slope_rad"]);
    assert_eq!(saved.config.plant.slope_rad, slope);
}

fn open_reads_the_picked_file(backend: &str) {
    let step = run(backend).step("open");
    let status = &step["status"];
    assert_eq!(status["status"], "loaded picked-robot.toml");
    assert_eq!(status["scenario"], "picked-robot");
    assert_eq!(f(&status["slope_rad"]), 0.3);
}

/// A run= link opens the recording: the page fetched it, decoded it, simulated its attached scenario again
/// and found every one of its 501 samples equal (the status says so), and shows it paused at t = 0 with the
/// recording's slope; "Copy link" gives the run= link back, and "Open run…" opens the same file.
fn run_link_opens_the_recording(backend: &str) {
    let step = run(backend).step("run_link");
    let opened = &step["opened"];
    assert!(
        errors(opened).is_empty(),
        "{:?} {}",
        errors(opened),
        step["messages"]
    );
    let text = opened["status"].as_str().unwrap_or_default();
    assert!(
        text.starts_with(&format!("opened {RUN_NAME}: 501 samples at 100 Hz"))
            && text.contains("each equal to its scenario simulated here"),
        "{text}"
    );
    assert_eq!(opened["scenario"], "paper-slope");
    assert_eq!(f(&opened["slope_rad"]), 0.2);
    assert_eq!(f(&opened["t_s"]), 0.0);
    assert_eq!(opened["playing"], false);
    let url = step["url"].as_str().unwrap_or_default();
    assert!(
        url.ends_with(&format!("?run=runs%2F{RUN_NAME}"))
            || url.ends_with(&format!("?run=runs/{RUN_NAME}")),
        "{url}"
    );
    let picked = step["picked"]["status"].as_str().unwrap_or_default();
    assert!(
        picked.starts_with(&format!("opened {RUN_NAME}: 501 samples")),
        "{picked}"
    );
}

/// A run= link to a file the server does not have: the page says which and why.
fn missing_run_is_explained(backend: &str) {
    let step = run(backend).step("run_missing");
    let shown = step["messages"].to_string();
    assert!(
        shown.contains("cannot fetch runs/missing.mcap: the server answered 404"),
        "{shown}"
    );
}

/// At a phone's size (390×844 CSS px, three device pixels each, touch): the scene takes the full width, a
/// finger dragged across it orbits the camera, and a tap opens the control panel's drawer.
fn phone_layout_scene_touch_and_drawer(backend: &str) {
    let step = run(backend).step("phone");
    let before = &step["before"];
    assert!(errors(before).is_empty(), "{:?}", errors(before));
    let scene = before["scene_px"]
        .as_array()
        .expect("scene_px")
        .iter()
        .map(f)
        .collect::<Vec<_>>();
    assert!(
        scene[0] <= 1.0 && scene[2] >= 389.0,
        "the scene spans x {}..{} of 390 CSS px",
        scene[0],
        scene[2]
    );
    let turned = f(&step["dragged"]["camera_azimuth_rad"]) - f(&before["camera_azimuth_rad"]);
    assert!(
        turned.abs() > 0.1,
        "a 100 px touch drag turned the camera by {turned} rad"
    );
    assert!(!step["button"].is_null(), "no \"≡ controls\" button");
    assert_eq!(
        step["opened"]["drawer_open"], true,
        "the tap did not open the drawer"
    );
    assert!(!step["slider"].is_null(), "the drawer shows no α slider");
}

macro_rules! on_both {
    ($($name:ident),+) => {
        mod webgl2 {
            $(#[test] fn $name() { super::$name("webgl2") })+
        }
        mod webgpu {
            $(#[test] fn $name() { super::$name("webgpu") })+
        }
    };
}

on_both!(
    phone_layout_scene_touch_and_drawer,
    loads_and_draws,
    time_advances,
    slider_changes_the_slope,
    copy_link_reopens_the_settings,
    link_with_set_applies,
    invalid_set_is_shown,
    screenshot_downloads_a_png,
    save_downloads_the_edited_scenario,
    open_reads_the_picked_file,
    run_link_opens_the_recording,
    missing_run_is_explained
);

//! Headless render throughput: `paper-slope` at 1280×720, shadows, full pipeline (simulation, drawing,
//! readback, PNG encoding, atomic writes) on the machine's adapter (llvmpipe/lavapipe without a GPU).
//! One iteration renders 60 frames (2 s of simulated time at 30 fps, plus adapter start-up); frames/s = 60 / time.
//! Backend: `MECANUM_BENCH_BACKEND` (auto, vulkan, gl; default auto).

use criterion::{Criterion, criterion_group, criterion_main};
use mecanum_mrac::headless::{self, RenderOptions};
use mecanum_mrac::render::camera::CameraPreset;
use mecanum_mrac::render::context::BackendChoice;
use mecanum_mrac::render::scene::SceneOptions;
use mecanum_mrac::scenario::Scenario;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let scenario = match Scenario::load("paper-slope", &[]) {
        Ok(s) => s,
        Err(e) => panic!("built-in scenario: {e}"),
    };
    let backend = std::env::var("MECANUM_BENCH_BACKEND")
        .ok()
        .map_or(Ok(BackendChoice::Auto), |b| BackendChoice::parse(&b))
        .unwrap_or_else(|e| panic!("{e}"));
    let mut group = c.benchmark_group("render paper-slope 1280x720, 60 frames");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(20));
    for (label, msaa, hud) in [
        ("4x MSAA + shadows", 4, false),
        ("4x MSAA + shadows + HUD", 4, true),
        ("no MSAA", 1, false),
    ] {
        group.bench_function(label, |b| {
            b.iter(|| {
                let dir = tempfile::tempdir().expect("temp dir");
                let options = RenderOptions {
                    out_dir: Some(dir.path().join("frames")),
                    video: None,
                    compare: None,
                    size: (1280, 720),
                    fps: 30.0,
                    start_s: 5.0,
                    end_s: Some(5.0 + 59.0 / 30.0),
                    camera: CameraPreset::Default,
                    msaa,
                    hud,
                    backend,
                    overwrite: false,
                    scene: SceneOptions::default(),
                };
                headless::render(&scenario, &options, |_, _| {}).expect("render")
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);

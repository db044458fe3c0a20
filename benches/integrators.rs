//! Where a run's time goes with each integrator, at the settings of the work-precision diagram
//! (benches/work_precision.py; docs/PERFORMANCE.md): `paper-slope`, 40 s, samples at 100 Hz.
//!
//! For each setting: the integration alone (`Simulation::step` over the run: substeps, dense output at the
//! grid, the outputs of each grid step) and the whole `run()` with metrics and the 100 Hz samples; and the
//! right-hand sides it evaluated, printed once before the timings. `cargo bench --bench integrators`.

use criterion::{Criterion, criterion_group, criterion_main};
use mecanum_mrac::run::{self, NoMetrics, Sampling};
use mecanum_mrac::scenario::Scenario;
use mecanum_mrac::sim::{ParamError, Simulation};
use std::hint::black_box;

const SETTINGS: [(&str, &[&str]); 6] = [
    ("rk4 dt=1ms", &[]),
    ("rk4 dt=10ms", &["sim.dt=0.01"]),
    (
        "dopri5 rtol=1e-4 dt=10ms",
        &[
            "sim.integrator=\"dopri5\"",
            "sim.dt=0.01",
            "sim.rtol=1e-4",
            "sim.atol=1e-6",
        ],
    ),
    (
        "dopri5 rtol=1e-6 dt=10ms",
        &[
            "sim.integrator=\"dopri5\"",
            "sim.dt=0.01",
            "sim.rtol=1e-6",
            "sim.atol=1e-8",
        ],
    ),
    (
        "dopri5 rtol=1e-8 dt=10ms",
        &["sim.integrator=\"dopri5\"", "sim.dt=0.01"],
    ),
    ("dopri5 rtol=1e-8 dt=1ms", &["sim.integrator=\"dopri5\""]),
];

fn load(overrides: &[&str]) -> Scenario {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    match Scenario::load("paper-slope", &overrides) {
        Ok(s) => s,
        Err(e) => panic!("paper-slope {overrides:?}: {e}"),
    }
}

fn bench(c: &mut Criterion) {
    for (label, overrides) in SETTINGS {
        let s = load(overrides);
        let mut sim = Simulation::new(s.config.clone()).expect("valid");
        for _ in 0..s.steps {
            sim.step().expect("finite");
        }
        let work = sim.work();
        println!(
            "{label}: {} grid steps, {} substeps accepted, {} rejected, {} right-hand sides (+{} for the grid's outputs)",
            s.steps, work.accepted, work.rejected, work.evaluations, s.steps
        );
    }
    let mut group = c.benchmark_group("paper-slope 40 s");
    group.sample_size(30);
    for (label, overrides) in SETTINGS {
        let s = load(overrides);
        group.bench_function(format!("{label}: Simulation::step over the run"), |b| {
            b.iter(|| {
                let mut sim = Simulation::new(s.config.clone()).expect("valid");
                for _ in 0..s.steps {
                    sim.step().expect("finite");
                }
                black_box(sim.snapshot())
            })
        });
        let sampling = Sampling::from_hz(100.0, s.config.dt_s).expect("sampling");
        group.bench_function(
            format!("{label}: run() with metrics, 100 Hz samples"),
            |b| {
                b.iter(|| {
                    let summary = run::run(&s, sampling, |snap| -> Result<(), ParamError> {
                        black_box(snap);
                        Ok(())
                    })
                    .expect("run");
                    black_box(summary)
                })
            },
        );
        group.bench_function(
            format!("{label}: run_with::<NoMetrics>(), 100 Hz samples"),
            |b| {
                b.iter(|| {
                    let outcome = run::run_with::<NoMetrics, ParamError>(&s, sampling, |snap| {
                        black_box(snap);
                        Ok(())
                    })
                    .expect("run");
                    black_box(outcome)
                })
            },
        );
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

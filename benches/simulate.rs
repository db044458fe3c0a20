//! Speed of the simulation core: `paper-slope`, 40 s at dt = 1 ms (40,000 RK4 steps, 160,000 evaluations).
//! Target: at least 5,000× real time on one core, i.e. a 40 s run in under 8 ms.

use criterion::{Criterion, criterion_group, criterion_main};
use mecanum_mrac::run::{self, NoMetrics, Sampling};
use mecanum_mrac::scenario::Scenario;
use mecanum_mrac::sim::allocation;
use mecanum_mrac::sim::information::InformationWindow;
use mecanum_mrac::sim::regressor::Regressor;
use mecanum_mrac::sim::{ParamError, Simulation};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let scenario = match Scenario::load("paper-slope", &[]) {
        Ok(s) => s,
        Err(e) => panic!("built-in scenario: {e}"),
    };
    let mut group = c.benchmark_group("paper-slope 40 s at 1 ms");
    group.sample_size(50);
    group.bench_function("Simulation::step x 40000", |b| {
        b.iter(|| {
            let mut sim = Simulation::new(scenario.config.clone()).expect("valid");
            for _ in 0..scenario.steps {
                sim.step().expect("finite");
            }
            black_box(sim.snapshot())
        })
    });
    group.bench_function("run() with metrics, 100 Hz samples", |b| {
        let sampling = Sampling::from_hz(100.0, scenario.config.dt_s).expect("sampling");
        b.iter(|| {
            let mut count = 0_usize;
            let summary = run::run(&scenario, sampling, |s| -> Result<(), ParamError> {
                count += 1;
                black_box(s);
                Ok(())
            })
            .expect("run");
            black_box((summary, count))
        })
    });
    group.bench_function(
        "run_with::<NoMetrics>(), 100 Hz samples (simulate without --metrics)",
        |b| {
            let sampling = Sampling::from_hz(100.0, scenario.config.dt_s).expect("sampling");
            b.iter(|| {
                let mut count = 0_usize;
                let outcome = run::run_with::<NoMetrics, ParamError>(&scenario, sampling, |s| {
                    count += 1;
                    black_box(s);
                    Ok(())
                })
                .expect("run");
                black_box((outcome, count))
            })
        },
    );
    group.finish();
    // Writing a CSV row must cost less than simulating the step between two rows at 1 kHz (dt = 1 ms).
    let mut group = c.benchmark_group("one 1 kHz sample");
    let mut sim = Simulation::new(scenario.config.clone()).expect("valid");
    for _ in 0..2000 {
        sim.step().expect("finite");
    }
    // Two seconds of consecutive 1 kHz rows, written in turn: what `simulate --sample-hz 1000` writes.
    let mut recorded = Vec::new();
    for _ in 0..2000 {
        sim.step().expect("finite");
        recorded.push(sim.snapshot());
    }
    group.bench_function("Simulation::step + snapshot (one step of 1 ms)", |b| {
        b.iter(|| {
            // Back to the start now and then, so that the parabola never runs off to the divergence limits.
            if sim.step_count() > 100_000 {
                sim.reset();
            }
            sim.step().expect("finite");
            black_box(sim.snapshot())
        })
    });
    group.bench_function("csv::RowWriter::write (one row)", |b| {
        let mut rows = mecanum_mrac::output::csv::RowWriter::new();
        let mut out: Vec<u8> = Vec::with_capacity(1 << 20);
        let mut k = 0;
        b.iter(|| {
            if out.len() > (1 << 20) - 1024 {
                out.clear();
            }
            k = (k + 1) % recorded.len();
            rows.write(&mut out, black_box(&recorded[k]))
                .expect("write");
        })
    });
    group.finish();
    // What the diagnostics cost beside a step (goal: ρ and λ_min together at most 10 % of one): ρ is one
    // min-max over c per snapshot; λ_min is one YᵀY update per step and an eigenvalue solve per block.
    let mut group = c.benchmark_group("diagnostics against one step");
    let mut sim = Simulation::new(scenario.config.clone()).expect("valid");
    for _ in 0..2000 {
        sim.step().expect("finite");
    }
    let snapshots: Vec<_> = (0..1000)
        .map(|_| {
            sim.step().expect("finite");
            sim.snapshot()
        })
        .collect();
    group.bench_function("Simulation::step (one step of 1 ms)", |b| {
        b.iter(|| {
            if sim.step_count() > 100_000 {
                sim.reset();
            }
            sim.step().expect("finite")
        })
    });
    group.bench_function("rho: allocation::min_max_peak", |b| {
        // What `Simulation::feasibility` does: the min-max over c of the step's B⁺·F (the controller keeps
        // that split, so ρ multiplies nothing by B⁺ again).
        let forces: Vec<_> = snapshots
            .iter()
            .map(|s| {
                let body_force = sim.model().body_from_wheel() * s.command_n;
                (sim.model().wheel_from_body() * body_force, s.limits_n)
            })
            .collect();
        let mut k = 0;
        b.iter(|| {
            k = next_index(k, forces.len());
            let (u, limits) = &forces[k];
            black_box(allocation::min_max_peak(black_box(u), limits))
        })
    });
    group.bench_function("lambda_min: InformationWindow::push (per step)", |b| {
        // Regressors of a real run, one per step, through a window of 1 ms steps: the eigenvalue solve
        // every 50th push is part of the mean.
        let regressors: Vec<Regressor> = snapshots
            .iter()
            .map(|s| {
                let mut y = Regressor::zeros();
                y[(0, 0)] = s.s.x;
                y[(1, 0)] = s.s.y;
                y[(2, 1)] = s.s.z;
                y[(0, 4)] = s.desired.accel.x + 0.1;
                y[(1, 4)] = s.desired.accel.y + 0.2;
                y[(2, 5)] = s.pose.x;
                y[(2, 6)] = s.pose.y;
                y[(2, 2)] = s.velocity_b.x;
                y[(2, 3)] = s.velocity_b.y;
                y
            })
            .collect();
        let mut window = InformationWindow::new(0.001);
        let mut k = 0;
        b.iter(|| {
            k = next_index(k, regressors.len());
            window.push(black_box(&regressors[k]));
            black_box(window.lambda_min())
        })
    });
    group.finish();
}

/// The index after `k` in a ring of `len`, without the integer division of `%`, which would cost about as
/// much as the diagnostics it cycles through.
fn next_index(k: usize, len: usize) -> usize {
    if k + 1 == len { 0 } else { k + 1 }
}

/// Recordings: `simulate --out run.mcap` of paper-slope (40 s, 100 Hz) beside the same run into a CSV, and
/// opening payload-shift with its second robot in the viewer (simulating both again and checking 8,002
/// samples).
fn recordings(c: &mut Criterion) {
    use mecanum_mrac::simulate::{SimulateOptions, simulate};
    let scenario = match Scenario::load("paper-slope", &[]) {
        Ok(s) => s,
        Err(e) => panic!("built-in scenario: {e}"),
    };
    let dir = tempfile::tempdir().expect("tmp");
    let options = |name: &str| SimulateOptions {
        out: dir.path().join(name),
        metrics: None,
        compare: None,
        sample_hz: 100.0,
    };
    let mut group = c.benchmark_group("recordings");
    group.sample_size(20);
    group.bench_function("simulate paper-slope 40 s into run.csv", |b| {
        let options = options("run.csv");
        b.iter(|| black_box(simulate(&scenario, &options).expect("writes")))
    });
    group.bench_function("simulate paper-slope 40 s into run.mcap", |b| {
        let options = options("run.mcap");
        b.iter(|| black_box(simulate(&scenario, &options).expect("writes")))
    });
    let shift = match Scenario::load("payload-shift", &[]) {
        Ok(s) => s,
        Err(e) => panic!("built-in scenario: {e}"),
    };
    let comparison = shift.comparison(&[]).expect("second robot");
    let mut recorded = options("shift.mcap");
    recorded.compare = Some((comparison, dir.path().join("unused.csv")));
    simulate(&shift, &recorded).expect("writes");
    let run = mecanum_mrac::recording::open(&recorded.out).expect("reads");
    group.bench_function("open payload-shift --compare 40 s in the viewer", |b| {
        b.iter(|| {
            black_box(
                mecanum_mrac::viewer::session::Session::open_run(&run, "shift.mcap")
                    .expect("replays"),
            )
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    // No HTML plots: criterion's plotters needs system fonts, which this project does not rely on.
    config = Criterion::default().without_plots();
    targets = bench, recordings
}
criterion_main!(benches);

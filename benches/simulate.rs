//! Speed of the simulation core: `paper-slope`, 40 s at dt = 1 ms (40,000 RK4 steps, 160,000 evaluations).
//! Target: at least 5,000× real time on one core, i.e. a 40 s run in under 8 ms.

use criterion::{Criterion, criterion_group, criterion_main};
use mecanum_mrac::run::{self, Sampling};
use mecanum_mrac::scenario::Scenario;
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
    group.finish();
}

criterion_group! {
    name = benches;
    // No HTML plots: criterion's plotters needs system fonts, which this project does not rely on.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);

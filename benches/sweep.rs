//! Speed of `sweep`: 64 points of `paper-slope` (K × λ, 8 × 8, 40 s each) with one and two worker threads,
//! alternating over five rounds, in one sitting, beside the cost of one `run()` of the same scenario. Prints points per second,
//! the parallel speed-up and the cost of a point against a single run (goals: speed-up ≥ 1.8× on two cores, a
//! point ≤ run() + 10 %). Run with `cargo bench --bench sweep`.

use mecanum_mrac::run::{self, Sampling};
use mecanum_mrac::scenario::Scenario;
use mecanum_mrac::sim::ParamError;
use mecanum_mrac::sweep::plan::Plan;
use mecanum_mrac::sweep::runner::{SweepOptions, run_sweep};
use mecanum_mrac::sweep::spec::Vary;
use std::hint::black_box;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let varies = vec![
        Vary::parse("controller.k[*]=lin:20:200:8").expect("spec"),
        Vary::parse("controller.lambda[*]=log:0.1:2:8").expect("spec"),
    ];
    let plan = Plan::new("paper-slope", &[], varies, None, false).expect("plan");
    let scenario = Scenario::load("paper-slope", &[]).expect("scenario");
    let sampling = Sampling::from_hz(100.0, scenario.config.dt_s).expect("sampling");
    let single = |n: usize| -> Vec<f64> {
        (0..n)
            .map(|_| {
                let t = Instant::now();
                let summary = run::run(&scenario, sampling, |s| -> Result<(), ParamError> {
                    black_box(s);
                    Ok(())
                })
                .expect("run");
                black_box(summary);
                t.elapsed().as_secs_f64()
            })
            .collect()
    };
    let mut run_s = single(20);
    let mut rates: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    for _round in 0..5 {
        for (k, jobs) in [1_usize, 2].into_iter().enumerate() {
            let dir = tempfile::tempdir().expect("dir");
            let options = SweepOptions {
                plan: plan.clone(),
                metrics: Vec::new(),
                out: dir.path().to_path_buf(),
                jobs,
                shard: None,
                resume: false,
                skip_invalid: false,
            };
            let summary = run_sweep(&options, |_, _| {}).expect("sweep");
            rates[k].push(summary.computed as f64 / summary.wall_s);
        }
        run_s.extend(single(4));
    }
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown".to_string());
    let (r1, r2) = (median(rates[0].clone()), median(rates[1].clone()));
    let run_ms = median(run_s) * 1e3;
    let point_ms = 1e3 / r1;
    println!(
        "processor: {cpu}, {} threads available",
        std::thread::available_parallelism().map_or(0, |n| n.get())
    );
    println!(
        "sweep 64 points, --jobs 1: {r1:.1} points/s (rounds {:?})",
        rates[0]
    );
    println!(
        "sweep 64 points, --jobs 2: {r2:.1} points/s (rounds {:?})",
        rates[1]
    );
    println!("speed-up --jobs 2 / --jobs 1: {:.2}x", r2 / r1);
    println!(
        "one run() of paper-slope (median): {run_ms:.2} ms; one point at --jobs 1: {point_ms:.2} ms ({:+.1} %)",
        (point_ms / run_ms - 1.0) * 100.0
    );
}

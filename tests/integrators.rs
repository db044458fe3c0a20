//! The adaptive integrator (`sim.integrator = "dopri5"`) against the independent tight solutions
//! (`tests/data/*.tight.csv`, DOP853 at rtol 1e-12, 17 digits), its checkpoints, events and determinism, and
//! the scenario fields that choose it.

mod common;

use common::{bin, data_path, read_csv, run_collect, scenario};
use mecanum_mrac::scenario::Scenario;
use mecanum_mrac::sim::{Integrator, Simulation};

/// The largest position error (x, y) over the run at 100 Hz against the tight reference of `name`.
fn position_error_m(name: &str, overrides: &[&str]) -> f64 {
    let text = std::fs::read_to_string(data_path(&format!("{name}.tight.csv"))).expect("reference");
    let (header, rows) = read_csv(&text);
    let col = |n: &str| header.iter().position(|h| h == n).expect("column");
    let (samples, summary) = run_collect(&scenario(name, overrides), 100.0);
    assert!(
        summary.divergence.is_none(),
        "{name} {overrides:?} diverged"
    );
    assert_eq!(samples.len(), rows.len());
    samples
        .iter()
        .zip(&rows)
        .map(|(s, row)| {
            assert!((s.t_s - row[col("t")]).abs() < 1e-9);
            (s.pose[0] - row[col("x")])
                .abs()
                .max((s.pose[1] - row[col("y")]).abs())
        })
        .fold(0.0, f64::max)
}

const DOPRI5: &str = "sim.integrator=\"dopri5\"";

#[test]
fn dopri5_meets_the_tight_references_and_tightening_pays() {
    // (scenario, RK4 at 1 ms, dopri5 at rtol 1e-5 (atol 1e-7), 1e-8, 1e-11): the largest errors allowed, m,
    // about twice what was measured (2026-12-24: paper-flat 1.4e-13, 5.6e-7, 5.3e-10, 8.1e-13; paper-slope
    // 1.2e-8, 2.8e-7, 4.0e-10, 8.3e-13; push-recovery 1.2e-8, 3.0e-7, 1.5e-9, 1.4e-12; identify-slope, 120 s,
    // 4.2e-13, 1.1e-7, 1.8e-10, 2.2e-13).
    let cases = [
        ("paper-flat", 3e-13, 1.2e-6, 1.5e-9, 2e-12),
        ("paper-slope", 3e-8, 6e-7, 1e-9, 2e-12),
        ("push-recovery", 3e-8, 6e-7, 4e-9, 3e-12),
        ("identify-slope", 1e-12, 3e-7, 5e-10, 1e-12),
    ];
    for (name, rk4_max, loose_max, default_max, tight_max) in cases {
        let rk4 = position_error_m(name, &[]);
        let loose = position_error_m(
            name,
            &[DOPRI5, "sim.dt=0.01", "sim.rtol=1e-5", "sim.atol=1e-7"],
        );
        let default = position_error_m(name, &[DOPRI5, "sim.dt=0.01"]);
        let tight = position_error_m(
            name,
            &[DOPRI5, "sim.dt=0.01", "sim.rtol=1e-11", "sim.atol=1e-13"],
        );
        eprintln!(
            "{name}: rk4 1 ms {rk4:e} m; dopri5 rtol 1e-5 {loose:e}, 1e-8 {default:e}, 1e-11 {tight:e}"
        );
        assert!(rk4 < rk4_max, "{name} rk4 {rk4:e}");
        assert!(loose < loose_max, "{name} loose {loose:e}");
        assert!(default < default_max, "{name} default {default:e}");
        assert!(tight < tight_max, "{name} tight {tight:e}");
        assert!(
            tight < default / 10.0 && default < loose / 10.0,
            "{name}: {loose:e} -> {default:e} -> {tight:e}"
        );
    }
}

#[test]
fn a_dopri5_checkpoint_continues_bit_for_bit_through_events_and_saturation() {
    // push-recovery: the paper's slope (wheels saturate early), a push at 20 s.
    let s = scenario("push-recovery", &[DOPRI5, "sim.dt=0.01"]);
    let steps = 4000_u64;
    let mut straight = Simulation::new(s.config.clone()).expect("valid");
    assert!(matches!(straight.integrator(), Integrator::Dopri5 { .. }));
    let mut states = Vec::new();
    for _ in 0..steps {
        straight.step().expect("finite");
        states.push(*straight.state());
    }
    let work = straight.work();
    assert!(
        work.accepted < steps,
        "substeps longer than the 10 ms grid: {work:?}"
    );
    // Checkpoints early, in the saturated start, just before, at and after the push, and late.
    for at in [3_u64, 57, 1999, 2000, 2001, 3333] {
        let mut sim = Simulation::new(s.config.clone()).expect("valid");
        for _ in 0..at {
            sim.step().expect("finite");
        }
        let checkpoint = sim.checkpoint();
        let (plant, controller) = (sim.model().params().clone(), sim.controller().clone());
        for _ in at..at + 500 {
            sim.step().expect("finite");
        }
        sim.restore(&checkpoint, plant, controller)
            .expect("restore");
        for k in at..steps {
            sim.step().expect("finite");
            assert_eq!(
                *sim.state(),
                states[k as usize],
                "restored at step {at}, differs at step {}",
                k + 1
            );
        }
    }
}

#[test]
fn dopri5_agrees_with_rk4_across_a_push() {
    // The push at 20 s: both integrators apply it at its time; a fine RK4 and a tight Dormand–Prince agree.
    let fine = scenario("push-recovery", &["sim.dt=0.00025"]);
    let tight = scenario(
        "push-recovery",
        &[DOPRI5, "sim.rtol=1e-11", "sim.atol=1e-13"],
    );
    let (a, _) = run_collect(&fine, 100.0);
    let (b, _) = run_collect(&tight, 100.0);
    assert_eq!(a.len(), b.len());
    let worst = a
        .iter()
        .zip(&b)
        .map(|(p, q)| (p.pose - q.pose).abs().max())
        .fold(0.0, f64::max);
    assert!(worst < 1e-7, "largest pose difference {worst:e}");
}

#[test]
fn the_integrator_fields_are_checked_and_stored_resolved() {
    let refused = |overrides: &[&str]| {
        let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        match Scenario::load("paper-slope", &overrides) {
            Ok(_) => panic!("{overrides:?} accepted"),
            Err(e) => e.to_string(),
        }
    };
    let e = refused(&["sim.rtol=1e-6"]);
    assert!(
        e.contains("sim.rtol") && e.contains("dopri5"),
        "rtol without dopri5: {e}"
    );
    let e = refused(&[DOPRI5, "sim.rtol=0"]);
    assert!(e.contains("sim.rtol = 0") && e.contains("1e-14"), "{e}");
    let e = refused(&[DOPRI5, "sim.atol=0.5"]);
    assert!(e.contains("sim.atol = 0.5") && e.contains("1e-2"), "{e}");
    let e = refused(&["sim.integrator=\"euler\""]);
    assert!(
        e.contains("sim.integrator") && e.contains("rk4") && e.contains("dopri5"),
        "{e}"
    );
    // A dopri5 scenario is written with the tolerances it ran with; an rk4 one without the field at all,
    // so that what was written before is written the same.
    let text = scenario("paper-slope", &[DOPRI5]).to_toml().expect("toml");
    assert!(
        text.contains("integrator = \"dopri5\"")
            && text.contains("\nrtol = ")
            && text.contains("\natol = "),
        "{text}"
    );
    let back = Scenario::from_toml("back", "back", &text, &[]).expect("reads back");
    assert_eq!(
        back.config.integrator,
        Integrator::Dopri5 {
            rtol: 1e-8,
            atol: 1e-10
        }
    );
    let rk4 = scenario("paper-slope", &[]).to_toml().expect("toml");
    assert!(
        !rk4.contains("integrator") && !rk4.contains("rtol"),
        "{rk4}"
    );
}

#[test]
fn a_dopri5_sweep_is_the_same_bytes_on_one_job_and_two() {
    let dir = tempfile::tempdir().expect("tempdir");
    let run = |jobs: &str| {
        let out = dir.path().join(format!("jobs{jobs}"));
        let output = bin()
            .args([
                "sweep",
                "-s",
                "paper-slope",
                "--set",
                DOPRI5,
                "--set",
                "sim.dt=0.01",
                "--set",
                "sim.duration=10",
                "--vary",
                "controller.k[*]=lin:40:100:4",
                "--jobs",
                jobs,
                "--out",
            ])
            .arg(&out)
            .output()
            .expect("runs");
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        std::fs::read(out.join("sweep.csv")).expect("sweep.csv")
    };
    assert_eq!(run("1"), run("2"));
}

#[test]
fn the_viewers_timeline_continues_a_dopri5_run_bit_for_bit() {
    use mecanum_mrac::viewer::timeline::Timeline;
    let s = scenario("push-recovery", &[DOPRI5, "sim.dt=0.01"]);
    let mut robot = Simulation::new(s.config.clone()).expect("valid");
    let mut second = Simulation::new(s.config.clone()).expect("valid");
    let mut timeline = Timeline::new(s.config.dt_s);
    let mut states = Vec::new();
    for _ in 0..4000 {
        robot.step().expect("finite");
        second.step().expect("finite");
        timeline.record(&robot, Some(&second));
        states.push(*robot.state());
    }
    assert_eq!(timeline.len(), 4000);
    for index in [10_usize, 1998, 1999, 2000, 3210] {
        let (mut r, mut q) = (robot.clone(), second.clone());
        timeline
            .restore(index, &mut r, Some(&mut q))
            .expect("restore");
        assert_eq!(*r.state(), states[index]);
        for (k, expected) in states.iter().enumerate().skip(index + 1) {
            r.step().expect("finite");
            q.step().expect("finite");
            assert_eq!(r.state(), expected, "from moment {index}, step {}", k + 1);
            assert_eq!(q.state(), expected, "the second robot, from moment {index}");
        }
    }
}

#[test]
fn dopri5_on_a_10_ms_grid_locates_settling_and_saturation_as_the_reference_does() {
    // The reference's times are on its 1 ms samples; counted in 10 ms steps ours would be up to 10 ms off.
    for name in ["paper-flat", "paper-slope"] {
        let text = std::fs::read_to_string(data_path(&format!("{name}.metrics.json")))
            .expect("reference metrics");
        let reference: serde_json::Value = serde_json::from_str(&text).expect("json");
        let (_, summary) = run_collect(&scenario(name, &[DOPRI5, "sim.dt=0.01"]), 100.0);
        let settle = serde_json::to_value(&summary.metrics.settle_time_s).expect("json");
        for key in ["x_5cm", "x_1cm", "y_5cm", "y_1cm", "phi_0.01rad"] {
            match (
                settle[key].as_f64(),
                reference["settle_time_s"][key].as_f64(),
            ) {
                (Some(a), Some(b)) => assert!((a - b).abs() <= 0.0015, "{name} {key}: {a} vs {b}"),
                (None, None) => {}
                (a, b) => panic!("{name} {key}: {a:?} vs {b:?}"),
            }
        }
        for (i, wheel) in summary.metrics.wheels.iter().enumerate() {
            let theirs = reference["wheels"][format!("wheel{}", i + 1)]["saturated_duration_s"]
                .as_f64()
                .expect("saturated_duration_s");
            assert!(
                (wheel.saturated_s - theirs).abs() <= 0.0015,
                "{name} wheel {}: saturated {} s vs {theirs} s",
                i + 1,
                wheel.saturated_s
            );
        }
    }
}

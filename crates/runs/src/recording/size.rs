//! How many bytes a recording of a run will hold, predicted before it runs: an upper bound on what its
//! readers decompress and count (`recording::limits`), so that `simulate --out run.mcap` refuses a run whose
//! recording no reader would open. Each message kind is encoded once at its largest (every number non-zero,
//! every arrow and label present); the trail is bounded by the writer's budget for it.

use super::sample::RobotSample;
use super::scene::{self, RobotFrames};
use super::write::{TRAIL_MAX_POINTS, TRAIL_POINT_BYTES, TRAIL_POINT_BYTES_PER_S};
use foxglove::Encode;
use foxglove::schemas::{FrameTransforms, Log, SceneUpdate};
use mecanum_core::run::Sampling;
use mecanum_core::scenario::Scenario;
use mecanum_core::sim::{ParamError, Simulation, Snapshot};
use mecanum_scene::scene::DEFAULT_FORCE_SCALE_N_PER_M;
use mecanum_scene::world::PATH_SAMPLES_PER_S;

/// A message record's frame and header (opcode, length, channel, sequence, log and publish time).
const MESSAGE_RECORD_BYTES: u64 = 1 + 8 + 2 + 4 + 8 + 8;
/// A message's entry in its chunk's message index (time and offset).
const MESSAGE_INDEX_BYTES: u64 = 16;
/// What a chunk adds besides its messages: its header, its message index records' frames and its entry in
/// the summary's chunk index (generously; a chunk holds about 1 MiB).
const CHUNK_OVERHEAD_BYTES: u64 = 1024;
/// The records a chunk holds before the writer starts the next.
const CHUNK_BYTES: u64 = 1 << 20;
/// Fixed parts: header, footer, data end, statistics, summary offsets, metadata.
const FIXED_BYTES: u64 = 16 << 10;

fn encoded_len(message: &impl Encode) -> u64 {
    let mut buf = Vec::new();
    // Encoding into a growing vector does not fail; an error would only shorten the estimate's base.
    let _ = message.encode(&mut buf);
    buf.len() as u64
}

fn schema_len<T: Encode>() -> u64 {
    T::get_schema().map_or(0, |s| {
        (s.name.len() + s.encoding.len() + s.data.len()) as u64 + 64
    })
}

/// A snapshot whose messages are as long as any of the run's: every number non-zero, all four force arrows,
/// the estimated CoG shown, a time whose nanoseconds take the most bytes.
fn largest_snapshot(scenario: &Scenario) -> Result<Snapshot, ParamError> {
    let mut s = Simulation::new(scenario.config.clone())?.snapshot();
    s.t_s = scenario.duration_s.floor() + 0.987_654_321;
    let busy = |v: f64| -123.456_789 - v.abs();
    s.pose = s.pose.map(busy);
    s.velocity_b = s.velocity_b.map(busy);
    s.desired.pose = s.desired.pose.map(busy);
    s.command_n = s.command_n.map(|_| 987.654_321);
    s.applied_n = s.applied_n.map(|_| -876.543_21);
    s.limits_n = s.limits_n.map(|_| 1_234.567_89);
    // m̂ large, and m̂·x_g, m̂·y_g placing the estimated CoG on the deck, so that its marker is drawn.
    s.theta_hat = s.theta_hat.map(|_| 23.456_789);
    s.theta_hat[2] = 0.012_345_678 * s.theta_hat[0];
    s.theta_hat[3] = -0.012_345_678 * s.theta_hat[0];
    s.lyapunov = 345.678_9;
    s.rho = 0.456_789;
    s.info_min = 0.012_345;
    Ok(s)
}

/// The bytes one robot's messages take over the run: frames, scene and sample at every sample, the trail,
/// its events.
fn robot_bytes(
    scenario: &Scenario,
    sampling: Sampling,
    frames: RobotFrames,
) -> Result<u64, ParamError> {
    let s = largest_snapshot(scenario)?;
    let mut plant = scenario.config.plant.clone();
    // An event may tilt a flat plane: the frames then carry a rotation.
    if plant.slope_rad == 0.0 {
        plant.slope_rad = 0.1;
    }
    let per_message = MESSAGE_RECORD_BYTES + MESSAGE_INDEX_BYTES;
    let per_sample = encoded_len(&scene::transforms(frames, &s, &plant))
        + encoded_len(&scene::robot_scene(
            frames,
            &s,
            &plant,
            f64::from(DEFAULT_FORCE_SCALE_N_PER_M),
            scene::DECK_COLORS[0],
        ))
        + encoded_len(&RobotSample::from_values(&mecanum_core::csv::row_values(
            &s,
        )))
        + 3 * per_message;
    let samples = scenario.steps / sampling.steps_per_sample + 1;
    // Trail messages: at most 10 a second (and one at the end), their points within the writer's budget, and
    // the last one at its largest beyond it.
    let trail_messages = (scenario.duration_s * 10.0).ceil() as u64 + 2;
    let empty_trail = encoded_len(&scene::trail_scene(frames, s.t_s, &[])) + per_message + 8;
    let trail_points = (TRAIL_POINT_BYTES_PER_S * scenario.duration_s).ceil() as u64
        + (TRAIL_MAX_POINTS as f64 * TRAIL_POINT_BYTES) as u64;
    // Each event's log message (its label and a frame), and a divergence's.
    let events: u64 = scenario
        .config
        .events
        .iter()
        .enumerate()
        .map(|(i, e)| e.name(i).len() as u64 + 64 + per_message)
        .sum::<u64>()
        + 1024;
    Ok(samples * per_sample + trail_messages * empty_trail + trail_points + events)
}

/// An upper bound on the bytes of records (once decompressed) of a recording of `scenario` sampled by
/// `sampling`, with the second robot `compare` if there is one.
///
/// # Errors
/// A scenario that does not start a simulation (not expected: it was validated).
pub fn predicted_bytes(
    scenario: &Scenario,
    sampling: Sampling,
    compare: Option<(&Scenario, Sampling)>,
) -> Result<u64, ParamError> {
    let mut bytes = robot_bytes(scenario, sampling, scene::ROBOT)?;
    if let Some((second, second_sampling)) = compare {
        bytes += robot_bytes(second, second_sampling, scene::COMPARE)?;
    }
    // The static scene: the whole reference path at 20 Hz and the ramp.
    bytes += ((scenario.duration_s * PATH_SAMPLES_PER_S).ceil() as u64 + 2)
        * TRAIL_POINT_BYTES as u64
        + 2048;
    // Attachments: the scenarios and the metrics (which grow with the events a run fired).
    let toml_len = |s: &Scenario| s.to_toml().map_or(1 << 20, |t| t.len() as u64);
    bytes += toml_len(scenario) + compare.map_or(0, |(c, _)| toml_len(c));
    bytes += (64 << 10) + 256 * scenario.config.events.len() as u64;
    // Schemas and channels, written once in the data section and once in the summary.
    bytes += 2
        * (schema_len::<SceneUpdate>()
            + schema_len::<FrameTransforms>()
            + schema_len::<Log>()
            + schema_len::<RobotSample>()
            + 12 * 128);
    Ok(bytes + (bytes / CHUNK_BYTES + 1) * CHUNK_OVERHEAD_BYTES + FIXED_BYTES)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_snapshot_draws_every_part_a_sample_can_have() {
        for name in ["paper-flat", "paper-slope", "heavy-payload"] {
            let scenario = Scenario::load(name, &[]).expect("built-in");
            let s = largest_snapshot(&scenario).expect("starts");
            let plant = &scenario.config.plant;
            assert!(
                s.estimated_cog_m(plant.half_width_m, plant.half_length_m)
                    .is_some(),
                "{name}: the estimated CoG is drawn"
            );
            let update = scene::robot_scene(
                scene::ROBOT,
                &s,
                plant,
                f64::from(DEFAULT_FORCE_SCALE_N_PER_M),
                scene::DECK_COLORS[0],
            );
            let arrows: usize = update.entities.iter().map(|e| e.arrows.len()).sum();
            let spheres: usize = update.entities.iter().map(|e| e.spheres.len()).sum();
            assert_eq!((arrows, spheres), (4, 2), "{name}");
        }
    }
}

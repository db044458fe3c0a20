"""Recordings (``simulate --out run.mcap``) read back with the official MCAP reader and Rerun's MCAP loader: every
channel decodes against its schema, the samples are the CSV's rows at their simulated times, the attachments are
the scenario (which runs again to the same bytes) and the metrics."""

import json
import math
import pathlib
import subprocess
import sys

import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from conftest import read_csv

ROBOTS = ["robot", "compare"]
PER_SAMPLE = {"transforms": "foxglove.FrameTransforms", "scene": "foxglove.SceneUpdate",
              "sample": "robotsample.RobotSample"}


@pytest.fixture(scope="module")
def recorded(cli, tmp_path_factory):
    """payload-shift (an event at 15 s) for 20 s with its second robot: as a recording, and as CSVs + metrics."""
    d = tmp_path_factory.mktemp("recording")
    common = ["simulate", "-s", "payload-shift", "--set", "sim.duration=20", "--compare"]
    cli(*common, "--out", d / "run.mcap")
    cli(*common, "--out", d / "robot.csv", "--compare-out", d / "compare.csv", "--metrics", d / "run.json")
    return d


def read(path):
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        messages = [(channel.topic, schema.name, message, decoded)
                    for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=True)]
        attachments = {a.name: (a.media_type, a.data) for a in reader.iter_attachments()}
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
    return summary, messages, attachments, metadata


def test_every_channel_decodes_and_counts_equal_the_samples(recorded):
    summary, messages, _, _ = read(recorded / "run.mcap")
    schemas = {c.topic: summary.schemas[c.schema_id] for c in summary.channels.values()}
    assert all(s.encoding == "protobuf" for s in schemas.values())
    counts = {}
    for topic, schema, _, decoded in messages:
        assert decoded is not None, topic
        counts[topic] = counts.get(topic, 0) + 1
    rows = len(read_csv(recorded / "robot.csv")["t"])
    assert rows == 2001
    for robot in ROBOTS:
        for leaf, schema in PER_SAMPLE.items():
            topic = f"/{robot}/{leaf}"
            assert schemas[topic].name == schema
            assert counts[topic] == rows, topic
        # The trail ten times a simulated second, at t = 0, 0.1, …, 20 s (a short one: a long trail is sent less
        # often, its points at most 16 KiB per simulated second).
        assert counts[f"/{robot}/trail"] == 201
    assert counts["/scene/static"] == 1
    assert schemas["/events"].name == "foxglove.Log"
    assert summary.statistics.message_count == len(messages)


def test_samples_are_the_csv_rows_at_their_simulated_times(recorded):
    _, messages, _, _ = read(recorded / "run.mcap")
    for robot in ROBOTS:
        csv = read_csv(recorded / f"{robot}.csv")
        samples = [(m, d) for topic, _, m, d in messages if topic == f"/{robot}/sample"]
        for k, (message, decoded) in enumerate(samples):
            t = csv["t"][k]
            assert message.log_time == round(t * 1e9)
            for name, values in csv.items():
                got, want = getattr(decoded, name), values[k]
                assert got == want or (math.isnan(got) and math.isnan(want)), (robot, name, t)


def test_frames_carry_the_slope_and_the_pose(recorded):
    _, messages, attachments, _ = read(recorded / "run.mcap")
    slope = float(next(line.split("=")[1] for line in attachments["scenario.toml"][1].decode().splitlines()
                       if line.startswith("slope")))
    csv = read_csv(recorded / "robot.csv")
    transforms = [d for topic, _, _, d in messages if topic == "/robot/transforms"]
    for k in range(0, len(transforms), 97):
        world_plane, plane_body = transforms[k].transforms
        assert (world_plane.parent_frame_id, world_plane.child_frame_id) == ("world", "plane")
        assert (plane_body.parent_frame_id, plane_body.child_frame_id) == ("plane", "body")
        assert math.isclose(2 * math.atan2(world_plane.rotation.x, world_plane.rotation.w), slope, abs_tol=1e-12)
        assert math.isclose(plane_body.translation.x, csv["x"][k], abs_tol=1e-12)
        assert math.isclose(plane_body.translation.y, csv["y"][k], abs_tol=1e-12)
        phi = 2 * math.atan2(plane_body.rotation.z, plane_body.rotation.w)
        assert math.isclose(math.remainder(phi - csv["phi"][k], math.tau), 0, abs_tol=1e-12)


def test_events_are_logged_at_their_instant(recorded):
    _, messages, _, _ = read(recorded / "run.mcap")
    events = [(m.log_time, d) for topic, _, m, d in messages if topic == "/events"]
    assert [(t, d.name) for t, d in events] == [(15_000_000_000, "robot"), (15_000_000_000, "compare")]
    assert all("payload shifts" in d.message and d.timestamp.seconds == 15 for _, d in events)


def test_attachments_are_the_metrics_and_a_scenario_that_runs_again(cli, recorded):
    _, _, attachments, metadata = read(recorded / "run.mcap")
    assert set(attachments) == {"scenario.toml", "compare.toml", "metrics.json"}
    media, metrics = attachments["metrics.json"]
    assert media == "application/json"
    assert metrics == (recorded / "run.json").read_bytes()
    assert json.loads(metrics)["scenario"] == "payload-shift"
    media, scenario = attachments["scenario.toml"]
    assert media == "application/toml"
    (recorded / "attached.toml").write_bytes(scenario)
    cli("simulate", "-s", recorded / "attached.toml", "--out", recorded / "again.csv")
    assert (recorded / "again.csv").read_bytes() == (recorded / "robot.csv").read_bytes()
    assert metadata["mecanum-mrac"]["scenario"] == "payload-shift"
    assert metadata["mecanum-mrac"]["sample_hz"] == "100"


def test_force_arrows_turn_red_on_a_saturated_wheel(cli, tmp_path):
    # icy-slope: wheel 3 (rear left) stays at its friction limit almost throughout.
    cli("simulate", "-s", "icy-slope", "--set", "sim.duration=4", "--out", tmp_path / "icy.mcap")
    cli("simulate", "-s", "icy-slope", "--set", "sim.duration=4", "--out", tmp_path / "icy.csv")
    _, messages, attachments, _ = read(tmp_path / "icy.mcap")
    csv = read_csv(tmp_path / "icy.csv")
    scenes = [d for topic, _, _, d in messages if topic == "/robot/scene"]
    text = attachments["scenario.toml"][1].decode()
    half_width = float(next(line.split("=")[1] for line in text.splitlines() if line.startswith("half_width")))
    saturated = [k for k in range(len(scenes)) if abs(csv["us3"][k]) >= 0.999 * csv["n3"][k] > 0]
    assert len(saturated) > len(scenes) // 2
    for k in saturated:
        forces = next(e for e in scenes[k].entities if e.id == "robot/forces")
        arrow = next(a for a in forces.arrows if a.pose.position.x < 0 and a.pose.position.y < 0)
        assert math.isclose(arrow.pose.position.x, -half_width)
        assert (arrow.color.r, arrow.color.g) == pytest.approx((225 / 255, 30 / 255), abs=1e-9), csv["t"][k]


def rerun(*args):
    binary = pathlib.Path(sys.executable).parent / "rerun"
    return subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True, timeout=300,
                          env={"RERUN_ANALYTICS": "false", "PATH": "/usr/bin:/bin", "HOME": "/tmp"})


def test_rerun_loads_every_channel(recorded):
    checked = rerun("mcap", "check", recorded / "run.mcap")
    assert checked.returncode == 0, checked.stderr
    summary, _, _, _ = read(recorded / "run.mcap")
    lines = checked.stdout.splitlines()
    for channel in summary.channels.values():
        row = next((line.split() for line in lines if channel.topic in line.split()), None)
        assert row is not None and row[0] == "ok", (channel.topic, checked.stdout)
    converted = rerun("mcap", "convert", recorded / "run.mcap", "-o", recorded / "run.rrd")
    assert converted.returncode == 0, converted.stderr
    verified = rerun("rrd", "verify", recorded / "run.rrd")
    assert verified.returncode == 0, verified.stderr + verified.stdout

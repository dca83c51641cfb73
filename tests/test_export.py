"""The ROS 2 trajectory_msgs/JointTrajectory export (.yaml) next to CSV, JSON and NPZ."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import yaml

import pathpacer as pp
from pathpacer.cli import main
from pathpacer.export import joint_trajectory_message, split_time

WAYPOINTS = np.array([[0.2, -0.5], [0.8, 0.3], [1.4, 0.9]])
POINT_FIELDS = ["positions", "velocities", "accelerations", "effort", "time_from_start"]


@pytest.fixture(scope="module")
def result():
    robot = pp.robots.planar2()
    path = pp.JointPath.from_waypoints(WAYPOINTS, joint_names=list(robot.joint_names))
    return pp.plan(path, robot=robot, grid=40)


@pytest.fixture(scope="module")
def samples(result):
    return result.sample(1 / 250)                # 250 Hz: the duration is no multiple of 4 ms


def test_split_time_gives_whole_seconds_and_nanoseconds_rounded_to_1_ns():
    sec, nanosec = split_time([0.0, 1.5, 2.0000000004, 0.0009999999996, 3.999999999999])
    assert sec.tolist() == [0, 1, 2, 0, 4]
    assert nanosec.tolist() == [0, 500_000_000, 0, 1_000_000, 0]


def test_ros_document_round_trips_through_safe_load_with_exactly_the_message_fields(samples, tmp_path):
    file = samples.save(tmp_path / "trajectory.yaml", frame_id="base_link", with_effort=True)
    document = yaml.safe_load(file.read_text())
    assert list(document) == ["header", "joint_names", "points"]
    assert document["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": "base_link"}
    assert document["joint_names"] == list(samples.joint_names) == ["joint_1", "joint_2"]
    assert len(document["points"]) == samples.t.size
    assert all(list(point) == POINT_FIELDS for point in document["points"])
    for field, array in (("positions", samples.q), ("velocities", samples.qd), ("accelerations", samples.qdd),
                         ("effort", samples.tau)):
        np.testing.assert_array_equal(np.array([p[field] for p in document["points"]]), array)  # full precision


def test_time_from_start_reproduces_t_to_1_ns_and_the_last_point_is_exactly_the_duration(result, samples,
                                                                                        tmp_path):
    document = yaml.safe_load(samples.save(tmp_path / "t.yaml").read_text())
    times = [p["time_from_start"] for p in document["points"]]
    assert all(isinstance(t["sec"], int) and isinstance(t["nanosec"], int) and 0 <= t["nanosec"] < 10**9
               for t in times)
    nanoseconds = np.array([t["sec"] * 10**9 + t["nanosec"] for t in times])
    np.testing.assert_array_less(np.abs(nanoseconds - samples.t * 1e9), 0.5 + 1e-6)
    assert nanoseconds[-1] == round(result.duration_s * 1e9)
    assert samples.t[-1] == result.duration_s
    np.testing.assert_array_equal(nanoseconds[:-1], 4_000_000 * np.arange(nanoseconds.size - 1))  # every 4 ms


def test_a_ros_document_loads_back_as_samples_that_check_passes(samples, tmp_path, capsys):
    file = samples.save(tmp_path / "t.yaml", with_effort=True)
    loaded = pp.SampledTrajectory.load(file)
    np.testing.assert_array_equal(loaded.q, samples.q)
    np.testing.assert_array_equal(loaded.tau, samples.tau)
    np.testing.assert_allclose(loaded.t, samples.t, rtol=0, atol=1e-9)
    assert loaded.qddd is None and np.isnan(loaded.s).all()          # not in the message
    assert main(["check", str(file), "--robot", "planar2"]) == 0
    assert "check passed" in capsys.readouterr().out


def test_without_a_robot_effort_is_empty_and_joint_names_default_to_joint_i():
    path = pp.JointPath.from_waypoints(WAYPOINTS)
    samples = pp.plan(path, pp.Limits(velocity=2.0, acceleration=10.0), grid=20).sample(0.01)
    message = joint_trajectory_message(samples)
    assert message["joint_names"] == ["joint_1", "joint_2"]
    assert all(point["effort"] == [] for point in message["points"])
    assert message["header"]["frame_id"] == ""


def test_effort_is_written_only_when_asked_for(samples, tmp_path):
    plain = yaml.safe_load(samples.save(tmp_path / "plain.yaml").read_text())
    assert all(point["effort"] == [] for point in plain["points"])      # what a position/velocity controller takes
    assert pp.SampledTrajectory.load(tmp_path / "plain.yaml").tau is None


@pytest.mark.parametrize("suffix", [".csv", ".json", ".npz", ".yaml"])
def test_every_format_keeps_positions_and_the_end_time(samples, tmp_path, suffix):
    loaded = pp.SampledTrajectory.load(samples.save(tmp_path / f"t{suffix}"))
    np.testing.assert_array_equal(loaded.q, samples.q)
    assert loaded.t[-1] == pytest.approx(samples.t[-1], abs=1e-9)


def test_an_unknown_extension_names_the_formats(samples, tmp_path):
    with pytest.raises(pp.InvalidInput, match=r"\.csv, \.json, \.npz, \.yaml"):
        samples.save(tmp_path / "t.txt")


# ------------------------------------------------------------------------------------------- other tools' files

def write(folder, name, header, table, comment=""):
    file = folder / name
    with open(file, "w") as handle:
        handle.write(comment + ",".join(header) + "\n")
        np.savetxt(handle, table, delimiter=",", fmt="%.12g")
    return file


@pytest.mark.parametrize("header_of, with_qd, with_qdd", [
    (lambda names: ["time"] + [n for n in names], False, False),                     # time + joint names
    (lambda names: ["t"] + [f"q{j + 1}" for j in range(len(names))] + [f"qd{j + 1}" for j in range(len(names))],
     True, False),
    (lambda names: ["time_from_start"] + [f"{n}_pos" for n in names] + [f"{n}_vel" for n in names]
     + [f"{n}_acc" for n in names], True, True),
    (lambda names: ["timestamp"] + [f"/arm/{n}/position" for n in names] + [f"/arm/{n}/velocity" for n in names],
     True, False)])
def test_other_tools_csv_shapes_are_read_and_what_they_lack_is_derived(samples, tmp_path, header_of, with_qd, with_qdd,
                                                                       capsys):
    names = list(samples.joint_names)
    columns = [samples.t, samples.q] + ([samples.qd] if with_qd else []) + ([samples.qdd] if with_qdd else [])
    file = write(tmp_path, "log.csv", header_of(names), np.column_stack(columns), comment="# a log\n")
    loaded = pp.SampledTrajectory.load(file)
    np.testing.assert_allclose(loaded.t, samples.t, atol=1e-11)
    np.testing.assert_allclose(loaded.q, samples.q, atol=1e-11)
    assert loaded.derived == tuple(f for f, given in (("qd", with_qd), ("qdd", with_qdd)) if not given)
    assert np.isnan(loaded.s).all() and loaded.tau is None
    if not with_qd:       # derived by second-order differences at 250 Hz: close to the planned velocity
        assert np.max(np.abs(loaded.qd - samples.qd)) < 0.02 * np.max(np.abs(samples.qd))
    code = main(["check", str(file), "--robot", "planar2"])
    out = capsys.readouterr().out
    assert code in (0, 1) and "torque" in out and ("not checked" in out) == (not with_qd)


@pytest.mark.parametrize("header, rows, words", [
    (["q_1", "q_2"], [[0, 1]], ["the first column 'q_1' is not a time column"]),
    (["t", "x", "y"], [[0, 1, 2], [1, 2, 3], [2, 3, 4]], []),             # plain names: positions
    (["t", "q_1", "qd_1", "qd_2"], [[0, 1, 2, 3]], ["2 qd columns but 1 position columns"]),
    (["t", "q_1", "q_2"], [[0, 1]], ["2 values per row, but the header names 3 columns"]),
    (["t", "q_1"], [[0, float("nan")], [1, 1], [2, 2]], ["sample 1, column 2 is nan"])])
def test_a_csv_that_cannot_be_a_trajectory_says_why(tmp_path, header, rows, words):
    file = tmp_path / "x.csv"
    file.write_text(",".join(header) + "\n" + "\n".join(",".join(map(str, r)) for r in rows) + "\n")
    if not words:
        assert pp.SampledTrajectory.load(file).joint_names == ("x", "y")
        return
    with pytest.raises(pp.InvalidInput) as caught:
        pp.SampledTrajectory.load(file)
    for word in words:
        assert word in str(caught.value)


def test_check_puts_columns_named_in_another_order_into_the_robots_order(samples, tmp_path, capsys):
    swapped = dataclasses.replace(samples, joint_names=("joint_2", "joint_1"),
                                  **{f: getattr(samples, f)[:, ::-1] for f in ("q", "qd", "qdd", "qddd", "tau")})
    file = swapped.save(tmp_path / "swapped.csv")
    assert main(["check", str(file), "--robot", "planar2"]) == 0
    assert "another order" in capsys.readouterr().err
    from pathpacer.inputs import load_trajectory
    np.testing.assert_array_equal(load_trajectory(file, pp.robots.planar2()).q, samples.q)

"""Sampling at a controller's rate and the exports: exact samples, exact end, round trips."""

import dataclasses

import numpy as np
import pytest
from paths import RACER3_WAYPOINTS

import pathpacer as pp


@pytest.fixture(scope="module")
def result():
    return pp.plan(pp.JointPath.from_waypoints(RACER3_WAYPOINTS), robot=pp.robots.racer3(), grid=100)


def test_samples_are_evenly_spaced_and_the_last_lands_on_the_end(result):
    samples = result.sample(0.004)
    assert samples.t[0] == 0.0 and samples.t[-1] == result.duration_s
    assert np.allclose(np.diff(samples.t[:-1]), 0.004)
    assert 0 < samples.t[-1] - samples.t[-2] <= 0.004 + 1e-12
    assert samples.s[0] == 0.0 and samples.s[-1] == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(samples.q[-1], RACER3_WAYPOINTS[-1], atol=1e-9)


def test_velocity_and_acceleration_are_the_derivatives_of_the_sampled_positions(result):
    dt = 1e-4
    samples = result.sample(dt)
    central_qd = (samples.q[2:-1] - samples.q[:-3]) / (2 * dt)
    # where s̈ jumps (at a node) a central difference is off by up to dt·|Δq̈|/4; elsewhere by O(dt²)
    np.testing.assert_allclose(central_qd, samples.qd[1:-2], atol=dt * np.abs(samples.qdd).max())
    central_qdd = (samples.qd[2:-1] - samples.qd[:-3]) / (2 * dt)
    smooth = np.abs(central_qdd - samples.qdd[1:-2]).max(axis=1) < 1e-2 * np.abs(samples.qdd).max()
    assert smooth.mean() > 0.97, "qdd is the derivative of qd except at the few node crossings where s̈ jumps"


def test_duration_is_the_exact_time_integral_of_the_profile(result):
    # t_T = ∫ ds / √z, with z linear on each interval: Σ 2Δ / (√z_k + √z_k+1), also = Σ of sampled dt
    grid, z = result.grid, result.z
    exact = np.sum(2 * np.diff(grid) / (np.sqrt(z[:-1]) + np.sqrt(z[1:])))
    assert result.duration_s == pytest.approx(exact, rel=1e-12)
    s_of_t = result.trajectory.at_time(np.linspace(0, result.duration_s, 20001)).s
    assert np.all(np.diff(s_of_t) >= 0)


@pytest.mark.parametrize("suffix", [".csv", ".json", ".npz"])
def test_exports_round_trip(result, tmp_path, suffix):
    samples = result.sample(0.01)
    file = samples.save(tmp_path / f"trajectory{suffix}")
    loaded = pp.SampledTrajectory.load(file)
    for name in ("t", "s", "q", "qd", "qdd", "qddd", "tau"):
        np.testing.assert_array_equal(getattr(loaded, name), getattr(samples, name))


def test_csv_header_names_every_column_by_its_joint_and_reads_back_by_position(result, tmp_path):
    samples = result.sample(0.01)
    file = samples.save(tmp_path / "t.csv")
    header = file.read_text().splitlines()[0].split(",")
    assert header[:4] == ["t", "s", "q_joint_1", "q_joint_2"]
    assert header[-1] == "tau_joint_6" and "qddd_joint_6" in header and len(header) == 2 + 5 * 6
    renamed = dataclasses.replace(samples, joint_names=("base", "q_shoulder", "qd", "d_1", "wrist pos", "tool"))
    loaded = pp.SampledTrajectory.load(renamed.save(tmp_path / "renamed.csv"))
    assert loaded.joint_names == renamed.joint_names
    for name in ("q", "qd", "qdd", "qddd", "tau"):
        np.testing.assert_array_equal(getattr(loaded, name), getattr(samples, name))


def test_without_a_robot_there_is_no_torque_column(tmp_path):
    result = pp.plan(pp.JointPath.from_waypoints(RACER3_WAYPOINTS), pp.Limits(velocity=5.0, acceleration=20.0),
                     grid=30)
    samples = result.sample(0.01)
    assert samples.tau is None
    header = samples.save(tmp_path / "t.csv").read_text().splitlines()[0]
    assert "tau" not in header


def test_at_time_raises_outside_the_motion_unless_asked_to_clip(result):
    end = result.duration_s
    for t in (-1e-3, end + 1e-3, [0.0, end * 2]):
        with pytest.raises(pp.InvalidInput, match=r"outside the motion \[0, .*clip=True"):
            result.trajectory.at_time(t)
    clipped = result.trajectory.at_time([-1.0, end + 1.0], clip=True)
    np.testing.assert_allclose(clipped.q, [RACER3_WAYPOINTS[0], RACER3_WAYPOINTS[-1]], atol=1e-9)
    np.testing.assert_allclose(clipped.qd, 0.0, atol=1e-9)              # standing at either end
    assert clipped.t.tolist() == [0.0, end]


def test_at_time_of_a_number_gives_one_dimensional_arrays(result):
    one = result.trajectory.at_time(0.5 * result.duration_s)
    many = result.trajectory.at_time([0.5 * result.duration_s])
    assert np.ndim(one.t) == 0 and one.q.shape == (6,) and one.tau.shape == (6,)
    for name in ("q", "qd", "qdd", "qddd", "tau"):
        np.testing.assert_array_equal(getattr(one, name), getattr(many, name)[0])

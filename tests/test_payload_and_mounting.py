"""A payload adds exactly the inertia of a body welded to the tool (RNEA on a URDF with it welded on); a base
on the ceiling or a wall sees gravity rotated (RNEA on a URDF whose base is rotated in a world link)."""

from __future__ import annotations

import numpy as np
import pytest

import pathpacer as pp

PANDA_URDF = pp.robots.example_robot_data("panda_description/urdf/panda.urdf")
PANDA_ARM = [f"panda_joint{i}" for i in range(1, 8)]
STATES = np.random.default_rng(3).uniform(-1.0, 1.0, size=(3, 6, 7))   # q, v, a: 6 states


def urdf_with(tmp_path, before_last_tag: str = "", after_robot_tag: str = "") -> str:
    text = PANDA_URDF.read_text()
    start = text.index(">", text.index("<robot")) + 1
    end = text.rindex("</robot>")
    file = tmp_path / "panda_changed.urdf"
    file.write_text(text[:start] + after_robot_tag + text[start:end] + before_last_tag + text[end:])
    return str(file)


def torque(robot):
    q, v, a = STATES
    q = q + np.array([0.0, 0.0, 0.0, -2.0, 0.0, 1.8, 0.0])
    return robot.rnea(q, v, a)


@pytest.mark.parametrize("frame, origin", [("panda_link7", "0 0 0"), ("panda_hand", "0 0 0")])
def test_a_payload_equals_a_body_welded_to_the_frame(tmp_path, frame, origin):
    mass, com = 2.5, (0.02, -0.01, 0.12)
    inertia = (0.011, 0.001, -0.002, 0.013, 0.0005, 0.009)
    welded = f'''
    <link name="payload"><inertial><origin xyz="{' '.join(map(str, com))}" rpy="0 0 0"/><mass value="{mass}"/>
      <inertia ixx="{inertia[0]}" ixy="{inertia[1]}" ixz="{inertia[2]}" iyy="{inertia[3]}" iyz="{inertia[4]}"
      izz="{inertia[5]}"/></inertial></link>
    <joint name="payload_weld" type="fixed"><parent link="{frame}"/><child link="payload"/>
      <origin xyz="{origin}" rpy="0 0 0"/></joint>
    '''
    reference = pp.Robot.from_urdf(urdf_with(tmp_path, before_last_tag=welded), joints=PANDA_ARM)
    plain = pp.Robot.from_urdf(PANDA_URDF, joints=PANDA_ARM)
    carrying = plain.with_payload(mass, com, inertia, frame=frame)
    assert np.allclose(torque(carrying), torque(reference), rtol=0, atol=1e-10)
    assert np.abs(torque(carrying) - torque(plain)).max() > 1.0     # the payload matters
    assert any(f"payload 2.5 kg" in note and frame in note for note in carrying.notes)


def test_a_payload_defaults_to_the_last_planned_link_and_a_point_mass(tmp_path):
    plain = pp.Robot.from_urdf(PANDA_URDF, joints=PANDA_ARM)
    assert plain.tool_link() == "panda_link7"
    welded = '''<link name="payload"><inertial><origin xyz="0 0 0.1"/><mass value="1.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
      <joint name="payload_weld" type="fixed"><parent link="panda_link7"/><child link="payload"/></joint>'''
    reference = pp.Robot.from_urdf(urdf_with(tmp_path, before_last_tag=welded), joints=PANDA_ARM)
    assert np.allclose(torque(plain.with_payload(1.0, (0, 0, 0.1))), torque(reference), atol=1e-10)


@pytest.mark.parametrize("rpy", [(np.pi, 0.0, 0.0), (np.pi / 2, 0.0, 0.0), (0.3, -0.7, 1.1)])
def test_a_mounted_base_sees_gravity_rotated(tmp_path, rpy):
    mount = f'''<link name="world"/><joint name="mount" type="fixed"><parent link="world"/>
      <child link="panda_link0"/><origin xyz="0 0 0" rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/></joint>'''
    reference = pp.Robot.from_urdf(urdf_with(tmp_path, after_robot_tag=mount), joints=PANDA_ARM)
    mounted = pp.Robot.from_urdf(PANDA_URDF, joints=PANDA_ARM).mounted(rpy)
    assert np.allclose(torque(mounted), torque(reference), atol=1e-10)


def test_the_ceiling_reverses_gravity_torques():
    plain = pp.Robot.from_urdf(PANDA_URDF, joints=PANDA_ARM)
    q = np.array([[0.2, -0.3, 0.1, -2.0, 0.2, 1.7, 0.3]])
    zero = np.zeros_like(q)
    hanging = plain.mounted((np.pi, 0, 0))
    assert np.allclose(hanging.rnea(q, zero, zero), -plain.rnea(q, zero, zero), atol=1e-12)
    assert np.allclose(plain.with_gravity((0, 0, 9.81)).rnea(q, zero, zero), -plain.rnea(q, zero, zero), atol=1e-12)


@pytest.mark.parametrize("call, words", [
    (lambda r: r.with_payload(0.0), ["mass_kg must be a number > 0"]),
    (lambda r: r.with_payload(1.0, (0, 0)), ["com_m", "3 finite numbers"]),
    (lambda r: r.with_payload(1.0, inertia=[[1, 2, 0], [0, 1, 0], [0, 0, 1]]), ["must be symmetric"]),
    (lambda r: r.with_payload(1.0, inertia=[-1, 0, 0, 1, 0, 1]), ["ixx of (-1, 0, 0, 1, 0, 1) kg·m² is -1"]),
    (lambda r: r.with_payload(1.0, inertia=[1, 2, 0, 1, 0, 1]), ["positive semi-definite", "(1, 2, 0, 1, 0, 1)"]),
    (lambda r: r.with_payload(1.0, frame="gripper"), ["no frame 'gripper'", "panda_hand"]),
    (lambda r: r.with_gravity((0, 9.81)), ["gravity", "3 finite numbers"]),
    (lambda r: r.mounted("ceiling"), ["roll, pitch, yaw"]),
])
def test_a_malformed_payload_or_mounting_names_the_argument(call, words):
    with pytest.raises(pp.InvalidInput) as error:
        call(pp.Robot.from_urdf(PANDA_URDF, joints=PANDA_ARM))
    for word in words:
        assert word in str(error.value)

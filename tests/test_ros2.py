"""The ROS 2 hand-off: the documents pathpacer writes hold exactly the fields of the messages, with their types,
and examples/send_trajectory.py fills and sends them through rclpy's API.

The message definitions below are those of ROS 2 (ros2/common_interfaces: std_msgs, trajectory_msgs;
ros2/rcl_interfaces: builtin_interfaces; ros-controls/control_msgs: FollowJointTrajectory.action's goal, its
latest form, whose newest fields a goal may leave out). A stand-in for rosidl's Python messages and for
``rosidl_runtime_py.set_message_fields`` is built from them: an unknown field, a missing nesting or a value of
the wrong type (an int where float64 is due, a float where int32 is, a number out of an integer's range)
fails, as it does in ROS.
"""

from __future__ import annotations

import importlib.util
import sys
import types
from pathlib import Path

import numpy as np
import pytest
import yaml

import pathpacer as pp
from pathpacer.cli import ARGUMENT_LIMIT_BYTES, main

ROOT = Path(__file__).resolve().parents[1]
LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
DEFINITIONS = {
    "builtin_interfaces/Time": "int32 sec\nuint32 nanosec",
    "builtin_interfaces/Duration": "int32 sec\nuint32 nanosec",
    "std_msgs/Header": "builtin_interfaces/Time stamp\nstring frame_id",
    "trajectory_msgs/JointTrajectoryPoint": "float64[] positions\nfloat64[] velocities\nfloat64[] accelerations\n"
                                            "float64[] effort\nbuiltin_interfaces/Duration time_from_start",
    "trajectory_msgs/JointTrajectory": "std_msgs/Header header\nstring[] joint_names\n"
                                       "trajectory_msgs/JointTrajectoryPoint[] points",
    "trajectory_msgs/MultiDOFJointTrajectory": "std_msgs/Header header\nstring[] joint_names\n"
                                               "trajectory_msgs/MultiDOFJointTrajectoryPoint[] points",
    "trajectory_msgs/MultiDOFJointTrajectoryPoint": "geometry_msgs/Transform[] transforms\n"
                                                    "geometry_msgs/Twist[] velocities\n"
                                                    "geometry_msgs/Twist[] accelerations\n"
                                                    "builtin_interfaces/Duration time_from_start",
    "control_msgs/JointTolerance": "string name\nfloat64 position\nfloat64 velocity\nfloat64 acceleration\n"
                                   "float64 effort",
    "control_msgs/JointComponentTolerance": "string joint_name\nuint16 component\nfloat64 position\n"
                                            "float64 velocity\nfloat64 acceleration\nfloat64 effort",
    "control_msgs/FollowJointTrajectory_Goal": "trajectory_msgs/JointTrajectory trajectory\n"
                                               "trajectory_msgs/MultiDOFJointTrajectory multi_dof_trajectory\n"
                                               "control_msgs/JointTolerance[] path_tolerance\n"
                                               "control_msgs/JointComponentTolerance[] component_path_tolerance\n"
                                               "control_msgs/JointTolerance[] goal_tolerance\n"
                                               "control_msgs/JointComponentTolerance[] component_goal_tolerance\n"
                                               "builtin_interfaces/Duration goal_time_tolerance\n"
                                               "uint8 priority",
    "control_msgs/FollowJointTrajectory_Result": "int32 error_code\nstring error_string",
}
INTEGERS = {"int32": (-2**31, 2**31 - 1), "uint32": (0, 2**32 - 1), "uint16": (0, 2**16 - 1), "uint8": (0, 255)}


def fields(type_name: str) -> dict[str, str]:
    return {name: kind for kind, name in (line.split() for line in DEFINITIONS[type_name].splitlines())}


def conform(value, kind: str, where: str):
    """Check ``value`` (YAML data) against the field type ``kind``, as rosidl's setters do."""
    if kind.endswith("[]"):
        assert isinstance(value, list), f"{where}: {kind} needs a list, got {type(value).__name__}"
        for i, item in enumerate(value):
            conform(item, kind[:-2], f"{where}[{i}]")
    elif kind == "float64":
        assert type(value) is float, f"{where}: float64 needs a float, got {value!r}"
    elif kind in INTEGERS:
        low, high = INTEGERS[kind]
        assert type(value) is int and low <= value <= high, f"{where}: {kind} needs an int in [{low}, {high}], got {value!r}"
    elif kind == "string":
        assert isinstance(value, str), f"{where}: string needs a str, got {value!r}"
    else:
        assert isinstance(value, dict), f"{where}: {kind} needs a mapping, got {type(value).__name__}"
        known = fields(kind)
        unknown = set(value) - set(known)
        assert not unknown, f"{where}: {kind} has no field {sorted(unknown)}"
        for name, item in value.items():
            conform(item, known[name], f"{where}.{name}")


# ------------------------------------------------------------------------------------------- a stand-in ROS

class Message:
    """A rosidl message of DEFINITIONS: its fields as attributes with their defaults."""

    type_name = ""

    def __init__(self):
        for name, kind in fields(self.type_name).items():
            setattr(self, name, [] if kind.endswith("[]") else message_class(kind)() if "/" in kind else
                    0.0 if kind == "float64" else "" if kind == "string" else 0)


def message_class(type_name: str):
    return type(type_name.replace("/", "_"), (Message,), {"type_name": type_name})


def set_message_fields(message: Message, values: dict):
    """rosidl_runtime_py.set_message_fields: unknown fields fail, nested messages are filled recursively."""
    known = fields(message.type_name)
    for name, value in values.items():
        if name not in known:
            raise AttributeError(f"{message.type_name} has no field {name!r}")
        kind = known[name]
        conform(value, kind, f"{message.type_name}.{name}")
        if kind.endswith("[]") and "/" in kind:
            items = []
            for item in value:
                items.append(message_class(kind[:-2])())
                set_message_fields(items[-1], item)
            value = items
        elif "/" in kind:
            nested = message_class(kind)()
            set_message_fields(nested, value)
            value = nested
        setattr(message, name, value)


class Future:
    def __init__(self, value):
        self.value = value

    def result(self):
        return self.value


class FakeRos:
    """rclpy with an action server and a topic that accept and record what they get."""

    def __init__(self, error_code=0):
        self.goals, self.published, self.error_code = [], [], error_code

    def modules(self) -> dict:
        ros = self
        goal, result = message_class("control_msgs/FollowJointTrajectory_Goal"), \
            message_class("control_msgs/FollowJointTrajectory_Result")
        result.SUCCESSFUL = 0
        action = types.SimpleNamespace(FollowJointTrajectory=types.SimpleNamespace(Goal=goal, Result=result))

        class ActionClient:
            def __init__(self, node, kind, name):
                self.name = name

            def wait_for_server(self, timeout_sec):
                return True

            def send_goal_async(self, message):
                ros.goals.append((self.name, message))
                outcome = result()
                outcome.error_code = ros.error_code
                handle = types.SimpleNamespace(accepted=True,
                                               get_result_async=lambda: Future(types.SimpleNamespace(result=outcome)))
                return Future(handle)

        class Publisher:
            def __init__(self, topic):
                self.topic = topic

            def get_subscription_count(self):
                return 1

            def publish(self, message):
                ros.published.append((self.topic, message))

        node = types.SimpleNamespace(create_publisher=lambda kind, topic, depth: Publisher(topic),
                                     destroy_node=lambda: None)
        rclpy = types.SimpleNamespace(init=lambda: None, shutdown=lambda: None, create_node=lambda name: node,
                                      spin_until_future_complete=lambda node, future: None,
                                      spin_once=lambda node, timeout_sec=None: None)
        return {"rclpy": rclpy, "rclpy.action": types.SimpleNamespace(ActionClient=ActionClient),
                "control_msgs": types.SimpleNamespace(action=action), "control_msgs.action": action,
                "trajectory_msgs": types.SimpleNamespace(),
                "trajectory_msgs.msg": types.SimpleNamespace(JointTrajectory=message_class(
                    "trajectory_msgs/JointTrajectory")),
                "rosidl_runtime_py": types.SimpleNamespace(),
                "rosidl_runtime_py.set_message": types.SimpleNamespace(set_message_fields=set_message_fields)}


def send_trajectory(monkeypatch, ros: FakeRos, *argv) -> int:
    for name, module in ros.modules().items():
        monkeypatch.setitem(sys.modules, name, module)
    spec = importlib.util.spec_from_file_location("send_trajectory", ROOT / "examples" / "send_trajectory.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    monkeypatch.setattr("time.sleep", lambda s: None)
    return script.main([str(a) for a in argv])


# ------------------------------------------------------------------------------------------- the documents

@pytest.fixture(scope="module")
def demo_files(tmp_path_factory):
    """The Racer3 through examples/waypoints.csv at 1 kHz, as both ROS documents, with and without effort."""
    folder = tmp_path_factory.mktemp("ros")
    waypoints = ROOT / "examples" / "waypoints.csv"
    out = [folder / name for name in ("t.yaml", "t.goal.yaml")]
    assert main(["plan", "--robot", "racer3", "--waypoints", str(waypoints), "--quiet",
                 *[a for f in out for a in ("--out", str(f))]]) == 0
    effort = folder / "effort.goal.yaml"
    assert main(["plan", "--robot", "racer3", "--waypoints", str(waypoints), "--quiet", "--with-effort",
                 "--out", str(effort)]) == 0
    return {"message": out[0], "goal": out[1], "effort": effort}


def test_the_message_and_the_goal_hold_the_fields_of_their_definitions_with_their_types(demo_files):
    message = yaml.load(demo_files["message"].read_text(), Loader=LOADER)
    conform(message, "trajectory_msgs/JointTrajectory", "JointTrajectory")
    goal = yaml.load(demo_files["goal"].read_text(), Loader=LOADER)
    conform(goal, "control_msgs/FollowJointTrajectory_Goal", "FollowJointTrajectory.Goal")
    assert goal["trajectory"] == message
    assert message["header"]["stamp"] == {"sec": 0, "nanosec": 0}          # 0: start on receipt
    assert all(point["effort"] == [] for point in message["points"])       # what a position controller takes
    with_effort = yaml.load(demo_files["effort"].read_text(), Loader=LOADER)["trajectory"]["points"]
    assert all(len(point["effort"]) == 6 for point in with_effort)
    conform(with_effort, "trajectory_msgs/JointTrajectoryPoint[]", "points")


def test_the_definition_check_refuses_what_ros_refuses():
    for bad in ({"points": [{"positions": [1]}]}, {"point": []}, {"points": [{"time_from_start": {"sec": 0.5}}]},
                {"header": {"stamp": {"sec": 0, "nanosec": -1}}}):
        with pytest.raises(AssertionError):
            conform(bad, "trajectory_msgs/JointTrajectory", "JointTrajectory")


def test_send_trajectory_fills_the_goal_through_set_message_fields_and_waits_for_success(demo_files, monkeypatch,
                                                                                         capsys):
    samples = pp.SampledTrajectory.load(demo_files["goal"])
    ros = FakeRos()
    assert send_trajectory(monkeypatch, ros, demo_files["goal"]) == 0
    (action, goal), = ros.goals
    assert action == "/joint_trajectory_controller/follow_joint_trajectory"
    assert goal.trajectory.joint_names == [f"joint_{j}" for j in range(1, 7)]
    assert len(goal.trajectory.points) == samples.t.size > 500               # 1 kHz, no argument limit
    last = goal.trajectory.points[-1]
    assert last.time_from_start.sec * 10**9 + last.time_from_start.nanosec == round(samples.t[-1] * 1e9)
    np.testing.assert_array_equal(np.array([p.positions for p in goal.trajectory.points]), samples.q)
    assert "SUCCESSFUL" in capsys.readouterr().out
    # a JointTrajectory file is wrapped into a goal; a failing controller is exit 1
    failing = FakeRos(error_code=-4)
    assert send_trajectory(monkeypatch, failing, demo_files["message"]) == 1
    assert len(failing.goals[0][1].trajectory.points) == samples.t.size
    assert "error code -4" in capsys.readouterr().err


def test_send_trajectory_publishes_a_joint_trajectory_on_a_topic(demo_files, monkeypatch):
    ros = FakeRos()
    topic = "/joint_trajectory_controller/joint_trajectory"
    assert send_trajectory(monkeypatch, ros, demo_files["goal"], "--topic", topic) == 0
    (where, message), = ros.published
    assert where == topic and message.type_name == "trajectory_msgs/JointTrajectory" and len(message.points) > 500


def test_the_documented_ros2_cli_form_fits_one_shell_argument_and_passes_the_check(tmp_path, capsys):
    # docs/ros2.md: a smooth plan sampled at 100 Hz for `ros2 action send_goal ... "$(cat small.goal.yaml)"`
    small = tmp_path / "small.goal.yaml"
    assert main(["plan", "--robot", "racer3", "--waypoints", str(ROOT / "examples" / "waypoints.csv"), "--method",
                 "bspline", "--rate-hz", "100", "--out", str(small), "--quiet"]) == 0
    assert small.stat().st_size < ARGUMENT_LIMIT_BYTES
    assert main(["check", str(small), "--robot", "racer3"]) == 0
    big = tmp_path / "big.goal.yaml"
    assert main(["plan", "--robot", "racer3", "--waypoints", str(ROOT / "examples" / "waypoints.csv"),
                 "--out", str(big)]) == 0
    out = capsys.readouterr().out
    assert big.stat().st_size > ARGUMENT_LIMIT_BYTES and "examples/send_trajectory.py" in out   # the note says so

#!/usr/bin/env python3
"""Send a trajectory written by pathpacer to a ROS 2 joint trajectory controller, at any length.

    python3 examples/send_trajectory.py trajectory.goal.yaml
    python3 examples/send_trajectory.py trajectory.yaml --topic /joint_trajectory_controller/joint_trajectory

The first form sends a control_msgs/action/FollowJointTrajectory goal (a .goal.yaml file, or a .yaml
JointTrajectory, which it wraps into one) to the controller's action server and waits for the result: exit 0
when the controller reports SUCCESSFUL. The second publishes the JointTrajectory on the controller's topic
(no result comes back). Unlike `ros2 action send_goal ... "$(cat file)"`, nothing passes through a shell
argument, so the file may be of any length.

It needs a sourced ROS 2 (rclpy, control_msgs, trajectory_msgs, rosidl_runtime_py; PyYAML comes with them),
not pathpacer. The header stamp pathpacer writes is 0: the controller starts the motion when it receives it.
"""

from __future__ import annotations

import argparse
import sys

import yaml

DEFAULT_ACTION = "/joint_trajectory_controller/follow_joint_trajectory"


def read_document(file: str) -> dict:
    """The YAML document of ``file``: a FollowJointTrajectory goal or a JointTrajectory message."""
    with open(file, encoding="utf-8") as handle:       # libyaml's loader where there is one: long files load fast
        document = yaml.load(handle, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    if not isinstance(document, dict) or not ("trajectory" in document or "points" in document):
        raise SystemExit(f"{file}: neither a FollowJointTrajectory goal nor a JointTrajectory (no trajectory or "
                         f"points); write it with `pathpacer plan ... --out FILE.goal.yaml`")
    return document


def goal_fields(document: dict) -> dict:
    return document if "trajectory" in document else {"trajectory": document}


def trajectory_fields(document: dict) -> dict:
    return document["trajectory"] if "trajectory" in document else document


def send_goal(node, action: str, fields: dict, timeout_s: float) -> int:
    import rclpy
    from control_msgs.action import FollowJointTrajectory
    from rclpy.action import ActionClient
    from rosidl_runtime_py.set_message import set_message_fields

    goal = FollowJointTrajectory.Goal()
    set_message_fields(goal, fields)
    client = ActionClient(node, FollowJointTrajectory, action)
    if not client.wait_for_server(timeout_sec=timeout_s):
        print(f"error: no action server {action} answered within {timeout_s:g} s; is the controller running "
              f"(ros2 control list_controllers)?", file=sys.stderr)
        return 2
    points = len(goal.trajectory.points)
    print(f"sending {points} points of {len(goal.trajectory.joint_names)} joints to {action}")
    sent = client.send_goal_async(goal)
    rclpy.spin_until_future_complete(node, sent)
    handle = sent.result()
    if not handle.accepted:
        print("error: the controller rejected the goal (joint names, effort fields, or a trajectory in the "
              "past? see the controller's log)", file=sys.stderr)
        return 1
    done = handle.get_result_async()
    rclpy.spin_until_future_complete(node, done)
    result = done.result().result
    detail = getattr(result, "error_string", "")
    if result.error_code != FollowJointTrajectory.Result.SUCCESSFUL:
        print(f"error: the controller reports error code {result.error_code}" + (f": {detail}" if detail else ""),
              file=sys.stderr)
        return 1
    print("done: the controller reports SUCCESSFUL")
    return 0


def publish(node, topic: str, fields: dict, timeout_s: float) -> int:
    import time

    import rclpy
    from rosidl_runtime_py.set_message import set_message_fields
    from trajectory_msgs.msg import JointTrajectory

    message = JointTrajectory()
    set_message_fields(message, fields)
    publisher = node.create_publisher(JointTrajectory, topic, 10)
    waited = 0.0
    while publisher.get_subscription_count() == 0 and waited < timeout_s:
        rclpy.spin_once(node, timeout_sec=0.1)
        waited += 0.1
    if publisher.get_subscription_count() == 0:
        print(f"error: nothing subscribes to {topic} (waited {timeout_s:g} s)", file=sys.stderr)
        return 2
    publisher.publish(message)
    time.sleep(0.5)                  # let the middleware deliver it before the node goes
    print(f"published {len(message.points)} points on {topic}")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("file", help="a .goal.yaml (FollowJointTrajectory goal) or .yaml (JointTrajectory) file")
    target = parser.add_mutually_exclusive_group()
    target.add_argument("--action", default=DEFAULT_ACTION, help=f"the action server (default: {DEFAULT_ACTION})")
    target.add_argument("--topic", help="publish the JointTrajectory on this topic instead, e.g. "
                                        "/joint_trajectory_controller/joint_trajectory")
    parser.add_argument("--timeout", type=float, default=10.0, help="seconds to wait for the controller (10)")
    args = parser.parse_args(argv)
    document = read_document(args.file)

    import rclpy
    rclpy.init()
    node = rclpy.create_node("pathpacer_send_trajectory")
    try:
        if args.topic:
            return publish(node, args.topic, trajectory_fields(document), args.timeout)
        return send_goal(node, args.action, goal_fields(document), args.timeout)
    finally:
        node.destroy_node()
        rclpy.shutdown()


if __name__ == "__main__":
    sys.exit(main())

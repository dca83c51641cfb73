"""The arms of example-robot-data with at least six actuated revolute joints: URDF (relative to the package's
robots folder) and the arm's joints by name, in chain order; every other joint of the URDF is locked.

``FAST`` (one arm per robot, planned in ``make test``) and ``ALL`` (every arm of every URDF variant, ``slow``)."""

from __future__ import annotations


def _side(prefix: str, names: list[str]) -> list[str]:
    return [prefix + name for name in names]


PANDA = [f"panda_joint{i}" for i in range(1, 8)]
UR = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
KINOVA = [f"j2s6s200_joint_{i}" for i in range(1, 7)]
Z1 = [f"joint{i}" for i in range(1, 7)]
PR2 = ["shoulder_pan_joint", "shoulder_lift_joint", "upper_arm_roll_joint", "elbow_flex_joint", "forearm_roll_joint",
       "wrist_flex_joint", "wrist_roll_joint"]
ROMEO = ["ShoulderPitch", "ShoulderYaw", "ElbowRoll", "ElbowYaw", "WristRoll", "WristYaw", "WristPitch"]
BAXTER = ["s0", "s1", "e0", "e1", "w0", "w1", "w2"]
ICUB = ["shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_prosup", "wrist_pitch", "wrist_yaw"]
G1 = ["shoulder_pitch_joint", "shoulder_roll_joint", "shoulder_yaw_joint", "elbow_joint", "wrist_roll_joint",
      "wrist_pitch_joint", "wrist_yaw_joint"]
ALEX = ["ShoulderPitch", "ShoulderRoll", "ShoulderYaw", "ElbowPitch", "WristYaw", "WristRoll", "GripperYaw"]
HUMANOID = ["SHOULDER_P", "SHOULDER_R", "SHOULDER_Y", "ELBOW", "WRIST_Y", "WRIST_P", "WRIST_R"]

#: (case id, URDF, arm joints)
ALL = [
    ("panda", "panda_description/urdf/panda.urdf", PANDA),
    ("panda_collision", "panda_description/urdf/panda_collision.urdf", PANDA),
    ("ur3", "ur_description/urdf/ur3_robot.urdf", UR),
    ("ur3_limited", "ur_description/urdf/ur3_joint_limited_robot.urdf", UR),
    ("ur3_gripper", "ur_description/urdf/ur3_gripper.urdf", UR),
    ("ur5", "ur_description/urdf/ur5_robot.urdf", UR),
    ("ur5_limited", "ur_description/urdf/ur5_joint_limited_robot.urdf", UR),
    ("ur5_gripper", "ur_description/urdf/ur5_gripper.urdf", UR),
    ("ur10", "ur_description/urdf/ur10_robot.urdf", UR),
    ("ur10_limited", "ur_description/urdf/ur10_joint_limited_robot.urdf", UR),
    ("kinova", "kinova_description/robots/kinova.urdf", KINOVA),
    ("xarm7", "xarm_description/urdf/xarm7.urdf", [f"joint{i}" for i in range(1, 8)]),
    ("z1", "z1_description/urdf/z1.urdf", Z1),
    ("talos_left", "talos_data/robots/talos_full_v2.urdf", [f"arm_left_{i}_joint" for i in range(1, 8)]),
    ("talos_right", "talos_data/robots/talos_full_v2.urdf", [f"arm_right_{i}_joint" for i in range(1, 8)]),
    ("talos_reduced_left", "talos_data/robots/talos_reduced.urdf", [f"arm_left_{i}_joint" for i in range(1, 8)]),
    ("talos_left_arm", "talos_data/robots/talos_left_arm.urdf", [f"arm_left_{i}_joint" for i in range(2, 8)]),
    ("tiago", "tiago_description/robots/tiago.urdf", [f"arm_{i}_joint" for i in range(1, 8)]),
    ("tiago_no_hand", "tiago_description/robots/tiago_no_hand.urdf", [f"arm_{i}_joint" for i in range(1, 8)]),
    ("tiago_dual_left", "tiago_description/robots/tiago_dual.urdf", [f"arm_left_{i}_joint" for i in range(1, 8)]),
    ("tiago_dual_right", "tiago_description/robots/tiago_dual.urdf", [f"arm_right_{i}_joint" for i in range(1, 8)]),
    ("tiago_pro_left", "tiago_pro_description/robots/tiago_pro.urdf", [f"arm_left_{i}_joint" for i in range(1, 8)]),
    ("tiago_pro_right", "tiago_pro_description/robots/tiago_pro.urdf", [f"arm_right_{i}_joint" for i in range(1, 8)]),
    ("baxter_left", "baxter_description/urdf/baxter.urdf", _side("left_", BAXTER)),
    ("baxter_right", "baxter_description/urdf/baxter.urdf", _side("right_", BAXTER)),
    ("pr2_left", "pr2_description/urdf/pr2.urdf", _side("l_", PR2)),
    ("pr2_right", "pr2_description/urdf/pr2.urdf", _side("r_", PR2)),
    ("romeo_left", "romeo_description/urdf/romeo.urdf", _side("L", ROMEO)),
    ("romeo_right", "romeo_description/urdf/romeo.urdf", _side("R", ROMEO)),
    ("romeo_small_left", "romeo_description/urdf/romeo_small.urdf", _side("L", ROMEO)),
    ("centauro_left", "centauro_description/urdf/centauro.urdf", [f"j_arm1_{i}" for i in range(1, 7)]),
    ("centauro_right", "centauro_description/urdf/centauro.urdf", [f"j_arm2_{i}" for i in range(1, 7)]),
    ("anymal_kinova", "anymal_b_simple_description/robots/anymal-kinova.urdf", KINOVA),
    ("b1_z1", "b1_description/urdf/b1-z1.urdf", Z1),
    ("icub_left", "icub_description/robots/icub.urdf", _side("l_", ICUB)),
    ("icub_right", "icub_description/robots/icub.urdf", _side("r_", ICUB)),
    ("g1_left", "g1_description/urdf/g1_29dof_rev_1_0.urdf", _side("left_", G1)),
    ("g1_right", "g1_description/urdf/g1_29dof_rev_1_0.urdf", _side("right_", G1)),
    ("g1_hand_left", "g1_description/urdf/g1_29dof_with_hand_rev_1_0.urdf", _side("left_", G1)),
    ("alex_left", "alex_description/urdf/alex_nub_hands.urdf", _side("Left", ALEX)),
    ("alex_right", "alex_description/urdf/alex_nub_hands.urdf", _side("Right", ALEX)),
    ("alex_psyonic_left", "alex_description/urdf/alex_psyonic_hands.urdf", _side("Left", ALEX)),
    ("alex_sake_left", "alex_description/urdf/alex_sake_hands.urdf", _side("Left", ALEX)),
    ("simple_humanoid_left", "simple_humanoid_description/urdf/simple_humanoid.urdf", _side("LARM_", HUMANOID)),
    ("simple_humanoid_right", "simple_humanoid_description/urdf/simple_humanoid.urdf", _side("RARM_", HUMANOID)),
    ("simple_humanoid_classical_left", "simple_humanoid_description/urdf/simple_humanoid_classical.urdf",
     _side("LARM_", HUMANOID)),
]

#: one arm per robot: the suite `make test` runs
FAST = [case for case in ALL if case[0] in {
    "panda", "ur3", "ur5", "ur10", "kinova", "xarm7", "z1", "talos_left", "talos_left_arm", "tiago", "tiago_dual_right",
    "tiago_pro_left", "baxter_left", "pr2_left", "romeo_left", "centauro_left", "anymal_kinova", "b1_z1", "icub_left",
    "g1_left", "alex_left", "simple_humanoid_left"}]

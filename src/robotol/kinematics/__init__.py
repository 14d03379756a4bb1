"""robotol.kinematics: robot models, batched forward kinematics, parameter Jacobians, pose-error metrics and IK.

Public names
------------
Robot, PARAMETER_KINDS
    The frozen robot model (DH or modified-DH table, joint types and limits, base/tool, length unit, source).
load_robot, builtin_robot_names, robot_from_mapping
    Robots from built-in TOML files, TOML paths, or parsed tables (schema: docs/robot-files.md).
load_urdf, read_urdf, robot_from_urdf, UrdfTree
    URDF robots: a safe reader and the serial chain between two links (docs/urdf.md).
forward_kinematics, Pose
    Batched poses: joints (..., n) and deviations (..., n, k) or (..., N) broadcast to poses (...).
position_error, rpy_angles, rpy_error_deg, rotation_angle
    Pose-error metrics.
parameter_jacobian, ParameterJacobian
    d(pose)/d(parameters: the DH or URDF table, base.*, tool.*): position, small rotation vector,
    roll-pitch-yaw; columns in parameter_names() order.
inverse_kinematics
    Numeric IK (bounded least squares, seeded restarts); UnreachablePoseError when it cannot reach the target.
"""

from robotol.kinematics.forward import Pose, forward_kinematics
from robotol.kinematics.inverse import inverse_kinematics
from robotol.kinematics.jacobian import ParameterJacobian, parameter_jacobian
from robotol.kinematics.metrics import position_error, rotation_angle, rpy_angles, rpy_error_deg, wrap_angle
from robotol.kinematics.robot import PARAMETER_KINDS, Robot
from robotol.kinematics.robot_file import LENGTH_UNITS, builtin_robot_names, load_robot, robot_from_mapping
from robotol.kinematics.urdf import UrdfTree, load_urdf, read_urdf, robot_from_urdf

__all__ = [
    "LENGTH_UNITS",
    "PARAMETER_KINDS",
    "ParameterJacobian",
    "Pose",
    "Robot",
    "UrdfTree",
    "builtin_robot_names",
    "forward_kinematics",
    "inverse_kinematics",
    "load_robot",
    "load_urdf",
    "parameter_jacobian",
    "position_error",
    "read_urdf",
    "robot_from_mapping",
    "robot_from_urdf",
    "rotation_angle",
    "rpy_angles",
    "rpy_error_deg",
    "wrap_angle",
]

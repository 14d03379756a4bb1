"""robotol: tolerance design of robot manipulators by the Taguchi method.

The curated public API is listed in ``__all__``, one name per concept (docs/python-api.md). Names are resolved on
first use, so ``import robotol`` (and ``robotol --version``) stays light; the stage subpackages
(``robotol.kinematics``, ``robotol.design``, ``robotol.evaluate``, ``robotol.analysis``, ``robotol.optimize``,
``robotol.study``, ``robotol.report``) hold the full API.

Units: the Python API takes angles in radians and lengths in the robot's length unit (``Robot.length_unit``):
joint values, tolerances, poses and targets alike. Where a function also reads degrees, the keyword
``degrees=True`` says so (``joint_poses``, ``tolerance_factor``). Study files, the CLI and reports use degrees
where the key or flag says so (``joints_deg``, ``tolerances_deg``), and a study's result keeps the study file's
units. Orientation errors (a response, not an input) are in degrees. Every result states its units: a ``unit``
field, and ``to_frame().attrs["units"]``.
"""

from __future__ import annotations

from robotol._lazy import lazy_attributes
from robotol._version import __version__
from robotol.errors import RobotolError

_PUBLIC = {
    # the whole pipeline
    "run_study": "robotol.study",
    "load_study": "robotol.study",
    "StudyResult": "robotol.study",
    "save_results": "robotol.study",
    "load_results": "robotol.study",
    "write_study_report": "robotol.report",
    "optimize_study": "robotol.study.optimization",
    # robots and kinematics
    "Robot": "robotol.kinematics",
    "load_robot": "robotol.kinematics",
    "builtin_robot_names": "robotol.kinematics",
    "forward_kinematics": "robotol.kinematics",
    "parameter_jacobian": "robotol.kinematics",
    "inverse_kinematics": "robotol.kinematics",
    # designs
    "OrthogonalArray": "robotol.design",
    "get_array": "robotol.design",
    "choose_array": "robotol.design",
    "tolerance_factor": "robotol.design",
    "inner_design": "robotol.design",
    "noise_plan": "robotol.design",
    # estimators
    "joint_poses": "robotol.evaluate",
    "cartesian_poses": "robotol.evaluate",
    "taguchi_estimate": "robotol.evaluate",
    "montecarlo_estimate": "robotol.evaluate",
    "analytic_estimate": "robotol.evaluate",
    # analysis
    "anova": "robotol.analysis",
    "response_table": "robotol.analysis",
    "percent_improvement": "robotol.analysis",
    "best_tightening": "robotol.analysis",
}

__all__ = ["RobotolError", "__version__", *sorted(_PUBLIC)]


__getattr__, __dir__ = lazy_attributes(globals(), _PUBLIC)

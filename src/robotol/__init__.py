"""robotol: tolerance design of robot manipulators by the Taguchi method.

The curated public API is listed in ``__all__``. Names are resolved on first use, so ``import robotol`` (and
``robotol --version``) stays light; the stage subpackages (``robotol.kinematics``, ``robotol.design``,
``robotol.evaluate``, ``robotol.analysis``, ``robotol.optimize``, ``robotol.study``, ``robotol.report``) hold
the full API.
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
    "optimize_study": "robotol.study.optimize_section",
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
    "full_factorial": "robotol.design",
    "choose_array": "robotol.design",
    "tolerance_factor": "robotol.design",
    "full_factorial_design": "robotol.design",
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

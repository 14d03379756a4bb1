"""Small study texts shared by the tests of every folder (tests/ is on the import path: ``from study_samples import
...``). A test that needs a variant appends sections (TOML lets a table follow any other) or replaces one line, and
asserts that the line it replaces is there, so a change here cannot silently void it."""

SMALL_STUDY = """\
schema_version = 1

[study]
name = "small"
description = "a fast planar study"

[robot]
builtin = "planar2"

[[poses]]
name = "home"
joints_deg = [0.0, 0.0]

[[poses]]
name = "bent"
joints_deg = [20.0, 45.0]

[[factors]]
parameter = "a1"
name = "L1"
tolerances = [0.015, 0.03]

[[factors]]
parameter = "a2"
name = "L2"
tolerances = [0.015, 0.03]

[[factors]]
parameter = "theta1"
tolerances_deg = [0.15, 0.3]

[[factors]]
parameter = "theta2"
tolerances_deg = [0.15, 0.3]

[design.outer]
array = "L8"
columns = [1, 2, 4, 7]

[responses]
measure = "both"

[estimators.taguchi]

[estimators.montecarlo]
samples = 400
seed = 5

[estimators.analytic]

[analysis]
interactions = [["theta1", "theta2"]]
reference_case = 16
"""


TWO_FACTOR_STUDY = """\
schema_version = 1
[study]
name = "two-factor"
[robot]
builtin = "planar2"
[[poses]]
name = "home"
joints_deg = [0.0, 0.0]
[[factors]]
parameter = "a1"
tolerances = [0.015, 0.03]
[[factors]]
parameter = "theta1"
tolerances_deg = [0.15, 0.3]
[estimators.taguchi]
"""
"""The smallest study that runs: the planar arm stretched out, one length and one angle factor (a 4-case full
factorial), the Taguchi estimator."""

ORTHOGONAL_STUDY = """\
schema_version = 1
[study]
name = "orthogonal"
[robot]
builtin = "planar2"
[[poses]]
name = "bent"
joints_deg = [20.0, 45.0]
[[factors]]
parameter = "a1"
tolerances = [0.015, 0.03]
[[factors]]
parameter = "a2"
tolerances = [0.015, 0.03]
[[factors]]
parameter = "theta1"
tolerances_deg = [0.15, 0.3]
[[factors]]
parameter = "theta2"
tolerances_deg = [0.15, 0.3]
[design.inner]
array = "L8"
"""
"""The planar arm's four factors on an L8 inner array (no estimator yet: the test appends those it runs)."""

"""robotol.study.config: the study file itself. Its schema (pydantic models of every section), reading it (bytes,
text, TOML, every failure one line naming file, line and key) and the cross-field checks that need no robot.

Nothing here runs a study: :mod:`robotol.study.resolve` turns a validated file into the objects the pipeline needs.
The modules are imported by name (``robotol.study.config.loader`` ...); this package imports none of them, so that
``robotol SUB --help`` and a missing study file stay fast.
"""

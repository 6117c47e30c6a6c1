"""headsteer: steer a humanoid robot by its head (Sreenivasa et al., IROS 2009).

The Rust core as numpy-friendly Python classes: ``RobotModel`` (URDF model, kinematics),
``MinJerkFilter`` (the 6D input filter), ``PreviewController`` (Kajita ZMP preview control)
and ``WholeBodyIk`` (the paper's strict-priority IK). Units SI (m, kg, s, rad); world z up,
x forward. Errors derive from ``HeadsteerError``.
"""

from ._headsteer import (
    ConfigError,
    FilterError,
    HeadsteerError,
    MinJerkFilter,
    ModelError,
    PreviewController,
    PreviewError,
    RobotModel,
    SolverError,
    WholeBodyIk,
    __version__,
)

#: The spelling of issue 5; the same class as ``WholeBodyIk``.
WholeBodyIK = WholeBodyIk

__all__ = [
    "ConfigError",
    "FilterError",
    "HeadsteerError",
    "MinJerkFilter",
    "ModelError",
    "PreviewController",
    "PreviewError",
    "RobotModel",
    "SolverError",
    "WholeBodyIK",
    "WholeBodyIk",
    "__version__",
]

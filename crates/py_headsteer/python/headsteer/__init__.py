"""headsteer: steer a humanoid robot by its head (Sreenivasa et al., IROS 2009).

The Rust core as numpy-friendly Python classes: ``RobotModel`` (URDF model, kinematics),
``MinJerkFilter`` (the 6D input filter), ``PreviewController`` (Kajita ZMP preview control),
``WholeBodyIk`` (the paper's strict-priority IK), ``Controller`` (the composed controller;
``scenario(name)`` gives the paper's scripted inputs, ``read_log(path)`` reads a run's
MCAP log) and ``Simulation`` (the controller driving a Rapier-simulated robot). Both take
``overrides`` of the robot config; ``run_session`` runs one seeded random-steering session
as one record, and ``headsteer.sweep`` sweeps parameters over many of them on Ray. Units SI
(m, kg, s, rad); world z up, x forward. Errors derive from ``HeadsteerError``.
"""

from ._headsteer import (
    ConfigError,
    Controller,
    FilterError,
    HeadsteerError,
    MinJerkFilter,
    ModelError,
    PreviewController,
    PreviewError,
    RobotModel,
    ScenarioError,
    Simulation,
    SimulationError,
    SolverError,
    WholeBodyIk,
    __version__,
    check_config,
    random_pushes,
    random_steering,
    read_log,
    run_session,
    scenario,
    scenarios,
)

#: The spelling of issue 5; the same class as ``WholeBodyIk``.
WholeBodyIK = WholeBodyIk

__all__ = [
    "ConfigError",
    "Controller",
    "FilterError",
    "HeadsteerError",
    "MinJerkFilter",
    "ModelError",
    "PreviewController",
    "PreviewError",
    "RobotModel",
    "ScenarioError",
    "Simulation",
    "SimulationError",
    "SolverError",
    "WholeBodyIK",
    "WholeBodyIk",
    "__version__",
    "check_config",
    "random_pushes",
    "random_steering",
    "read_log",
    "run_session",
    "scenario",
    "scenarios",
]

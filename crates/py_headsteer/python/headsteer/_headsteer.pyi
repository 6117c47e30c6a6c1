# Hand-kept type stubs of the compiled module headsteer._headsteer (keep in step with src/).
import os
from collections.abc import Sequence
from typing import Literal, TypedDict

import numpy as np
import numpy.typing as npt

F64 = npt.NDArray[np.float64]
ArrayIn = npt.NDArray[np.float64] | Sequence[float] | Sequence[Sequence[float]]
Path = str | os.PathLike[str]
#: Robot-config overrides: {"stepping" | "controller" | "ik_limits" | "simulation": {key: value}}.
Overrides = dict[str, dict[str, object]]

__version__: str

class HeadsteerError(Exception): ...
class ModelError(HeadsteerError): ...
class ConfigError(HeadsteerError): ...
class SolverError(HeadsteerError): ...
class FilterError(HeadsteerError): ...
class PreviewError(HeadsteerError): ...

class JointLimits(TypedDict):
    lower: F64
    upper: F64
    velocity: F64
    effort: F64

class PositionLimits(TypedDict):
    lower: F64
    upper: F64

class RobotModel:
    """URDF robot on a floating base, with an optional robot config (TOML)."""

    @staticmethod
    def builtin() -> RobotModel: ...
    @staticmethod
    def from_urdf(path: Path, config: Path | None = None) -> RobotModel: ...
    @property
    def name(self) -> str: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def frame_names(self) -> list[str]: ...
    @property
    def nq(self) -> int: ...
    @property
    def nv(self) -> int: ...
    @property
    def total_mass(self) -> float: ...
    @property
    def joint_limits(self) -> JointLimits: ...
    @property
    def has_config(self) -> bool: ...
    @property
    def config_frames(self) -> dict[str, str] | None: ...
    def frame_pose(self, frame: str, q: ArrayIn, base: ArrayIn | None = None) -> F64:
        """(4, 4) world pose of a frame."""
    def com(self, q: ArrayIn, base: ArrayIn | None = None) -> F64:
        """(3,) centre of mass, world (m)."""
    def frame_jacobian(self, frame: str, q: ArrayIn, base: ArrayIn | None = None) -> F64:
        """(6, 6 + nq): rows linear then angular velocity (world); columns base lin, base ang, joints."""
    def com_jacobian(self, q: ArrayIn, base: ArrayIn | None = None) -> F64:
        """(3, 6 + nq)."""
    def integrate(self, q: ArrayIn, base: ArrayIn, v: ArrayIn, dt: float) -> tuple[F64, F64]: ...
    def half_sitting(self) -> tuple[F64, F64]:
        """(q (nq,), base (4, 4)); ConfigError without a config."""

class MinJerkFilter:
    """Bank of discrete minimum-jerk filters, one per axis."""

    def __init__(
        self,
        duration: float,
        dt: float = 0.005,
        axes: int = 6,
        discretization: Literal["paper", "exact"] = "exact",
        horizon: Literal["constant", "receding"] = "constant",
        stop_time: float = 0.25,
    ) -> None: ...
    def step(self, target: ArrayIn) -> F64:
        """(axes,) filtered values after one tick."""
    def run(self, targets: ArrayIn) -> F64:
        """(T, axes) in, (T, axes) out; releases the GIL."""
    def stop(self) -> None: ...
    def reset(self, position: ArrayIn) -> None: ...
    @property
    def is_stopped(self) -> bool: ...
    @property
    def state(self) -> F64:
        """(axes, 3): rows [x, x', x'']."""
    @property
    def position(self) -> F64: ...
    @property
    def duration(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def axes(self) -> int: ...
    @property
    def discretization(self) -> Literal["paper", "exact"]: ...
    @property
    def horizon(self) -> Literal["constant", "receding"]: ...
    @property
    def stop_time(self) -> float: ...
    @property
    def lag(self) -> float: ...

class PreviewGainsDict(TypedDict):
    gi: float
    gx: F64
    gp: F64
    p: F64

class TrackResult(TypedDict):
    com: F64
    zmp: F64
    time: F64

class WalkResult(TypedDict):
    time: F64
    com: F64
    com_velocity: F64
    com_acceleration: F64
    zmp: F64
    zmp_ref: F64
    left_foot: F64
    right_foot: F64
    support: npt.NDArray[np.int64]
    step_index: npt.NDArray[np.int64]
    settled: bool
    dt: float

class PreviewController:
    """Kajita's ZMP preview control on the cart-table model."""

    def __init__(
        self,
        com_height: float = 0.814,
        dt: float = 0.005,
        preview_steps: int = 320,
        q: float = 1.0,
        r: float = 1e-6,
        gravity: float = 9.81,
    ) -> None: ...
    @property
    def gains(self) -> PreviewGainsDict: ...
    @property
    def com_height(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def preview_steps(self) -> int: ...
    @property
    def q(self) -> float: ...
    @property
    def r(self) -> float: ...
    @property
    def gravity(self) -> float: ...
    @property
    def riccati_residual(self) -> float: ...
    def track(self, zmp_ref: ArrayIn) -> TrackResult:
        """(T,) or (T, 2) reference; com and zmp of the same shape; releases the GIL."""
    def generate_walk(
        self,
        steps: Sequence[tuple[Literal["left", "right"], float, float, float]],
        left: ArrayIn | None = None,
        right: ArrayIn | None = None,
        com: ArrayIn | None = None,
        gait: dict[str, float] | None = None,
    ) -> WalkResult: ...

class LevelReport(TypedDict):
    level: Literal["feet", "com", "head", "posture"]
    residual: float
    rank: int
    constrained: bool
    qp_iterations: int

class WholeBodyIk:
    """The paper's stack: feet > CoM > head > posture."""

    def __init__(
        self,
        model: RobotModel,
        q: ArrayIn | None = None,
        base: ArrayIn | None = None,
        *,
        dt: float | None = None,
        method: Literal["null_space", "clarabel"] = "null_space",
        limit_gain: float | None = None,
        velocity_scale: float | None = None,
        feet_gain: float | None = None,
        com_gain: float | None = None,
        head_gain: float | None = None,
        posture_gain: float | None = None,
        hard_damping: float | None = None,
        head_damping: float | None = None,
        posture_damping: float | None = None,
        waist_weight: float | None = None,
        arm_weight: float | None = None,
        torso_posture_weight: float | None = None,
    ) -> None: ...
    def set_head_target(self, pose: ArrayIn) -> None: ...
    @property
    def head_target(self) -> F64: ...
    def set_com_xy(self, x: float, y: float) -> None: ...
    def set_com_height(self, z: float | None) -> None: ...
    def set_sole_target(self, left: bool, pose: ArrayIn) -> None: ...
    def set_waist_yaw(self, yaw: float) -> None: ...
    def set_posture(self, q: ArrayIn) -> None: ...
    def set_position_limits(self, name: str, lower: float, upper: float) -> None:
        """Narrows the IK's limits of one joint (rad or m), within the URDF's."""
    @property
    def position_limits(self) -> PositionLimits: ...
    def tick(self, q: ArrayIn, base: ArrayIn, ticks: int = 1) -> tuple[F64, F64]:
        """New (q, base) after `ticks` ticks; releases the GIL."""
    def solve(self, q: ArrayIn, base: ArrayIn) -> F64: ...
    @property
    def velocity(self) -> F64: ...
    @property
    def reports(self) -> list[LevelReport]: ...
    @property
    def dt(self) -> float: ...

class ScenarioError(HeadsteerError): ...

class SimulationError(HeadsteerError):
    """The Rapier world refused a step (e.g. a non-finite joint command)."""

class TickEvent(TypedDict):
    """One typed event of the controller: ``kind`` is e.g. ``"touchdown"``, ``"step_planned"``,
    ``"step_rejected"``, ``"no_safe_step"``, ``"command_refused"``, ``"failed"``,
    ``"step_failed"`` (a landing off its footstep, a sliding support sole, the planned ZMP
    outside the polygon; counted in ``failures``)."""

    kind: str
    message: str  # one line for a person

class RunEvent(TickEvent):
    tick: int  # index of the tick in this run
    t: float  # s

class TickState(TypedDict):
    t: float
    q: F64
    base: F64
    head: F64
    com: F64
    zmp: F64
    phase: Literal["steering", "stopping", "straightening", "stepping", "recovering"]
    steps: int
    filtered: F64
    refused: bool
    events: list[TickEvent]  # what happened this tick (usually nothing)

class RunResult(TypedDict):
    t: F64
    q: F64
    base: F64
    head: F64
    com: F64
    zmp: F64
    phase: npt.NDArray[np.int64]
    phase_names: list[str]
    steps: npt.NDArray[np.int64]
    refused: npt.NDArray[np.bool_]
    footsteps: F64
    planned_footsteps: F64
    events: list[RunEvent]

class Controller:
    """The paper's controller: filter, stepper, head rate control, strict IK, preview walking."""

    def __init__(
        self,
        model: str | None = None,
        config: str | None = None,
        overrides: Overrides | None = None,
    ) -> None:
        """``model`` without ``config``: the config ``headsteer robot init`` guesses.
        ``overrides``: config sections merged in and checked as the TOML is."""
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def dt(self) -> float: ...
    def tick(self, command: ArrayIn) -> TickState:
        """One 5 ms tick; a bad command is refused (``refused``) and treated as no input."""
    def run(self, commands: ArrayIn, log: str | None = None, name: str = "python") -> RunResult:
        """A (T, 6) array of commands, optionally recorded to an MCAP file; releases the GIL."""
    def state(self) -> TickState: ...

class SimRun(TypedDict):
    """``Simulation.run``'s result: T rows, values at the end of each 5 ms tick, world frame."""

    t: F64  # (T,) s
    command: F64  # (T, 6) the commands as given
    q: F64  # (T, nq) measured joint positions, rad
    q_command: F64  # (T, nq) joint positions sent to the world (controller + stabilizer), rad
    base: F64  # (T, 4, 4) measured base pose
    com: F64  # (T, 3) measured centre of mass (the simulated bodies), m
    com_planned: F64  # (T, 3) the controller's CoM, m
    zmp_planned: F64  # (T, 2) the controller's cart-table ZMP, m
    cop: F64  # (T, 2) measured CoP of both feet, m; NaN with no foot down
    cop_left: F64  # (T, 2) m; NaN off the ground
    cop_right: F64  # (T, 2) m; NaN off the ground
    force_left: F64  # (T, 3) ground reaction force on the left foot, N, z up
    force_right: F64  # (T, 3) N
    contact: npt.NDArray[np.bool_]  # (T, 2) left, right
    cop_margin: F64  # (T,) m inside the support polygon (negative outside, -inf no contact)
    object_visible: npt.NDArray[np.bool_]  # (T,) only when the scene has an "object"
    steps: npt.NDArray[np.int64]  # (T,)
    phase: npt.NDArray[np.int64]  # (T,) codes into phase_names
    phase_names: list[str]
    refused: npt.NDArray[np.bool_]  # (T,) the controller refused the tick's command
    fallen: npt.NDArray[np.bool_]  # (T,) a fall detected at or before the tick
    fell: bool  # the first fall, in this run or an earlier one
    fall_time: float | None  # s
    fall_reason: str | None
    events: list[RunEvent]  # every controller event of the run, in order

class Simulation:
    """The controller in the loop with a Rapier multibody humanoid built from the same URDF.

    ``model``/``config`` as in ``Controller`` (URDF path, robot TOML path; neither: the
    built-in robot). ``scene``: ``None``/``"empty"``, ``"hidden-object"``, ``"under-table"``,
    or a built-in scenario's name (its scene). Units SI (m, N, s, rad), world z up, x forward.
    Deterministic: the same commands give bit-identical arrays.
    """

    def __init__(
        self,
        model: str | None = None,
        config: str | None = None,
        scene: str | None = None,
        camera: bool = False,
        overrides: Overrides | None = None,
    ) -> None:
        """``camera``: render the head camera's image (160 x 120, 10 Hz of sim time) into
        every observation, so ``run(log=...)`` records ``/camera/head/image``."""
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def dt(self) -> float:
        """Control period of one tick, s (0.005)."""
    @property
    def scene(self) -> str: ...
    @property
    def props(self) -> list[str]: ...
    @property
    def target(self) -> str | None:
        """The prop whose visibility is tracked (``"object"``), if the scene has one."""
    @property
    def time(self) -> float:
        """Simulated time, s."""
    @property
    def total_mass(self) -> float:
        """Mass of the simulated robot, kg."""
    @property
    def fall(self) -> tuple[float, str] | None:
        """The first fall detected: (time s, reason), or None."""
    def camera_image(self, width: int = 160, height: int = 120) -> npt.NDArray[np.uint8]:
        """What the head camera sees now: (height, width, 3) RGB, by ray casts; releases the GIL."""
    def run(self, commands: ArrayIn, log: str | None = None, name: str = "python") -> SimRun:
        """A (T, 6) array of commands, one per 5 ms tick, continuing from the last call;
        optionally recorded to an MCAP file (with ``sim`` measurements); releases the GIL."""
    def tick(self, command: ArrayIn) -> dict[str, object]:
        """One 5 ms tick on a (6,) command: ``run``'s dict for that tick, without the T axis."""

def scenario(name: str) -> F64:
    """(T, 6) commands of a built-in scenario or a script file, one row per 5 ms."""

def scenarios() -> list[str]: ...

def read_log(path: str) -> dict[str, object]:
    """A run's MCAP file as dicts of numpy arrays: meta, input_raw, input_filtered, state,
    footsteps, log, sim."""

class SessionRecord(TypedDict):
    """One random-steering session (``run_session``); SI units, radians."""

    seed: int
    world: Literal["rapier", "kinematic"]
    duration_s: float
    simulated_s: float
    ticks: int
    fell: bool
    fall_time_s: float | None
    fall_reason: str | None
    steps: int
    recoveries: int
    step_rejections: int
    no_safe_steps: int
    refused_commands: int
    failures: int
    pushes: int
    head_held_fraction: float
    head_follow_ratio: float
    head_tracking_error_m: float
    head_tracking_error_max_m: float
    min_cop_margin_m: float | None
    min_zmp_margin_m: float
    max_tilt_rad: float
    mean_step_length_m: float
    mean_step_duration_s: float
    distance_m: float
    turned_rad: float

def run_session(
    seed: int,
    duration: float,
    *,
    world: Literal["rapier", "kinematic"] = "rapier",
    pushes: bool = True,
    model: str | None = None,
    config: str | None = None,
    overrides: Overrides | None = None,
) -> SessionRecord:
    """One seeded session of the soak's random user (and shoves); releases the GIL."""

def check_config(
    model: str | None = None, config: str | None = None, overrides: Overrides | None = None
) -> str:
    """Checks a config with overrides (``ConfigError`` naming the key); the robot's name."""

def random_steering(seed: int, duration: float) -> F64:
    """The random user's intentions, (T, 6), one row per 5 ms tick."""

class Push(TypedDict):
    start: float  # s
    duration: float  # s
    force: F64  # (3,) N, world frame

def random_pushes(seed: int, duration: float) -> list[Push]: ...

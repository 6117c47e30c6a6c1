"""Shared fixtures: the built-in robot, its files in the repository, a random configuration."""

import sys
import threading
from pathlib import Path

import numpy as np
import pytest

import headsteer as hs

REPO = Path(__file__).resolve().parents[3]
HRP2C_URDF = REPO / "models" / "hrp2c" / "hrp2c.urdf"
HRP2C_TOML = REPO / "models" / "hrp2c" / "hrp2c.toml"


@pytest.fixture(scope="session")
def model():
    return hs.RobotModel.builtin()


@pytest.fixture(scope="session")
def half_sitting(model):
    return model.half_sitting()


def random_configuration(model, rng, spread=0.5):
    """Joint positions well inside the limits, and a rotated, shifted base pose."""
    lim = model.joint_limits
    lo = np.maximum(lim["lower"], -np.pi)
    hi = np.minimum(lim["upper"], np.pi)
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    q = mid + spread * half * rng.uniform(-1, 1, model.nq)
    base = np.eye(4)
    base[:3, :3] = rotation(rng.normal(size=3))
    base[:3, 3] = rng.normal(size=3)
    return q, base


def rotation(rotvec):
    """Rodrigues' formula: the rotation matrix of a rotation vector (rad)."""
    rotvec = np.asarray(rotvec, dtype=float)
    theta = np.linalg.norm(rotvec)
    if theta < 1e-15:
        return np.eye(3)
    k = rotvec / theta
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(theta) * kx + (1 - np.cos(theta)) * kx @ kx


def rotvec_of(r):
    """The rotation vector of a rotation matrix (angle < pi)."""
    angle = np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1))
    if angle < 1e-12:
        return np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]]) / 2
    axis = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return axis / (2 * np.sin(angle)) * angle


@pytest.fixture
def no_forced_switches():
    """With a huge switch interval a thread gives the GIL away only when it releases it."""
    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    yield
    sys.setswitchinterval(old)


def runs_alongside(call):
    """Whether this thread got to run while `call` ran in another one."""
    started, finished = threading.Event(), threading.Event()

    def worker():
        started.set()
        call()
        finished.set()

    t = threading.Thread(target=worker)
    t.start()
    started.wait()
    # This line runs before the worker finishes only if the call let go of the GIL.
    ran_during_call = not finished.is_set()
    t.join()
    return ran_during_call

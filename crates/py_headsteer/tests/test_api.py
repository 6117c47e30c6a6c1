"""The public surface: every class and method documented, the hand-kept stubs in step with the
compiled module, the exception hierarchy."""

import ast
import inspect
from pathlib import Path

import pytest

import headsteer as hs
from headsteer import _headsteer

CLASSES = ["RobotModel", "MinJerkFilter", "PreviewController", "WholeBodyIk", "Controller", "Simulation"]
ERRORS = [
    "HeadsteerError",
    "ModelError",
    "ConfigError",
    "SolverError",
    "FilterError",
    "PreviewError",
    "ScenarioError",
    "SimulationError",
]
STUB = Path(_headsteer.__file__).with_name("_headsteer.pyi")


def public_members(cls):
    return {n for n in dir(cls) if not n.startswith("_")}


def stub_classes():
    tree = ast.parse(STUB.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            out[node.name] = {
                n.name for n in node.body if isinstance(n, ast.FunctionDef) and not n.name.startswith("_")
            }
    return out


@pytest.mark.parametrize("name", CLASSES)
def test_every_public_member_has_a_docstring(name):
    cls = getattr(hs, name)
    assert cls.__module__ == "headsteer"
    assert len(inspect.getdoc(cls) or "") > 40
    for member in public_members(cls):
        doc = inspect.getdoc(getattr(cls, member)) or ""
        assert len(doc) > 25, f"{name}.{member} has no docstring"


@pytest.mark.parametrize("name", CLASSES)
def test_stubs_list_exactly_the_compiled_members(name):
    stubs = stub_classes()
    assert stubs[name] == public_members(getattr(hs, name))


def test_exceptions_and_exports():
    stubs = stub_classes()
    for name in ERRORS:
        exc = getattr(hs, name)
        assert issubclass(exc, hs.HeadsteerError) and issubclass(exc, Exception)
        assert name in stubs
    assert hs.HeadsteerError.__bases__ == (Exception,)
    functions = ["read_log", "scenario", "scenarios", "run_session", "check_config",
                 "random_steering", "random_pushes"]
    assert set(hs.__all__) == set(CLASSES + ERRORS + ["WholeBodyIK", "__version__"] + functions)
    for f in functions:
        assert getattr(hs, f).__doc__, f
        assert f"def {f}(" in STUB.read_text(), f"{f} missing from the stubs"
    assert hs.__version__.count(".") == 2
    assert (Path(hs.__file__).parent / "py.typed").exists()

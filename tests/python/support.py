"""Shared by the Python tests: the module (or a clean skip), paths, the C++ reference tool."""
import os
import subprocess
import unittest

try:
    import hybridnav  # noqa: F401
    import numpy as np  # noqa: F401
    IMPORT_ERROR = None
except ImportError as e:  # the module was not built (no pybind11, a sanitizer build)
    hybridnav = None
    IMPORT_ERROR = e

SOURCE_DIR = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CONFIG = os.path.join(SOURCE_DIR, "data", "configs", "td3_clean.yaml")
POLICY = os.path.join(SOURCE_DIR, "data", "policies", "td3_clean.safetensors")
REFERENCE = os.environ.get("HYBRIDNAV_REFERENCE", "")
CLI = os.environ.get("HYBRIDNAV_CLI", "")


def require_module():
    """Skips the calling test module when hybridnav cannot be imported."""
    if hybridnav is None:
        raise unittest.SkipTest(f"hybridnav module not built ({IMPORT_ERROR})")


def require_tool(path, what):
    if not path or not os.path.exists(path):
        raise unittest.SkipTest(f"{what} not available (set by ctest)")


def reference(*args, stdin=None):
    """Runs the C++ reference tool; returns its stdout lines."""
    require_tool(REFERENCE, "nav_env_reference")
    out = subprocess.run([REFERENCE, *args], input=stdin, capture_output=True, text=True,
                         check=True)
    return out.stdout.splitlines()


def cli(*args):
    """Runs the hybridnav command line -> (exit code, stdout, stderr)."""
    require_tool(CLI, "the hybridnav command line")
    out = subprocess.run([CLI, *args], capture_output=True, text=True, cwd=SOURCE_DIR)
    return out.returncode, out.stdout, out.stderr


def trace_actions(t):
    """The actions nav_env_reference trace applies at step t (float32)."""
    import math
    return np.array([math.sin(0.37 * t + 0.1), 0.8 * math.cos(0.23 * t)], dtype=np.float32)

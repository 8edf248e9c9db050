"""The package layout matches pyproject, and every public name resolves."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
import tomllib

import k2p.motion

ROOT = Path(__file__).resolve().parents[1]
TOP = {"k2p": "k2p", "motion": "k2p.motion", "imitation": "k2p.imitation", "finetune": "k2p.finetune"}


def test_every_subpackage_is_listed_in_pyproject():
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = set()
    for folder, name in TOP.items():
        for init in (ROOT / folder).rglob("__init__.py"):
            rel = init.parent.relative_to(ROOT / folder)
            found.add(".".join([name, *rel.parts]))
    assert found == listed


def test_public_names_resolve():
    for name in k2p.motion.__all__:
        assert getattr(k2p.motion, name) is not None


LAZY_PACKAGES = ("k2p.motion.robot", "k2p.motion.world", "k2p.motion.retarget", "k2p.motion.viewer")


@pytest.mark.parametrize("package", LAZY_PACKAGES)
def test_lazy_reexports_resolve_to_the_objects_of_their_modules(package):
    # In a fresh interpreter: every name of __all__ resolves, is the object of the module that
    # defines it, and stays so after the module is imported directly (a submodule named like an
    # export, robot.pinocchio_model, must not replace the function on the package).
    code = (
        "import importlib, inspect\n"
        f"pkg = importlib.import_module({package!r})\n"
        "for sub in {v for v in pkg._EXPORTS.values()}: importlib.import_module(sub, pkg.__name__)\n"
        "for name in pkg.__all__:\n"
        "    obj = getattr(pkg, name)\n"
        "    assert not inspect.ismodule(obj), name\n"
        "    assert obj is getattr(importlib.import_module(pkg._EXPORTS[name], pkg.__name__), name), name\n"
        "assert set(pkg.__all__) <= set(dir(pkg))\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


HEAVY = ("mujoco", "pinocchio", "torch", "viser", "trimesh")


@pytest.mark.parametrize(
    "module",
    [
        "k2p.motion",
        "k2p.motion.formats",
        "k2p.motion.player",
        "k2p.motion.world.actuation",
        "k2p.motion.world.config",
        "k2p.motion.robot.spec",
        "k2p.motion.dataset",
        "k2p.motion.rollout",
        "k2p.motion.command",
        "k2p.motion.world.stand",
        "k2p.motion.interpolate",
        *LAZY_PACKAGES,
    ],
)
def test_light_modules_load_no_engine(module):
    """Numpy-only modules (and the packages' re-exports) load neither MuJoCo nor Pinocchio."""
    code = f"import sys, {module}\nprint(' '.join(h for h in {HEAVY!r} if h in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "", f"importing {module} loads {out.strip()}"


def test_motion_never_imports_torch():
    code = "import sys, k2p.motion, pkgutil, importlib\n"
    code += "import k2p.motion as m\n"
    code += "for info in pkgutil.walk_packages(m.__path__, 'k2p.motion.'):\n"
    code += "    if 'viewer' not in info.name: importlib.import_module(info.name)\n"
    code += "assert 'torch' not in sys.modules, 'torch imported'\n"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_ci_runs_the_readme_test_command():
    readme = (ROOT / "README.md").read_text()
    blocks = re.findall(r"^```[a-z]*\n(.*?)^```", readme, flags=re.S | re.M)
    assert len(blocks) >= 2
    assert "pytest" in blocks[1] and "k2p" in blocks[0]
    assert "torch==2.13.0" in blocks[0] and "torch==2.13.0" in blocks[1]
    assert "awk" in (ROOT / ".ci" / "run").read_text()


def test_ci_fails_a_skip_and_a_missing_chromium(tmp_path):
    """tests/conftest.py: without Chromium a browser test skips; under CI=true it fails, and so
    does any other skip (a missing tool or file is not a reason to skip in CI)."""
    import os
    import shutil

    shutil.copy(ROOT / "tests" / "conftest.py", tmp_path / "conftest.py")
    (tmp_path / "test_tiers.py").write_text(
        "import pytest\n\n"
        "@pytest.mark.browser\ndef test_in_browser():\n    pass\n\n"
        "def test_skips():\n    pytest.skip('the tool is missing')\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("CI", "K2P_CHROMIUM")}
    env["PATH"] = str(tmp_path)  # no chromium on it
    cmd = [
        sys.executable,
        "-m",
        "pytest",
        "-q",
        "-p",
        "no:cacheprovider",
        "--strict-markers",
        "-m",
        "browser or not browser",
        "-o",
        "markers=browser: test",
        str(tmp_path),
    ]
    local = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=tmp_path)
    assert local.returncode == 0 and "2 skipped" in local.stdout, local.stdout
    ci = subprocess.run(cmd, capture_output=True, text=True, env={**env, "CI": "true"}, cwd=tmp_path)
    assert ci.returncode == 1 and "1 failed, 1 error" in ci.stdout, ci.stdout  # the browser test fails in setup
    assert "CI=true: needs headless Chromium" in ci.stdout and "may not skip in CI (the tool is missing)" in ci.stdout

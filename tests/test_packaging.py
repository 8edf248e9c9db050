"""The package layout matches pyproject, and every public name resolves."""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib
from pathlib import Path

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

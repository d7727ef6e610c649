"""Package boundaries: hri never imports sim, scenes or evaluation; sim never imports hri."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def imported_packages(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
        elif isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", "")) in (
                "import_module", "__import__") and node.args and isinstance(node.args[0], ast.Constant):
            names.add(str(node.args[0].value).split(".")[0])
    return names


@pytest.mark.parametrize("package, forbidden", [("hri", {"sim", "scenes", "evaluation"}), ("sim", {"hri"})])
def test_no_forbidden_imports(package, forbidden):
    files = sorted((ROOT / package).rglob("*.py"))
    assert files
    offenders = {str(f.relative_to(ROOT)): sorted(imported_packages(f) & forbidden) for f in files}
    assert not {f: bad for f, bad in offenders.items() if bad}


def test_the_scan_sees_imports(tmp_path):
    sample = tmp_path / "m.py"
    sample.write_text("import sim.world\nfrom evaluation import x\ndef f():\n    import scenes\n"
                      "import importlib\nimportlib.import_module('hri.perception')\n")
    assert imported_packages(sample) == {"sim", "evaluation", "scenes", "importlib", "hri"}

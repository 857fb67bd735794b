"""The house's rules (docs/architecture.md), read off the source: layers point one way, no module reaches
into another package's private module, task modules write no numerics, only dynamics/ builds an
articulation, and tests use public names."""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "backend" / "physanim"
# bottom up; a package may import any package of a lower rank, never one of its own rank or above
RANK = {"models": 1, "dynamics": 2, "simulation": 3, "motion": 3, "spacetime": 4, "control": 4, "tasks": 5,
        "jobs": 6, "api": 7, "cli": 8}
# below everything, importable everywhere
UTILITIES = {"cache", "progress", "settings", "limits", "lifetime", "__init__"}


def modules() -> list[tuple[str, Path]]:
    out = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if "migrations" in path.parts:
            continue
        out.append((path.relative_to(PACKAGE).parts[0].removesuffix(".py"), path))
    return out


def imported(path: Path) -> list[str]:
    """Every module path a file imports ('physanim.x.y'), names from `from m import n` as 'm.n'."""
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out += [node.module] + [f"{node.module}.{a.name}" for a in node.names]
    return out


def test_layers_point_one_way() -> None:
    wrong = []
    for package, path in modules():
        for name in imported(path):
            parts = name.split(".")
            if parts[0] != "physanim" or len(parts) < 2 or parts[1] == package or parts[1].startswith("__"):
                continue
            other = parts[1]
            allowed = other in UTILITIES or (package not in UTILITIES and RANK[other] < RANK[package])
            if not allowed:
                wrong.append(f"{path.relative_to(PACKAGE)} imports {name}")
    assert not wrong, "imports against the layers:\n" + "\n".join(wrong)


def test_no_private_module_of_another_package() -> None:
    wrong = []
    for package, path in modules():
        for name in imported(path):
            parts = name.split(".")
            if parts[0] == "physanim" and len(parts) > 2 and parts[1] != package and \
                    any(p.startswith("_") and not p.startswith("__") for p in parts[2:]):
                wrong.append(f"{path.relative_to(PACKAGE)} imports {name}")
    assert not wrong, "\n".join(wrong)


def test_task_modules_import_no_casadi_and_only_dynamics_builds_an_articulation() -> None:
    for package, path in modules():
        text = path.read_text()
        if package == "tasks":
            assert not any(n.split(".")[0] == "casadi" for n in imported(path)), f"tasks/{path.name} imports casadi"
        if package != "dynamics":
            assert not re.search(r"\barticulation\(", text), f"{path} builds an articulation"


def test_tests_use_public_names() -> None:
    for path in sorted((ROOT / "tests").rglob("*.py")):
        for name in imported(path):
            parts = name.split(".")
            if parts[0] == "physanim":
                private = [p for p in parts[1:] if p.startswith("_") and not p.startswith("__")]
                assert not private, f"{path.relative_to(ROOT)} imports {name}"

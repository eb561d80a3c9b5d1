"""The documentation's references to code resolve: every `path.py:name` in docs/equations.md (and the other
pages) names a file that exists and a function, class, method or module-level name defined in it."""

import ast
import re
from functools import lru_cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
REF = re.compile(r"`((?:irobotics|benchmarks|studies|tests)/[\w/]+\.py):([\w.]+)`")


@lru_cache(maxsize=None)
def _definitions(path: Path) -> frozenset[str]:
    """Dotted names defined in a module: top-level functions / classes / assignments and class members."""
    tree = ast.parse(path.read_text())
    names: set[str] = set()

    def visit(body, prefix: str) -> None:
        for node in body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                names.add(prefix + node.name)
                if isinstance(node, ast.ClassDef):
                    visit(node.body, prefix + node.name + ".")
            elif isinstance(node, ast.Assign):
                names.update(prefix + t.id for t in node.targets if isinstance(t, ast.Name))
            elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                names.add(prefix + node.target.id)

    visit(tree.body, "")
    return frozenset(names)


def _references(page: Path) -> list[tuple[str, str]]:
    return REF.findall(page.read_text())


def test_equations_table_covers_the_four_papers():
    text = (ROOT / "docs" / "equations.md").read_text()
    refs = _references(ROOT / "docs" / "equations.md")
    assert len(refs) >= 80, "docs/equations.md lost its table"
    for paper in ("Wu", "Tsai", "Yu & Chen", "Hwang"):
        assert re.search(rf"^\| {re.escape(paper)} \|", text, flags=re.M), f"no row for {paper}"


@pytest.mark.parametrize("page", sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / "docs").glob("*.md")) + ["README.md"])
def test_code_references_resolve(page):
    bad = []
    for path, name in _references(ROOT / page):
        file = ROOT / path
        if not file.is_file():
            bad.append(f"{path}:{name} (no such file)")
        elif name not in _definitions(file):
            bad.append(f"{path}:{name} (not defined there)")
    assert not bad, f"{page}: unresolved code references:\n" + "\n".join(bad)


def test_a_broken_reference_is_caught(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("| Wu | eq. (4) | mood | `irobotics/envs/homeostatic/mood.py:no_such_function` |")
    ((path, name),) = _references(page)
    assert name not in _definitions(ROOT / path)


PAPERS = re.compile(r"Wu et al|Tsai|Yu and Chen|Hwang|Wang et al|Cai|Alban")
EQUATION = re.compile(r"\beqs?\. ?\(?\d")


def test_modules_that_cite_equations_name_their_paper():
    """Several papers have an eq. (4): a module citing equation numbers names the paper in its docstring."""
    bad = []
    for path in sorted((ROOT / "irobotics").rglob("*.py")):
        src = path.read_text()
        if EQUATION.search(src) and not PAPERS.search(ast.get_docstring(ast.parse(src)) or ""):
            bad.append(path.relative_to(ROOT).as_posix())
    assert not bad, "modules citing equations without naming the paper in their docstring: " + ", ".join(bad)


# the last numbered equation of each implemented paper in the journal text (../shared/papers)
LAST_EQUATION = {"Wu": 8, "Tsai": 41, "Yu & Chen": 31, "Hwang": 3, "Cai": 14, "Alban": 11}


def _covered(text: str) -> dict[str, set[int]]:
    out: dict[str, set[int]] = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if not line.startswith("| ") or len(cells) < 4 or "eq" not in cells[1]:
            continue
        nums = {int(x) for x in re.findall(r"\((\d+)\)", cells[1])}
        for a, b in re.findall(r"\(?(\d+)\)?\s*[-\u2013]\s*\(?(\d+)\)?", cells[1]):
            nums.update(range(int(a), int(b) + 1))
        out.setdefault(cells[0], set()).update(nums)
    return out


def test_every_numbered_equation_has_a_row():
    covered = _covered((ROOT / "docs" / "equations.md").read_text())
    missing = {p: sorted(set(range(1, n + 1)) - covered.get(p, set())) for p, n in LAST_EQUATION.items()}
    assert not any(missing.values()), f"equations without a row in docs/equations.md: {missing}"
    assert _covered("| Wu | eqs. (1)-(3) | x | y |\n| Wu | eq. (5) | x | y |")["Wu"] == {1, 2, 3, 5}

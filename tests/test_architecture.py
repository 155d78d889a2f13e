"""The layering of the three packages, read from their source.

Bottom up: the tracer core (``pochhammer`` without its application modules), then
``signals``, then ``dem``; on top the application: ``pochhammer.study``,
``pochhammer.bench`` and ``pochhammer.cli``. A module may import its own layer and the
layers below, and across packages only public names (no ``_``-prefixed module or name).
"""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
APP = ("pochhammer.study", "pochhammer.bench", "pochhammer.cli", "pochhammer.__main__")
RANK = {"core": 0, "signals": 1, "dem": 2, "app": 3}


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _layer(module: str) -> str | None:
    top = module.split(".")[0]
    if top == "pochhammer":
        return "app" if module.startswith(APP) else "core"
    return top if top in ("signals", "dem") else None


def _imports(path: Path):
    """(line, imported module, names) of every import in a file, relative ones resolved."""
    mod = _module_name(path)
    package = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
    tree = ast.parse(path.read_text(), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield node.lineno, a.name, ()
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module
            yield node.lineno, target, tuple(a.name for a in node.names)


SOURCES = sorted(p for pkg in ("pochhammer", "signals", "dem") for p in (ROOT / pkg).rglob("*.py"))


def _violations():
    out = []
    for path in SOURCES:
        here = _module_name(path)
        mine = _layer(here)
        for line, target, names in _imports(path):
            theirs = _layer(target)
            if theirs is None:
                continue  # numpy, scipy, the standard library, ...
            # `from pochhammer import study` imports a module of the application layer
            for n in names:
                sub = _layer(f"{target}.{n}")
                if sub == "app" and theirs != "app":
                    theirs = "app"
            where = f"{path.relative_to(ROOT)}:{line} imports {target}"
            if RANK[theirs] > RANK[mine]:
                out.append(f"{where}: {mine} must not import from the {theirs} layer above it")
            if target.split(".")[0] != here.split(".")[0]:
                private = [p for p in target.split(".")[1:] if p.startswith("_")]
                private += [n for n in names if n.startswith("_")]
                if private:
                    out.append(f"{where}: private name {private} across packages")
    return out


def test_sources_were_found():
    names = {_module_name(p) for p in SOURCES}
    assert {"pochhammer._tracer", "pochhammer.study.pipeline", "dem._kernels", "signals._theory"} <= names


def test_imports_run_one_way_and_only_public_names_cross_packages():
    assert _violations() == []


@pytest.mark.parametrize("package,line,problem", [
    ("pochhammer", "import dem", "must not import from the dem layer"),
    ("pochhammer", "from pochhammer import study", "must not import from the app layer"),
    ("pochhammer", "from .study import run_study", "must not import from the app layer"),
    ("signals", "import dem", "must not import from the dem layer"),
    ("dem", "from signals._theory import theoretical_signal", "private name"),
    ("dem", "from pochhammer._tracer import solve_roots", "private name"),
    ("dem", "from pochhammer.study import run_study", "must not import from the app layer"),
])
def test_the_checker_catches_a_back_arrow(tmp_path, monkeypatch, package, line, problem):
    """The walk itself can fail: a module with a bad import is reported."""
    fake_root = tmp_path
    (fake_root / package).mkdir()
    bad = fake_root / package / "_bad.py"
    bad.write_text(line + "\n")
    monkeypatch.setattr(sys.modules[__name__], "ROOT", fake_root)
    monkeypatch.setattr(sys.modules[__name__], "SOURCES", [bad])
    found = _violations()
    assert len(found) == 1 and problem in found[0], found


def _fresh(code: str) -> str:
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    return p.stdout.strip()


def test_a_tone_burst_does_not_load_numba():
    out = _fresh("import sys, numpy as np, signals\n"
                 "x = signals.tone_burst(np.linspace(0, 5e-5, 11), 1e5)\n"
                 "print('numba' in sys.modules, float(abs(x).max()) > 0)")
    assert out == "False True"


def test_import_pochhammer_loads_neither_numba_nor_scipy_optimize():
    out = _fresh("import sys, pochhammer\n"
                 "print('numba' in sys.modules, 'scipy.optimize' in sys.modules)")
    assert out == "False False"


def test_library_code_chooses_no_matplotlib_backend():
    """Only a user's script picks a backend; the package draws on the axes it is given
    (or, for ``plot(ax=None)``, on new pyplot axes, as a user at a prompt expects)."""
    assert not [p for p in SOURCES if "matplotlib.use(" in p.read_text()]

"""The documentation stands alone and is complete: every public name on the API page,
no reference to a document outside the repository."""

import importlib
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PUBLIC = ("pochhammer", "pochhammer.checks", "pochhammer.progress", "pochhammer.knak2022",
          "signals", "dem", "pochhammer.study", "pochhammer.bench")


@pytest.mark.parametrize("module", PUBLIC)
def test_every_public_name_is_on_the_api_page(module):
    page = (ROOT / "docs" / "api.md").read_text()
    listed = set(re.findall(r"^::: ([\w.]+)$", page, re.M))
    missing = [n for n in importlib.import_module(module).__all__ if f"{module}.{n}" not in listed]
    assert missing == []


def _texts():
    for pattern in ("pochhammer/**/*.py", "dem/**/*.py", "signals/**/*.py", "docs/**/*.md",
                    "docs/**/*.py", "README.md"):
        yield from ROOT.glob(pattern)


def test_docs_and_docstrings_cite_the_literature_not_outside_documents():
    """The package is read without the design notes it was built from: no pointer to
    them ('SPEC section 2', '../shared/...') in code, docstrings or pages."""
    bad = []
    for path in _texts():
        for i, line in enumerate(path.read_text().splitlines(), 1):
            if re.search(r"\bSPEC\b|\.\./shared|FAMILIES\.md|STYLE\.md", line):
                bad.append(f"{path.relative_to(ROOT)}:{i}: {line.strip()}")
    assert bad == []


def test_the_docs_site_loads_nothing_from_the_network():
    """Math (KaTeX, vendored by the build) and code highlighting (Pygments CSS) are
    served by the site itself: the configuration names no remote script or style."""
    cfg = (ROOT / "mkdocs.yml").read_text()
    assert "highlightjs: false" in cfg and "docs/hooks/katex.py" in cfg
    assert "http://" not in cfg and "https://" not in cfg
    assert (ROOT / "docs" / "css" / "pygments.css").stat().st_size > 1000

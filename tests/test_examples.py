"""The documentation's examples run, as a user would run them, and print what the
examples page shows (docs/examples/output/NAME.txt) and draw its figure."""

import subprocess
import sys
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[1] / "docs"
EXAMPLES = sorted((DOCS / "examples").glob("*.py"))


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_runs_and_prints_what_the_docs_show(script, tmp_path):
    p = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stderr
    shown = (DOCS / "examples" / "output" / f"{script.stem}.txt").read_text()
    assert p.stdout == shown, "the examples page shows another output: regenerate it"
    assert (tmp_path / f"{script.stem}.png").stat().st_size > 0
    assert (DOCS / "figures" / "examples" / f"{script.stem}.png").is_file()


def test_every_example_is_on_the_examples_page():
    page = (DOCS / "examples.md").read_text()
    assert {p.stem for p in EXAMPLES} >= {"curves_own_rod", "dem_one_run", "rss_table_own_spacings"}
    for p in EXAMPLES:
        for part in (f'"{p.name}"', f"output/{p.stem}.txt", f"figures/examples/{p.stem}.png"):
            assert part in page, (p.stem, part)

"""MkDocs hook: vendor KaTeX into the built site, so equations render with no network.

KaTeX comes from the npm registry (``npm install katex@KATEX_VERSION``) the first time the
docs are built, into ``docs/.katex/`` (ignored by git and by MkDocs); its scripts, style
sheet and fonts are copied into ``site/vendor/katex/``. The pages load them from there
(``extra_javascript`` / ``extra_css`` in mkdocs.yml), never from a CDN. To use a KaTeX
already on disk, set ``POCHHAMMER_KATEX_DIST`` to its ``dist`` folder.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

from mkdocs.exceptions import PluginError

KATEX_VERSION = "0.16.47"
CACHE = Path(__file__).resolve().parents[1] / ".katex"
FILES = ("katex.min.js", "katex.min.css", "contrib/auto-render.min.js")


def _dist() -> Path:
    given = os.environ.get("POCHHAMMER_KATEX_DIST")
    if given:
        dist = Path(given)
    else:
        dist = CACHE / "node_modules" / "katex" / "dist"
        if not (dist / FILES[0]).is_file():
            npm = shutil.which("npm")
            if npm is None:
                raise PluginError("the docs need KaTeX from the npm registry, and npm is not "
                                  "installed (or set POCHHAMMER_KATEX_DIST to a KaTeX dist folder)")
            CACHE.mkdir(exist_ok=True)
            subprocess.run([npm, "install", "--no-audit", "--no-fund", "--silent", "--prefix",
                            str(CACHE), f"katex@{KATEX_VERSION}"], check=True)
    missing = [f for f in FILES if not (dist / f).is_file()]
    if missing:
        raise PluginError(f"KaTeX dist folder {dist} lacks {missing}")
    return dist


def on_post_build(config, **kwargs):
    dist = _dist()
    out = Path(config["site_dir"]) / "vendor" / "katex"
    for f in FILES:
        (out / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(dist / f, out / f)
    shutil.copytree(dist / "fonts", out / "fonts", dirs_exist_ok=True)

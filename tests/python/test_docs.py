"""The documentation cannot rot: every code block in docs/ runs when the site is built
(markdown-exec, ``exec="on"``), or shows a Rust example that scripts/test runs. The notebooks are jupytext percent scripts that mkdocs-jupyter executes."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FENCE = re.compile(r"^```([^\n]*)\n(.*?)^```", re.M | re.S)


def examples_ci_runs():
    """The snippet includes of the Rust examples that scripts/test runs."""
    script = (ROOT / "scripts/test").read_text()
    runs = re.findall(r"^target/debug/examples/(\w+)$", script, re.M)
    return {f'--8<-- "crates/sweptwing-core/examples/{name}.rs"\n' for name in runs}


def test_every_docs_code_block_runs():
    allowed = examples_ci_runs()
    pages = sorted((ROOT / "docs").rglob("*.md"))
    assert len(pages) >= 10
    unrun = []
    for page in pages:
        if page.name == "MODEL.md":  # the spec: equations, no commands
            continue
        for info, body in FENCE.findall(page.read_text()):
            if 'exec="on"' in info or body in allowed:
                continue
            unrun.append(f"{page.relative_to(ROOT)}: ```{info}")
    assert not unrun, f"code blocks that the docs build does not run: {unrun}"


def test_the_notebooks_are_in_the_site_and_executed():
    config = (ROOT / "mkdocs.yml").read_text()
    assert "execute: true" in config and "allow_errors: false" in config
    notebooks = sorted((ROOT / "docs/notebooks").glob("*.py"))
    assert len(notebooks) >= 2
    for nb in notebooks:
        assert nb.read_text().count("# %%") >= 4, nb
        assert f"notebooks/{nb.name}" in config, nb

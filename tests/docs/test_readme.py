"""The README's Python example runs as written, shows what the code gives, and its links hold.

The tutorials live on the docs pages (``docs/*.rst``); tests/docs/test_docs_pages.py runs their
examples.
"""

import re
from pathlib import Path

import raypile  # noqa: F401  (imported at collection, as by the other test modules)

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"


def _python_blocks():
    return re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def test_readme_example_runs(tmp_path, monkeypatch):
    blocks = _python_blocks()
    assert len(blocks) >= 1
    monkeypatch.chdir(tmp_path)
    namespace = {}
    for block in blocks:
        exec(compile(block, str(README), "exec"), namespace)  # noqa: S102
    # the values the example shows in its comment: FPA's slopes, amplitudes, R and T at
    # phi = 30, rounded to 3 decimals; they differ from the shown ones by at most 3.5e-4
    # (c1 = 0.57735), and the tolerance is 5x that
    fpa = namespace["fpa"]
    shown = {"c1": 0.577, "c2": -1.732, "A1": 0.75, "A2": 0.25, "R": -1.0, "T": 2.0}
    for name, value in shown.items():
        assert abs(getattr(fpa, name) - value) < 2e-3, (name, getattr(fpa, name))
    # "the base carries exactly the weight": the pile's own check is 1e-9
    part = namespace["part"]
    force = part.base_force()
    fz, fx = force.fz, force.fx
    assert abs(fz - part.weight) <= 1e-9 * part.weight and abs(fx) <= 1e-9 * part.weight


def test_readme_is_short_and_keeps_its_commands():
    text = README.read_text()
    assert len(text.splitlines()) <= 200  # issue 20: the tutorials live on the docs pages
    for command in (
        "python3 -m venv .venv && .venv/bin/pip install . && .venv/bin/raypile gallery "
        "--out gallery_out",
        'python3 -m venv .venv && .venv/bin/pip install ".[test]" && .venv/bin/python -m '
        "pytest -n auto",
        '.venv/bin/python -m pytest -n auto -m "not slow"',
    ):
        assert command in text, command


def test_readme_links_point_to_files():
    links = re.findall(r"\]\(([^)#\s]+)\)", README.read_text())
    local = [link for link in links if "://" not in link]
    assert any(link.startswith("docs/") and link.endswith(".rst") for link in local)
    missing = [link for link in local if not (ROOT / link).exists()]
    assert missing == [], missing


def test_readme_links_every_docs_page():
    text = README.read_text()
    pages = sorted(p.name for p in (ROOT / "docs").glob("*.rst") if p.name != "index.rst")
    unlinked = [page for page in pages if f"](docs/{page})" not in text]
    assert unlinked == [], f"README.md does not link to {unlinked}"

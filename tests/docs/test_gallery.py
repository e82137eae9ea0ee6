"""Every gallery script runs headless, and the CLI renders them."""

import subprocess
import sys

import pytest

from raypile.cli import gallery_scripts, main

SCRIPTS = gallery_scripts()


def test_gallery_is_there():
    assert len(SCRIPTS) >= 4
    for s in SCRIPTS:
        doc = s.read_text().lstrip()
        assert doc.startswith('"""') and len(doc.splitlines()[0]) > 15
        head = doc.split('"""')[1]
        assert "Fig" in head or "Beyond the paper" in head  # says what it reproduces
        title, underline = head.splitlines()[:2]
        # sphinx-gallery makes the first line a section title (a short underline fails -W)
        assert set(underline) == {"="} and len(underline) >= len(title), s.name


@pytest.mark.slow
@pytest.mark.parametrize("script", SCRIPTS, ids=[s.stem for s in SCRIPTS])
def test_gallery_script_renders(script, tmp_path):
    assert main(["gallery", "--out", str(tmp_path), "--only", script.stem, "--dpi", "40"]) == 0
    pngs = list(tmp_path.glob("*.png"))
    assert pngs and all(p.stat().st_size > 5000 for p in pngs)


@pytest.mark.slow
def test_cli_errors_are_one_line(tmp_path):
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "raypile.cli",
            "gallery",
            "--out",
            str(tmp_path),
            "--only",
            "no-such-figure",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "no gallery script" in r.stderr

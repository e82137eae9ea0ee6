"""The static part of docs/check_site.py on a tiny synthetic site (no browser, no Sphinx)."""

import importlib.util
from pathlib import Path

import pytest

_spec = importlib.util.spec_from_file_location(
    "check_site", Path(__file__).resolve().parents[2] / "docs" / "check_site.py"
)
check_site = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(check_site)

FIGURE = '<img src="../_images/fig.png" class = "sphx-glr-single-img"/>'


def _site(root, index_body, api_ids=("raypile.Pile",), figure=FIGURE):
    (root / "sub").mkdir(parents=True)
    (root / "auto_gallery").mkdir()
    (root / "_images").mkdir()
    (root / "_images" / "fig.png").write_bytes(b"\x89PNG")
    (root / "index.html").write_text(f'<html><body id="top">{index_body}</body></html>')
    (root / "page.html").write_text(
        '<html><body><section id="sec"><a name="old-anchor"></a>'
        + "".join(f'<dt id="{i}">x</dt>' for i in api_ids)
        + '<a href="index.html#top">up</a></section></body></html>'
    )
    (root / "sub" / "index.html").write_text('<html><a href="../page.html#sec">p</a></html>')
    (root / "auto_gallery" / "plot_a.html").write_text(f"<html>{figure}</html>")
    return root


GOOD_LINKS = (
    '<a href="page.html#sec">a</a> <a href="page.html#old-anchor">b</a>'
    '<a href="#top">c</a> <a href="sub/">d</a> <a href="./sub/index.html">e</a>'
    '<a href="https://example.org/nope.html#x">ext</a> <a href="mailto:a@b.c">m</a>'
    '<a href="page.html?x=1#sec">q</a> <link rel="stylesheet" href="page.html">'
)


def test_a_good_site_passes(tmp_path):
    root = _site(tmp_path / "site", GOOD_LINKS)
    assert check_site.static_checks(root, ["Pile"]) == []


@pytest.mark.parametrize(
    "link, expected",
    [
        ('<a href="missing.html">x</a>', "no such file"),
        ('<a href="page.html#nowhere">x</a>', "no id 'nowhere' in page.html"),
        ('<a href="#nowhere">x</a>', "no id 'nowhere' in index.html"),
        ('<a href="sub/nothing/">x</a>', "no such file"),
        ('<a href="../outside.html">x</a>', "points outside the site"),
        ('<img src="_images/gone.png">', "broken src '_images/gone.png'"),
        ('<script src="_static/gone.js"></script>', "broken src"),
    ],
)
def test_each_broken_link_is_reported(tmp_path, link, expected):
    root = _site(tmp_path / "site", GOOD_LINKS + link)
    failures = check_site.static_checks(root, ["Pile"])
    assert len(failures) == 1 and expected in failures[0], failures
    assert failures[0].startswith("index.html:")


def test_a_missing_public_name_is_reported(tmp_path):
    root = _site(tmp_path / "site", GOOD_LINKS)
    failures = check_site.static_checks(root, ["Pile", "Cone"])
    assert failures == ["API: raypile.Cone is not documented (no element with id 'raypile.Cone')"]


def test_a_gallery_page_without_its_figure_is_reported(tmp_path):
    root = _site(tmp_path / "site", GOOD_LINKS, figure="<p>no figure</p>")
    failures = check_site.static_checks(root, ["Pile"])
    assert failures == ["auto_gallery/plot_a.html: gallery example shows no figure"]


def test_a_site_without_gallery_or_front_page_fails(tmp_path):
    root = _site(tmp_path / "site", GOOD_LINKS)
    (root / "auto_gallery" / "plot_a.html").unlink()
    assert check_site.static_checks(root, ["Pile"]) == [
        "gallery: no example pages (auto_gallery/plot_*.html)"
    ]
    (root / "index.html").unlink()
    with pytest.raises(check_site.SetupError, match="build the site first"):
        check_site.static_checks(root, ["Pile"])

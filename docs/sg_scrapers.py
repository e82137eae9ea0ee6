"""A sphinx-gallery image scraper that shows each script's figures once, at its end.

The gallery scripts make their figure in the first ``# %%`` cell and draw into it in the
following cells, as ``raypile gallery`` renders them (figures saved when the script ends).
sphinx-gallery's default matplotlib scraper saves and closes every open figure after each
cell, which would show an empty frame after the first cell and lose what later cells draw.
This scraper leaves the figures open until the script's last code cell and then hands over
to the standard matplotlib scraper, so every example page shows the finished figures.
"""

from __future__ import annotations

from sphinx_gallery.py_source_parser import split_code_and_text_blocks
from sphinx_gallery.scrapers import matplotlib_scraper


def _last_code_line(src_file) -> int:
    _, blocks = split_code_and_text_blocks(src_file)
    return max(b[2] for b in blocks if b[0] == "code" and b[1].strip())


def figures_at_end(block, block_vars, gallery_conf, **kwargs):
    """Scrape matplotlib figures only after the last code block of the script."""
    if block[2] < _last_code_line(block_vars["src_file"]):
        return ""
    return matplotlib_scraper(block, block_vars, gallery_conf, **kwargs)

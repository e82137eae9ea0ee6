"""Check the built documentation site as a reader sees it.

Usage (from the repository root, after building the site)::

    python docs/check_site.py docs/_build/html --screenshots DIR

Two parts:

* **Static checks** (standard library only): every local ``href`` (and ``src``) of every page
  resolves to an existing file inside the site, and a ``#fragment`` to an element with that
  id in the target page; every name in ``raypile.__all__`` is documented somewhere (an
  element with id ``raypile.<name>``); every gallery example page shows a figure.
* **Browser checks** (selenium with headless Chromium): every page loads, every ``<img>``
  renders (``complete && naturalWidth > 0``), and no page logs a JavaScript console error
  (level SEVERE). The site is served from a local HTTP server, as a web host would serve it.
  Screenshots of the front page and of one gallery example go into ``--screenshots``.

Exits 0 if everything passes, 1 listing every failure, 2 if the site or the browser is
missing. ``--no-browser`` runs the static checks only.
"""

from __future__ import annotations

import argparse
import functools
import http.server
import os
import shutil
import sys
import threading
import time
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

EXTERNAL_SCHEMES = {"http", "https", "mailto", "javascript", "data", "ftp", "tel"}
CHROME_FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"]
WINDOW = (1200, 800)


class SetupError(RuntimeError):
    """The site or the browser is not there: nothing could be checked."""


# -- static part ------------------------------------------------------------------------------


class _PageParser(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.links: list[tuple[str, str]] = []  # (attribute, url)
        self.figures = 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "a" and a.get("name"):
            self.ids.add(a["name"])
        if a.get("href") is not None:
            self.links.append(("href", a["href"]))
        if tag in ("img", "script", "iframe", "source") and a.get("src"):
            self.links.append(("src", a["src"]))
        if (
            tag == "img"
            and "sphx-glr" in (a.get("class") or "")
            and "thumb" not in (a.get("class") or "")
        ):
            self.figures += 1


@functools.cache
def parse_page(path: Path) -> _PageParser:
    p = _PageParser()
    p.feed(path.read_text(encoding="utf-8", errors="replace"))
    return p


def html_pages(root: Path) -> list[Path]:
    """The pages of the site: every .html file except theme templates copied to _static."""
    return sorted(
        p
        for p in root.rglob("*.html")
        if p.is_file() and not p.relative_to(root).parts[0].startswith(("_static", "_sources"))
    )


def _resolve(root: Path, page: Path, url: str) -> tuple[Path | None, str, str | None]:
    """(target file or None if external, fragment, error message or None)."""
    parts = urlsplit(url)
    if parts.scheme in EXTERNAL_SCHEMES or url.startswith("//"):
        return None, "", None
    if parts.scheme:
        return None, "", f"unsupported link scheme {parts.scheme!r}"
    path, fragment = unquote(parts.path), unquote(parts.fragment)
    if not path:
        return page, fragment, None
    target = (root / path.lstrip("/")) if path.startswith("/") else (page.parent / path)
    target = Path(os.path.normpath(target))
    try:
        target.relative_to(root)
    except ValueError:
        return target, fragment, "points outside the site"
    if target.is_dir():
        target = target / "index.html"
    if not target.is_file():
        return target, fragment, "no such file"
    return target, fragment, None


def check_links(root: Path) -> list[str]:
    """Every local href/src resolves, and every #fragment names an id of its target."""
    root = Path(root).resolve()
    failures = []
    for page in html_pages(root):
        rel = page.relative_to(root)
        for attr, url in parse_page(page).links:
            target, fragment, error = _resolve(root, page, url.strip())
            if target is None and error is None:
                continue
            if error:
                failures.append(f"{rel}: broken {attr} {url!r} ({error})")
                continue
            if fragment and target.suffix == ".html" and fragment not in parse_page(target).ids:
                failures.append(
                    f"{rel}: broken {attr} {url!r} (no id {fragment!r} in "
                    f"{target.relative_to(root)})"
                )
    return failures


def all_ids(root: Path) -> set[str]:
    ids: set[str] = set()
    for page in html_pages(Path(root).resolve()):
        ids |= parse_page(page).ids
    return ids


def check_api(root: Path, names) -> list[str]:
    """Every public name is documented: an element with id ``raypile.<name>``."""
    ids = all_ids(root)
    return [
        f"API: raypile.{n} is not documented (no element with id 'raypile.{n}')"
        for n in names
        if f"raypile.{n}" not in ids
    ]


def gallery_pages(root: Path) -> list[Path]:
    return sorted(Path(root).resolve().glob("auto_gallery/plot_*.html"))


def check_gallery(root: Path) -> list[str]:
    """The gallery is there and every example page shows at least one figure."""
    pages = gallery_pages(root)
    if not pages:
        return ["gallery: no example pages (auto_gallery/plot_*.html)"]
    root = Path(root).resolve()
    return [
        f"{p.relative_to(root)}: gallery example shows no figure"
        for p in pages
        if parse_page(p).figures == 0
    ]


def static_checks(root: Path, names) -> list[str]:
    root = Path(root).resolve()
    parse_page.cache_clear()  # pages may have changed since an earlier call
    if not (root / "index.html").is_file():
        raise SetupError(f"{root} has no index.html: build the site first.")
    return check_links(root) + check_api(root, names) + check_gallery(root)


# -- browser part -------------------------------------------------------------------------------


def find_browser() -> tuple[str, str]:
    """Paths of the Chromium binary and of chromedriver, or a SetupError saying what to do."""
    browser = next(
        (b for b in map(shutil.which, ("chromium", "chromium-browser", "google-chrome")) if b),
        None,
    )
    driver = shutil.which("chromedriver")
    missing = [n for n, p in (("chromium", browser), ("chromedriver", driver)) if not p]
    if missing:
        raise SetupError(
            f"{' and '.join(missing)} not found on PATH. On Debian/Ubuntu: "
            "apt-get update && apt-get install -y chromium chromium-driver "
            "(or run with --no-browser for the static checks only)."
        )
    return browser, driver


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def serve(root: Path) -> tuple[http.server.ThreadingHTTPServer, str]:
    handler = functools.partial(_QuietHandler, directory=str(root))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://127.0.0.1:{server.server_address[1]}/"


_BROKEN_IMAGES_JS = """
const imgs = Array.from(document.images);
return imgs.filter(i => !(i.complete && i.naturalWidth > 0))
           .map(i => i.getAttribute('src') || '(no src)');
"""
_PENDING_JS = "return Array.from(document.images).filter(i => !i.complete).length;"
# On a gallery page, scroll the first figure to the middle of the screen.
_SHOW_FIGURE_JS = """
const fig = document.querySelector('img.sphx-glr-single-img, img.sphx-glr-multi-img');
if (fig) { fig.scrollIntoView({block: 'center'}); }
"""
_EAGER_JS = "document.querySelectorAll('img[loading=lazy]').forEach(i => i.loading = 'eager');"


def browser_checks(root: Path, screenshots: Path | None, timeout: float = 30.0) -> list[str]:
    from selenium import webdriver
    from selenium.common.exceptions import WebDriverException
    from selenium.webdriver.chrome.service import Service

    browser, driver_path = find_browser()
    options = webdriver.ChromeOptions()
    options.binary_location = browser
    for flag in CHROME_FLAGS + [f"--window-size={WINDOW[0]},{WINDOW[1]}"]:
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    root = Path(root).resolve()
    server, base = serve(root)
    failures: list[str] = []
    driver = webdriver.Chrome(service=Service(driver_path), options=options)
    try:
        driver.set_page_load_timeout(timeout)
        driver.set_window_size(*WINDOW)
        for page in html_pages(root):
            rel = page.relative_to(root).as_posix()
            try:
                driver.get(base + rel)
                state = driver.execute_script("return document.readyState")
                body = driver.execute_script("return document.body ? 1 : 0")
                if state != "complete" or not body or driver.current_url.startswith("chrome-"):
                    failures.append(f"{rel}: page did not load (readyState {state!r})")
                    continue
                driver.execute_script(_EAGER_JS)
                end = time.monotonic() + timeout
                while driver.execute_script(_PENDING_JS) and time.monotonic() < end:
                    time.sleep(0.05)
                for src in driver.execute_script(_BROKEN_IMAGES_JS):
                    failures.append(f"{rel}: image does not render: {src}")
                for entry in driver.get_log("browser"):
                    if entry.get("level") == "SEVERE":
                        failures.append(f"{rel}: console error: {entry.get('message')}")
            except WebDriverException as e:
                failures.append(f"{rel}: page did not load ({e.msg or type(e).__name__})")
        if screenshots is not None:
            screenshots.mkdir(parents=True, exist_ok=True)
            shots = {"front_page.png": "index.html"}
            example = gallery_pages(root)
            if example:
                fig5 = [p for p in example if "fig5" in p.name]
                shots["gallery_example.png"] = (fig5 or example)[0].relative_to(root).as_posix()
            # Make the viewport (not the window) WINDOW, so screenshots are that size.
            inner = driver.execute_script("return [window.innerWidth, window.innerHeight]")
            outer = driver.get_window_size()
            driver.set_window_size(
                outer["width"] + WINDOW[0] - inner[0], outer["height"] + WINDOW[1] - inner[1]
            )
            for name, rel in shots.items():
                driver.get(base + rel)
                driver.execute_script(_SHOW_FIGURE_JS)
                if not driver.save_screenshot(str(screenshots / name)):
                    failures.append(f"screenshot of {rel} could not be saved")
    finally:
        driver.quit()
        server.shutdown()
    return failures


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("site", type=Path, help="the built HTML site, e.g. docs/_build/html")
    ap.add_argument("--screenshots", type=Path, help="folder for the screenshots")
    ap.add_argument("--no-browser", action="store_true", help="static checks only")
    args = ap.parse_args(argv)
    # The names to look for are those of the raypile next to this script (the one documented).
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    import raypile

    root = args.site.resolve()
    t0 = time.monotonic()
    try:
        failures = static_checks(root, raypile.__all__)
        pages = len(html_pages(root))
        if not args.no_browser:
            failures += browser_checks(root, args.screenshots)
    except SetupError as e:
        print(f"check_site: {e}", file=sys.stderr)
        return 2
    took = time.monotonic() - t0
    if failures:
        counts = dict.fromkeys(failures, 0)  # one line per distinct failure, in order
        for f in failures:
            counts[f] += 1
        print(f"check_site: {len(failures)} failure(s) in {pages} pages ({took:.1f} s):")
        for f, n in counts.items():
            print(f"  - {f}" + (f" (x{n})" if n > 1 else ""))
        return 1
    what = "static checks" if args.no_browser else "static and browser checks"
    print(f"check_site: {pages} pages pass the {what} ({took:.1f} s).")
    return 0


if __name__ == "__main__":
    sys.exit(main())

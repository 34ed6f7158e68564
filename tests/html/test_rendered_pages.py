"""Every rendered page of the book, opened offline from ``file://`` in headless Chromium.

Run by ``make check-html`` after the book is built (``make html`` or ``make book``).  For each page:
every formula typeset by MathJax (as many ``mjx-container`` elements as math nodes, no
``mjx-merror``), every image loaded, no console error, every internal link and anchor resolves, and
no request leaves ``file://``, no table is wider than the text column at 1280 px and glued values are
set in the body font.  A screenshot of each page goes to ``_build/screenshots/``.
"""
from __future__ import annotations

import re
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

ROOT = Path(__file__).resolve().parents[2]
HTML = ROOT / "_build" / "html"
SHOTS = ROOT / "_build" / "screenshots"
CHROMIUM = "/usr/bin/chromium"
#: pages Sphinx generates for navigation only (no content of the book)
SKIP = {"genindex.html", "search.html"}
PAGES = sorted(p for p in HTML.rglob("*.html") if "_static" not in p.parts and p.name not in SKIP) \
    if HTML.is_dir() else []
LOCAL = ("file:", "data:", "blob:", "about:")
_ID = re.compile(r'\bid="([^"]+)"')
_REDIRECT = re.compile(r'<meta http-equiv="Refresh" content="0; url=([^"]+)"', re.I)


@pytest.fixture(scope="module")
def browser():
    if not PAGES:
        pytest.fail(f"no rendered book under {HTML}: run `make html` first")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=[
            "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            "--allow-file-access-from-files"])
        yield b
        b.close()


def _ids(path: Path, cache: dict) -> set[str]:
    if path not in cache:
        cache[path] = set(_ID.findall(path.read_text(errors="replace")))
    return cache[path]


_ID_CACHE: dict = {}


@pytest.mark.parametrize("page", PAGES, ids=[str(p.relative_to(HTML)) for p in PAGES])
def test_page_renders_offline(browser, page):
    redirect = _REDIRECT.search(page.read_text(errors="replace"))
    if redirect:  # the root index.html only forwards to the first page
        assert (page.parent / redirect.group(1)).exists(), f"redirect to a missing page {redirect.group(1)}"
        return
    ctx = browser.new_context(viewport={"width": 1280, "height": 900}, offline=True)
    pg = ctx.new_page()
    errors, remote = [], []
    pg.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    pg.on("pageerror", lambda e: errors.append(str(e)))
    pg.on("request", lambda r: remote.append(r.url) if not r.url.startswith(LOCAL) else None)
    pg.goto(page.as_uri(), wait_until="load")
    has_mathjax = pg.evaluate("() => typeof window.MathJax !== 'undefined' && !!window.MathJax.startup")
    n_math = pg.evaluate("() => document.querySelectorAll('span.math, div.math').length")
    if n_math:
        assert has_mathjax, "page has math but MathJax did not load"
        pg.evaluate("() => MathJax.startup.promise")
    n_mjx = pg.evaluate("() => document.querySelectorAll('mjx-container').length")
    n_err = pg.evaluate("() => document.querySelectorAll('mjx-merror').length")
    broken = pg.evaluate("""() => Array.from(document.images)
        .filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.getAttribute('src'))""")
    hrefs = pg.evaluate("() => Array.from(document.querySelectorAll('a[href]')).map(a => a.getAttribute('href'))")
    # tables wider than their column (content scrolled out of sight) and glued values set in bold
    wide = pg.evaluate("""() => Array.from(document.querySelectorAll('article table'))
        .filter(t => t.scrollWidth > t.parentElement.clientWidth + 1)
        .map(t => (t.querySelector('th, td') || t).textContent.trim().slice(0, 40))""")
    bold = pg.evaluate("""() => Array.from(document.querySelectorAll('span.pasted-text'))
        .filter(e => !e.closest('strong, b, th, h1, h2, h3, h4') && Number(getComputedStyle(e).fontWeight) >= 600)
        .length""")
    SHOTS.mkdir(parents=True, exist_ok=True)
    pg.screenshot(path=str(SHOTS / (str(page.relative_to(HTML)).replace("/", "__") + ".png")), full_page=True)
    ctx.close()

    assert n_mjx == n_math, f"{n_math} math nodes but {n_mjx} typeset by MathJax"
    assert n_err == 0, f"{n_err} MathJax errors (mjx-merror)"
    assert not broken, f"images not loaded: {broken}"
    assert not errors, f"console errors: {errors}"
    assert not remote, f"requests that leave file://: {remote}"
    assert not wide, f"tables wider than the page's text column at 1280 px (first cells): {wide}"
    assert bold == 0, f"{bold} glued values set in bold outside headings and bold text"
    bad = []
    for h in hrefs:
        u = urlparse(h)
        if u.scheme in ("http", "https", "mailto") or h.startswith("javascript:"):
            continue
        target = page if not u.path else (page.parent / unquote(u.path)).resolve()
        if not target.exists():
            bad.append(h)
            continue
        if u.fragment and target.suffix == ".html" and unquote(u.fragment) not in _ids(target, _ID_CACHE):
            bad.append(h)
    assert not bad, f"internal links that do not resolve: {bad}"

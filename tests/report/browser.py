"""Open a report page in headless Chromium (playwright) and check it as a reader would see it.

:func:`check_page` loads ``index.html`` from disk at one window width, scrolls through it (so
that every lazily loaded image loads), and returns what it found: horizontal overflow outside
the scroll containers, images that did not load, internal links without a target, console
errors, requests that left the report folder, and how many interactive plots were drawn. It
saves a screenshot of the first screen and of the whole page into ``DIR/screenshots/``.

Used by ``test_browser.py``; runnable by hand (``python tests/report/browser.py DIR``).
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path
from urllib.parse import unquote, urlparse

CHROMIUM_CANDIDATES = ("/usr/bin/chromium", "/usr/bin/chromium-browser")

CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]

WIDTHS = {"desktop": 1400, "phone": 400}
"""Window widths, px."""

_OVERFLOW_JS = """
() => {
  const w = document.documentElement.clientWidth;
  const bad = [];
  for (const el of document.body.querySelectorAll('*')) {
    if (el.closest('.scroll') || el.closest('.iplot')) continue;
    const r = el.getBoundingClientRect();
    if (r.width > 0 && r.right > w + 1) {
      bad.push(el.tagName.toLowerCase() + (el.id ? '#' + el.id : '') +
               (el.className && typeof el.className === 'string' ? '.' + el.className : '') +
               ' right=' + Math.round(r.right));
    }
  }
  return {scrollWidth: document.documentElement.scrollWidth, clientWidth: w,
          elements: bad.slice(0, 20)};
}
"""

_IMAGES_JS = """
() => Array.from(document.images).map(i => ({src: i.getAttribute('src'),
                                            complete: i.complete, width: i.naturalWidth}))
"""

_LINKS_JS = """
() => Array.from(document.querySelectorAll('a[href]')).map(a => a.getAttribute('href'))
"""


def chromium() -> str | None:
    """The system's Chromium binary, or None."""
    for c in CHROMIUM_CANDIDATES:
        if Path(c).is_file():
            return c
    return shutil.which("chromium")


def _scroll_through(page) -> None:
    """Scroll to the bottom in screen steps and back (lazy images load on the way)."""
    height = page.evaluate("document.documentElement.scrollHeight")
    step = page.evaluate("window.innerHeight")
    y = 0
    while y < height:
        page.evaluate(f"window.scrollTo(0, {y})")
        page.wait_for_timeout(40)
        y += step
        height = page.evaluate("document.documentElement.scrollHeight")
    page.evaluate("window.scrollTo(0, 0)")


def check_page(browser, folder: Path, name: str, width: int, height: int = 900) -> dict:
    """Open ``folder/index.html`` at ``width`` px and check it (module docstring).

    Returns
    -------
    dict
        ``overflow`` (elements sticking out of the page, outside scroll containers),
        ``scroll_width``, ``client_width``, ``images`` (count), ``broken_images``,
        ``missing_targets`` (links whose anchor or file does not exist), ``console_errors``,
        ``outside_requests`` (requests that were not for files of the report folder),
        ``plots`` (interactive plots on the page) and ``plots_drawn`` (those plotly drew),
        ``screenshots`` (paths written).
    """
    folder = Path(folder).resolve()
    page = browser.new_page(viewport={"width": width, "height": height})
    errors: list[str] = []
    outside: list[str] = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))

    def on_request(req) -> None:
        u = urlparse(req.url)
        if u.scheme == "data":
            return
        if u.scheme != "file" or not Path(unquote(u.path)).resolve().is_relative_to(folder):
            outside.append(req.url)

    page.on("request", on_request)
    page.goto((folder / "index.html").as_uri(), wait_until="load")
    shots = folder / "screenshots"
    shots.mkdir(exist_ok=True)
    first = shots / f"{name}.png"
    page.screenshot(path=str(first))
    _scroll_through(page)
    page.wait_for_function("Array.from(document.images).every(i => i.complete)", timeout=60_000)
    n_plots = page.evaluate("document.querySelectorAll('div.iplot').length")
    if n_plots:
        page.wait_for_function(
            f"document.querySelectorAll('div.iplot .main-svg').length >= {n_plots}",
            timeout=60_000,
        )
    drawn = page.evaluate(
        "Array.from(document.querySelectorAll('div.iplot'))"
        ".filter(d => d.querySelector('.main-svg')).length"
    )
    ov = page.evaluate(_OVERFLOW_JS)
    imgs = page.evaluate(_IMAGES_JS)
    missing = []
    for href in page.evaluate(_LINKS_JS):
        u = urlparse(href)
        if href.startswith("#"):
            target = unquote(href[1:])
            if not page.evaluate("id => document.getElementById(id) !== null", target):
                missing.append(href)
        elif not u.scheme and not (folder / unquote(u.path)).is_file():
            missing.append(href)
    whole = shots / f"{name}-full.png"
    page.screenshot(path=str(whole), full_page=True)
    page.close()
    return {
        "overflow": ov["elements"],
        "scroll_width": ov["scrollWidth"],
        "client_width": ov["clientWidth"],
        "images": len(imgs),
        "broken_images": [i["src"] for i in imgs if not (i["complete"] and i["width"] > 0)],
        "missing_targets": missing,
        "console_errors": errors,
        "outside_requests": outside,
        "plots": n_plots,
        "plots_drawn": drawn,
        "screenshots": [str(first), str(whole)],
    }


def launch(playwright):
    """Headless Chromium of the system (never a downloaded browser build)."""
    return playwright.chromium.launch(executable_path=chromium(), args=CHROMIUM_ARGS)


if __name__ == "__main__":  # python tests/report/browser.py DIR [DIR ...]
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        b = launch(pw)
        for d in sys.argv[1:]:
            for nm, w in WIDTHS.items():
                print(d, nm, check_page(b, Path(d), nm, w))
        b.close()

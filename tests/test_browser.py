"""The built book as a reader meets it: every page in headless Chromium, offline.

For each HTML page of ``_build/html`` served from a local HTTP server, Chromium
(Debian's package, no network: every host but 127.0.0.1 resolves to nothing)
loads the page, runs its scripts, and dumps the DOM and a network log.  Checks:

* no request initiated by the page goes anywhere but 127.0.0.1 (net log);
* every image on the page was served with status 200, and no page resource failed;
* every equation is typeset: MathJax replaced each math element (mjx-container),
  and no raw TeX delimiters remain in the visible text;
* the page logged nothing to the console (no errors, no uncaught exceptions);
* one numbering, the toc's: no title or navigation entry with a second number, a
  link that says "chapter N" / "Section N.M" leads where the toc numbers so, and no
  section number written by hand in the text (this check reads the built HTML and
  needs no browser).

Screenshots of the introduction and of chapter 7 go to ``_build/screenshots``.
``make test`` runs this after ``make book`` with PVIADUCT_BROWSER_TEST=1; run
alone without a built book it is skipped with that reason.
"""

from __future__ import annotations

import functools
import http.server
import json
import os
import re
import shutil
import subprocess
import tempfile
import threading
from pathlib import Path
from urllib.parse import urlparse

import pytest

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "_build" / "html"
SHOTS = ROOT / "_build" / "screenshots"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")

if not (HTML / "index.html").is_file():
    if os.environ.get("PVIADUCT_BROWSER_TEST") == "1":
        raise RuntimeError("no built book in _build/html: run `make book` first")
    pytest.skip("no built book (run `make book`, or `make test` which builds it)",
                allow_module_level=True)


def _need_chromium() -> None:
    if CHROMIUM is None:
        if os.environ.get("PVIADUCT_BROWSER_TEST") == "1":
            raise RuntimeError("chromium is not installed (make test installs Debian's "
                               "package)")
        pytest.skip("chromium not installed")

PAGES = sorted(str(p.relative_to(HTML)) for p in HTML.rglob("*.html")
               if "_static" not in p.parts and "_sources" not in p.parts)

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-default-apps", "--disable-extensions",
         "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1",
         "--enable-logging=stderr", "--v=0", "--virtual-time-budget=20000"]


class _Handler(http.server.SimpleHTTPRequestHandler):
    log: list = []

    def log_request(self, code="-", size="-"):
        _Handler.log.append((self.path.split("?")[0], int(code) if str(code).isdigit() else 0))

    def log_message(self, *args):
        pass


@pytest.fixture(scope="module")
def server():
    handler = functools.partial(_Handler, directory=str(HTML))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    t = threading.Thread(target=httpd.serve_forever, daemon=True)
    t.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()


def _chromium(url: str, *extra: str) -> tuple[str, str, dict]:
    _need_chromium()
    with tempfile.TemporaryDirectory() as tmp:
        netlog = Path(tmp) / "net.json"
        r = subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={tmp}/profile",
                            f"--log-net-log={netlog}", *extra, url],
                           capture_output=True, text=True, timeout=120)
        net = json.loads(netlog.read_text()) if netlog.is_file() else {"events": []}
    return r.stdout, r.stderr, net


def _page_requests(net: dict, origin: str) -> list[str]:
    """URLs of requests started on behalf of the page (initiator = our server)."""
    host = urlparse(origin).hostname
    types = {v: k for k, v in net.get("constants", {}).get("logEventTypes", {}).items()}
    urls = []
    for e in net["events"]:
        if types.get(e.get("type")) != "URL_REQUEST_START_JOB":
            continue
        p = e.get("params", {})
        if host in str(p.get("initiator", "")) or host in str(p.get("network_isolation_key", "")):
            urls.append(p["url"])
    return urls


def _visible_text(dom: str) -> str:
    dom = re.sub(r"(?is)<(script|style|pre|code|mjx-container|mjx-assistive-mml|textarea)\b.*?</\1>", " ", dom)
    dom = re.sub(r"(?s)<[^>]+>", " ", dom)
    return dom


@pytest.mark.parametrize("page", PAGES)
def test_page_offline_images_math_console(server, page):
    _Handler.log.clear()
    url = f"{server}/{page}"
    dom, err, net = _chromium(url, "--dump-dom")
    assert "<body" in dom, f"{page}: Chromium returned no DOM\n{err[-2000:]}"
    # 1. nothing leaves localhost
    requests = _page_requests(net, server)
    outside = [u for u in requests if urlparse(u).hostname not in ("127.0.0.1", "localhost")
               and not u.startswith(("data:", "blob:", "about:", "chrome"))]
    assert not outside, f"{page}: requests leave localhost: {outside}"
    # 2. images and every resource served
    failed = [(p, c) for p, c in _Handler.log if c >= 400 and not p.endswith("favicon.ico")]
    assert not failed, f"{page}: resources failed: {failed}"
    served = {p for p, c in _Handler.log if c == 200}
    base = urlparse(url).path.rsplit("/", 1)[0] + "/"
    for src in re.findall(r'<img[^>]+src="([^"]+)"', dom):
        if src.startswith("data:"):
            continue
        path = urlparse(src).path if src.startswith("http") else os.path.normpath(base + src)
        assert path in served, f"{page}: image {src} was not served"
    # 3. equations typeset, no raw TeX left
    source = (HTML / page).read_text(encoding="utf-8")
    n_math = len(re.findall(r'class="math[ "]', source))
    n_typeset = dom.count("<mjx-container")
    assert n_typeset >= n_math, f"{page}: {n_math} math elements, {n_typeset} typeset"
    text = _visible_text(dom)
    raw = [m for m in (r"\(", r"\)", r"\[", r"\]", "$$", r"\begin{", r"\frac") if m in text]
    assert not raw, f"{page}: raw TeX left on the page: {raw}"
    # 4. no console errors.  Chromium's log does not carry the console level, so an
    #    error is a message that reads like one (uncaught exceptions, failed loads,
    #    errors reported by scripts); the theme's informational messages pass.
    console = [m.group(1) for m in re.finditer(r':CONSOLE[^\]]*\] "(.*)", source:', err)]
    errors = [msg for msg in console
              if re.search(r"Uncaught|Error|error|Failed|failed|not defined|\b404\b|refused", msg)]
    assert not errors, f"{page}: console errors: {errors}"


@pytest.mark.parametrize("page, name", [("book/intro.html", "intro.png"),
                                        ("notebooks/07_example.html", "chapter7.png")])
def test_screenshots(server, page, name):
    SHOTS.mkdir(parents=True, exist_ok=True)
    target = SHOTS / name
    if target.exists():
        target.unlink()
    _chromium(f"{server}/{page}", f"--screenshot={target}", "--window-size=1280,2400",
              "--hide-scrollbars")
    assert target.is_file() and target.stat().st_size > 20_000, f"no screenshot of {page}"


# --------------------------------------------------------------- one numbering
_NUM = r"\d+(?:\.\d+)*"
_MENTION = re.compile(rf"\b([Ss]ections?|[Cc]hapters?)\s+({_NUM})\b")


def _strip(html: str) -> str:
    return re.sub(r"\s+", " ", re.sub(r"(?s)<[^>]+>", "", html)).strip()


@functools.lru_cache(maxsize=1)
def _book_numbers() -> tuple[dict[str, str], dict[tuple[str, str], str]]:
    """The toc's numbers as Sphinx rendered them: page -> number (from the page's
    title) and (page, anchor) -> number (from the numbered headings)."""
    pages, anchors = {}, {}
    for page in PAGES:
        html = (HTML / page).read_text(encoding="utf-8")
        m = re.search(r"<title>(.*?)</title>", html, re.S)
        title = _strip(m.group(1)) if m else ""
        n = re.match(rf"({_NUM})\. ", title)
        if n:
            pages[page] = n.group(1)
        for sec in re.finditer(r'<section id="([^"]+)"[^>]*>\s*<h\d[^>]*>(.*?)</h\d>', html,
                               re.S):
            n = re.match(rf"({_NUM})\. ", _strip(sec.group(2)))
            if n:
                anchors[(page, sec.group(1))] = n.group(1)
    return pages, anchors


@pytest.mark.parametrize("page", PAGES)
def test_one_numbering_the_tocs(page):
    """Chapter and section numbers come from the toc alone: no page title or navigation
    entry carries a second, hand-written number ("9. 9. ..."), no heading starts with
    one, a link that says "chapter N" or "Section N.M" leads to the page or section the
    toc numbers so, and a section number (N.M) is never written by hand in the text."""
    html = (HTML / page).read_text(encoding="utf-8")
    m = re.search(r"<title>(.*?)</title>", html, re.S)
    title = _strip(m.group(1)) if m else ""
    assert not re.match(rf"{_NUM}\. {_NUM}\. ", title), f"{page}: title '{title}'"
    for entry in re.findall(r'<li class="toctree-l\d[^"]*">\s*<a[^>]*>(.*?)</a>', html, re.S):
        text = _strip(entry)
        assert not re.match(rf"{_NUM}\. {_NUM}\. ", text), f"{page}: navigation '{text}'"
    h1 = re.search(r"<h1[^>]*>(.*?)</h1>", html, re.S)
    if h1:
        text = _strip(re.sub(r'<span class="section-number">.*?</span>', "", h1.group(1)))
        assert not re.match(rf"{_NUM}\.? ", text), f"{page}: heading numbered by hand '{text}'"
    pages, anchors = _book_numbers()
    body = re.search(r'(?s)<article[^>]*role="main"[^>]*>(.*)</article>', html)
    body = body.group(1) if body else html
    body = re.sub(r"(?is)<(script|style|pre|code|mjx-container|math)\b.*?</\1>", " ", body)
    wrong = []
    base = page.rsplit("/", 1)[0] + "/" if "/" in page else ""
    for link in re.finditer(r'<a [^>]*href="([^"]*)"[^>]*>(.*?)</a>', body, re.S):
        m = _MENTION.search(_strip(link.group(2)))
        if not m:
            continue
        href = link.group(1)
        target, _, anchor = href.partition("#")
        target = os.path.normpath(base + target) if target else page
        said = m.group(2)
        # a numbered heading, else the numbered page (a label above its title), else
        # an unnumbered page (a heading that names a chapter: it must exist)
        meant = anchors.get((target, anchor)) or pages.get(target)
        if meant is None:
            if "." in said or said not in pages.values():
                wrong.append(f"link '{_strip(link.group(2))}' -> {href}: no such chapter")
        elif meant != said:
            wrong.append(f"link '{_strip(link.group(2))}' -> {href} is numbered {meant}")
    text = re.sub(r'(?s)<a [^>]*href="[^"]*"[^>]*>.*?</a>', " ", body)
    for m in _MENTION.finditer(_strip(text)):
        if "." in m.group(2):
            wrong.append(f"'{m.group(0)}' written by hand (use a cross-reference)")
        elif m.group(2) not in pages.values():
            wrong.append(f"'{m.group(0)}': the toc has no such chapter")
    assert not wrong, f"{page}:\n" + "\n".join(wrong)

"""Checks of a rendered report page, shared by the report tests:

static_links(html)       every href/src of the page names an existing file (relative links)
markdown_images(md)      the PNGs the Markdown twin references (all must exist)
chromium_check(html)     loads a copy of the page with an injected checker script in headless
                         Chromium (--dump-dom): every <img> must be complete with naturalWidth
                         equal to the PNG's width; then a screenshot whose pixels must vary.
"""
import html.parser
import os
import re
import shutil
import struct
import subprocess
import time
import urllib.parse

import numpy as np

CHECKER = """<script>
window.addEventListener('load', function () {
  var imgs = document.images;
  for (var i = 0; i < imgs.length; ++i) {
    var ok = imgs[i].complete && imgs[i].naturalWidth > 0;
    imgs[i].setAttribute('data-check', ok ? 'loaded' : 'broken');
    imgs[i].setAttribute('data-natural-width', String(imgs[i].naturalWidth));
  }
  document.body.setAttribute('data-checked', String(imgs.length));
});
</script>"""


class _Refs(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs, self.imgs = [], []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for key in ("href", "src"):
            if key in a:
                self.refs.append((tag, a[key]))
        if tag == "img":
            self.imgs.append(a)


def _target(base_dir, ref):
    p = urllib.parse.urlparse(ref)
    if p.scheme or p.netloc:
        return None  # not a relative link (none are expected)
    return os.path.normpath(os.path.join(base_dir, urllib.parse.unquote(p.path)))


def static_links(html_path):
    """(refs, problems): every href/src must be relative and point at an existing file."""
    parser = _Refs()
    with open(html_path, encoding="utf-8") as f:
        parser.feed(f.read())
    base = os.path.dirname(os.path.abspath(html_path))
    problems = []
    for tag, ref in parser.refs:
        t = _target(base, ref)
        if t is None:
            problems.append(f"<{tag}> {ref}: not a relative link (the report must work offline)")
        elif not os.path.exists(t):
            problems.append(f"<{tag}> {ref}: broken link ({t} does not exist)")
    return parser, problems


def markdown_images(md_path):
    with open(md_path, encoding="utf-8") as f:
        text = f.read()
    base = os.path.dirname(os.path.abspath(md_path))
    srcs = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    missing = [s for s in srcs if not os.path.exists(os.path.join(base, urllib.parse.unquote(s)))]
    return srcs, missing


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">II", head[16:24])


def chromium():
    return shutil.which("chromium") or shutil.which("chromium-browser")


def _run_chromium(args, scratch, timeout=120):
    exe = chromium()
    home = os.path.join(scratch, "chromium_home")
    os.makedirs(home, exist_ok=True)
    env = dict(os.environ, HOME=home, XDG_CONFIG_HOME=home, XDG_CACHE_HOME=home)
    cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
           "--disable-extensions", "--disable-background-networking",
           f"--user-data-dir={os.path.join(home, 'profile')}"] + args
    t0 = time.monotonic()
    r = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       timeout=timeout, text=True)
    return r, time.monotonic() - t0


def chromium_check(html_path, scratch, png_out=None):
    """Returns (problems, timings). Loads an instrumented copy beside the page (so its
    relative links resolve the same), then (with png_out) screenshots the page itself."""
    problems, timings = [], {}
    html_path = os.path.abspath(html_path)
    with open(html_path, encoding="utf-8") as f:
        page = f.read()
    if "</body>" not in page:
        return ["the page has no </body>"], timings
    probe = os.path.join(os.path.dirname(html_path), "_chromium_check.html")
    with open(probe, "w", encoding="utf-8") as f:
        f.write(page.replace("</body>", CHECKER + "</body>", 1))
    try:
        r, timings["dump_dom_s"] = _run_chromium(
            ["--virtual-time-budget=10000", "--dump-dom", "file://" + probe], scratch)
    finally:
        os.remove(probe)
    dom = r.stdout
    if r.returncode != 0 or "data-checked=" not in dom:
        return [f"chromium --dump-dom failed (exit {r.returncode}): {r.stderr[-800:]}"], timings
    parser = _Refs()
    parser.feed(dom)
    count = int(re.search(r'data-checked="(\d+)"', dom).group(1))
    if count != len(parser.imgs):
        problems.append(f"checker saw {count} images, the DOM has {len(parser.imgs)}")
    base = os.path.dirname(html_path)
    for img in parser.imgs:
        if img.get("data-check") != "loaded":
            problems.append(f"image {img.get('src')} did not load in chromium")
            continue
        w, _ = png_size(os.path.join(base, urllib.parse.unquote(img["src"])))
        if int(img.get("data-natural-width", -1)) != w:
            problems.append(f"image {img.get('src')}: naturalWidth {img.get('data-natural-width')}"
                            f" != PNG width {w}")
    if png_out is None:
        return problems, timings
    r, timings["screenshot_s"] = _run_chromium(
        [f"--screenshot={png_out}", "--window-size=1280,4000", "--hide-scrollbars",
         "file://" + html_path], scratch)
    if r.returncode != 0 or not os.path.exists(png_out):
        problems.append(f"chromium --screenshot failed (exit {r.returncode}): {r.stderr[-800:]}")
        return problems, timings
    import matplotlib.image as mpimg
    pix = mpimg.imread(png_out)[..., :3]
    timings["screenshot_std"] = float(np.std(pix))
    # a blank (single-colour) page has std 0; text, tables and plots give >> 0.01
    if np.std(pix) < 0.02:
        problems.append(f"the screenshot looks blank (pixel std {np.std(pix):.4f})")
    return problems, timings

#!/usr/bin/python3
"""Opens MFVerify's HTML reports in a real browser (headless Chromium) and checks what a reader sees.

    html_reports.py CHROMIUM WORK_DIR PAGE.html...
    html_reports.py --canary CHROMIUM WORK_DIR BROKEN.html   passes when every kind of fault is found

For every page: no console message from the page (an error of a script, a failed load), every
<img> loaded, every inline <svg> laid out with a non-empty box and drawing elements, every local
link pointing at a file that exists; a screenshot of its first screen that is not blank (more
than 2 % of its pixels differ from the page's background white, and more than 2 colours). The
page is loaded in an iframe of a harness page that inspects it once loaded (file:// pages may
read each other with --allow-file-access-from-files) and writes its findings into the DOM that
--dump-dom prints.
Exit 0 when every page passes, 1 otherwise, 77 (skipped) when CHROMIUM cannot be run.
"""
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import urllib.parse
import zlib

CANARY = "--canary" in sys.argv
ARGS = [a for a in sys.argv[1:] if a != "--canary"]
CHROMIUM, WORK = ARGS[0], os.path.abspath(ARGS[1])
PAGES = [os.path.abspath(p) for p in ARGS[2:]]
# What the canary page (tests/cli/data/broken-report.html) must be caught at, every one.
CANARY_FAULTS = ["console: ", "images that did not load", "inline SVGs with nothing drawn", "a link to a file that is not there",
                 "the screenshot is blank"]
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--allow-file-access-from-files",
         "--enable-logging=stderr", "--v=0", "--virtual-time-budget=15000"]

HARNESS = """<!DOCTYPE html><html><body>
<iframe id="page" style="width:1000px;height:1600px" src="PAGE_URL"></iframe>
<script>
const frame = document.getElementById('page');
frame.onload = () => {
  const d = frame.contentDocument;
  const out = {images: 0, broken: [], svgs: 0, empty_svgs: [], links: []};
  if (!d) { out.error = 'the page could not be read'; } else {
    for (const img of d.images) { out.images++; if (!(img.complete && img.naturalWidth > 0)) out.broken.push(img.getAttribute('src')); }
    d.querySelectorAll('svg').forEach((s, k) => {
      out.svgs++;
      const b = s.getBoundingClientRect();
      const drawn = s.querySelectorAll('path, polyline, polygon, line, rect, circle, text').length;
      if (!(b.width > 0 && b.height > 0 && drawn > 0)) out.empty_svgs.push(k);
    });
    d.querySelectorAll('a[href]').forEach(a => out.links.push(a.getAttribute('href')));
  }
  const p = document.createElement('pre');
  p.id = 'result';
  p.textContent = 'RESULT ' + JSON.stringify(out);
  document.body.appendChild(p);
};
</script></body></html>
"""


def png_pixels(path):
    """(width, height, rows of RGB(A) tuples) of an 8-bit non-interlaced PNG, as Chromium writes them."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    at, idat, width = 8, b"", None
    while at < len(data):
        (n,) = struct.unpack(">I", data[at:at + 4])
        kind, body = data[at + 4:at + 8], data[at + 8:at + 8 + n]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                raise ValueError(f"PNG of depth {depth}, colour type {colour}, interlace {interlace}")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        at += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), width * channels, [], bytearray(width * channels)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return width, height, channels, rows


def check_page(page, k):
    problems = []
    url = "file://" + urllib.parse.quote(page)
    harness = os.path.join(WORK, f"harness-{k}.html")
    open(harness, "w").write(HARNESS.replace("PAGE_URL", url))
    r = subprocess.run([CHROMIUM] + FLAGS + ["--dump-dom", "file://" + harness], capture_output=True, text=True, timeout=120)
    found = re.search(r"RESULT (\{.*\})", r.stdout)
    if not found:
        return [f"the harness found nothing (chromium exit {r.returncode}): {r.stderr[-500:]}"]
    result = json.loads(found.group(1).replace("&quot;", '"'))
    if "error" in result:
        problems.append(result["error"])
    for line in r.stderr.splitlines():
        if ":CONSOLE" in line and "harness-" not in line:
            problems.append("console: " + line.split("] ", 1)[-1])
    if result["broken"]:
        problems.append(f"images that did not load: {result['broken']}")
    if result["empty_svgs"]:
        problems.append(f"inline SVGs with nothing drawn (by position): {result['empty_svgs']}")
    for href in result["links"]:
        target = urllib.parse.urlparse(href)
        if target.scheme or target.netloc or not target.path:
            continue  # another site, or an anchor of the page
        if not os.path.exists(os.path.join(os.path.dirname(page), urllib.parse.unquote(target.path))):
            problems.append(f"a link to a file that is not there: {href}")
    shot = os.path.join(WORK, f"shot-{k}.png")
    s = subprocess.run([CHROMIUM] + FLAGS + [f"--screenshot={shot}", "--window-size=1000,1600", url], capture_output=True, text=True,
                       timeout=120)
    if not os.path.exists(shot):
        return problems + [f"no screenshot (chromium exit {s.returncode})"]
    width, height, channels, rows = png_pixels(shot)
    colours, ink = set(), 0
    for line in rows[::4]:
        for x in range(0, width * channels, channels * 4):
            px = tuple(line[x:x + 3])
            colours.add(px)
            ink += px != (255, 255, 255)
    sampled = len(rows[::4]) * len(range(0, width * channels, channels * 4))
    if ink <= 0.02 * sampled or len(colours) <= 2:
        problems.append(f"the screenshot is blank: {ink} of {sampled} sampled pixels not white, {len(colours)} colours ({shot})")
    print(f"{page}: {result['svgs']} SVGs, {result['images']} images, {len(result['links'])} links; "
          f"screenshot {width}x{height}, {100.0 * ink / sampled:.1f} % ink, {len(colours)} colours")
    return problems


def main():
    if shutil.which(CHROMIUM) is None and not os.access(CHROMIUM, os.X_OK):
        print(f"skipped: {CHROMIUM} is not installed (apt-get install chromium)")
        return 77
    os.makedirs(WORK, exist_ok=True)
    failed = 0
    for k, page in enumerate(PAGES):
        if not os.path.exists(page):
            print(f"FAIL {page}: no such page")
            failed += 1
            continue
        problems = check_page(page, k)
        if CANARY:
            missed = [f for f in CANARY_FAULTS if not any(p.startswith(f) for p in problems)]
            print(f"canary {page}: {len(CANARY_FAULTS) - len(missed)} of {len(CANARY_FAULTS)} kinds of fault found"
                  + (f"; missed: {missed}" if missed else ""))
            failed += bool(missed)
            continue
        for p in problems:
            print(f"FAIL {page}: {p}")
        failed += bool(problems)
    if not CANARY:
        print(f"{len(PAGES) - failed} of {len(PAGES)} pages pass in {CHROMIUM}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

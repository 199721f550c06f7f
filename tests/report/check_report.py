"""Trains and runs a sample task with `segue run --report`, checks the report's structure (one plot per
softmax group, quantity and joint, the arm, every check in the table; self-contained), renders it with
headless Chromium, fails on any console message of the page, and keeps the screenshot.

usage: check_report.py --segue BIN --manifest MANIFEST --work DIR --screenshot PNG [--chromium BIN]"""
import argparse
import html.parser
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"check_report: {' '.join(cmd)} exited {r.returncode}:\n{r.stdout}{r.stderr}")
    return r


class Plots(html.parser.HTMLParser):
    """The <svg class="plot"> elements: kind, and the number of points of each path inside."""

    def __init__(self):
        super().__init__()
        self.plots, self.current, self.tags, self.rows = [], None, set(), 0
        self.external = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.add(tag)
        for key in ("src", "href", "xlink:href"):
            if key in a:
                self.external.append(f"<{tag} {key}={a[key]}>")
        if tag == "svg" and "plot" in (a.get("class") or "").split():
            self.current = {"kind": a.get("data-plot"), "paths": []}
            self.plots.append(self.current)
        elif tag == "path" and self.current is not None:
            self.current["paths"].append(len(re.findall(r"[ML]\s*-?\d", a.get("d", ""))))
        elif tag == "tr":
            self.rows += 1

    def handle_endtag(self, tag):
        if tag == "svg":
            self.current = None


def expected_groups(manifest):
    """Softmax groups as docs/manifest.md defines them: explicit `group`s, else the connected components
    of skills linked by shared quantities."""
    skills = manifest["skills"]
    parent = list(range(len(skills)))

    def find(i):
        while parent[i] != i:
            i = parent[i]
        return i

    for i, a in enumerate(skills):
        for j, b in enumerate(skills[:i]):
            if "group" in a or "group" in b:
                linked = a.get("group") == b.get("group") and "group" in a and "group" in b
            else:
                linked = bool(set(a["bind"].values()) & set(b["bind"].values()))
            if linked:
                parent[find(i)] = find(j)
    return len({find(i) for i in range(len(skills))})


def png_pixels(path):
    """(width, height, rows of RGB(A) bytes) of an 8-bit RGB or RGBA PNG."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color = struct.unpack(">IIBB", body[:10])
            if depth != 8 or color not in (2, 6):
                raise ValueError(f"unsupported PNG (depth {depth}, colour type {color})")
            bpp = 3 if color == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw, stride, rows, prev = zlib.decompress(idat), width * bpp, [], bytearray(width * bpp)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b, c = prev[x], prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows


def console_messages(stderr):
    # Chromium logs page console messages as "INFO:CONSOLE(line)]" (older) or "INFO:CONSOLE:line]"
    return [line for line in stderr.splitlines() if re.search(r":CONSOLE[(:]", line) or "Uncaught" in line]


def render(chromium, page, screenshot):
    profile = tempfile.mkdtemp(prefix="segue-chromium-")
    try:
        cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               f"--user-data-dir={profile}", f"--screenshot={screenshot}", "--window-size=1400,3000",
               "--enable-logging=stderr", "--v=0", "file://" + os.path.abspath(page)]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
        return r.returncode, r.stderr
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--segue", required=True)
    ap.add_argument("--manifest", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--screenshot", required=True)
    ap.add_argument("--chromium", default=shutil.which("chromium") or shutil.which("chromium-browser"))
    args = ap.parse_args()
    failures = []
    os.makedirs(args.work, exist_ok=True)

    # 1. the report of a real run, both ways: `segue run --report` and `segue report DIR`
    model = os.path.join(args.work, "model.json")
    out = os.path.join(args.work, "run")
    run([args.segue, "train", args.manifest, "-o", model, "--quiet"])
    r = subprocess.run([args.segue, "run", args.manifest, "--model", model, "-o", out, "--report", "--quiet"],
                       capture_output=True, text=True)
    if r.returncode not in (0, 1):
        sys.exit(f"check_report: segue run --report exited {r.returncode}: {r.stderr}")
    page = os.path.join(out, "report.html")
    from_run = open(page).read()
    run([args.segue, "report", out, "--model", model, "--quiet"])
    if open(page).read() != from_run:
        failures.append("segue report DIR --model M differs from segue run --report")

    # 2. structure: every plot present and drawn, every check in the table, nothing external
    manifest = json.load(open(args.manifest))
    header = open(os.path.join(out, "trajectory.csv")).readline().strip().split(",")
    robot = manifest["robot"]
    if isinstance(robot, str):
        robot = json.load(open(os.path.join(os.path.dirname(args.manifest), robot)))
    expected = {"weights": expected_groups(manifest), "quantity": len(manifest["quantities"]),
                "joint": sum(1 for c in header if c.startswith("q_")),
                "arm": 1 if robot.get("type") == "planar" else 0}
    parser = Plots()
    parser.feed(from_run)
    for kind, n in expected.items():
        got = [p for p in parser.plots if p["kind"] == kind]
        if len(got) != n:
            failures.append(f"expected {n} '{kind}' plots, found {len(got)}")
        for i, p in enumerate(got):
            if not any(points >= 2 for points in p["paths"]):
                failures.append(f"'{kind}' plot {i} draws no path of two points or more")
    if len(parser.plots) != sum(expected.values()):
        failures.append(f"expected {sum(expected.values())} plots in all, found {len(parser.plots)}")
    checks = manifest.get("checks", [])
    if checks and parser.rows != len(checks) + 1:
        failures.append(f"the checks table has {parser.rows - 1} rows for {len(checks)} checks")
    for c in checks:
        if f"<td>{c['name']}</td>" not in from_run:
            failures.append(f"check '{c['name']}' is not in the table")
    if "script" in parser.tags:
        failures.append("the report has a <script>")
    if parser.external or re.search(r"url\((?!#)|@import", from_run):
        failures.append(f"the report refers to external resources: {parser.external[:3]}")
    print(f"{len(parser.plots)} plots: " + ", ".join(f"{n} {k}" for k, n in expected.items()))

    # 3. a real browser: no console message, a screenshot that is not blank
    if not args.chromium:
        sys.exit("check_report: chromium not found (Debian: apt-get install chromium, or run .ci/bootstrap)")
    # the console check must be able to fail: a page with a missing image and a console.error
    probe = os.path.join(args.work, "probe.html")
    with open(probe, "w") as f:
        f.write('<!DOCTYPE html><img src="missing.png"><script>console.error("segue probe")</script>')
    _, probe_log = render(args.chromium, probe, os.path.join(args.work, "probe.png"))
    if not console_messages(probe_log):
        failures.append("the console check does not see the probe page's errors; is --enable-logging working?")

    shot = os.path.join(args.work, "report.png")
    if os.path.exists(shot):
        os.remove(shot)
    code, log = render(args.chromium, page, shot)
    messages = console_messages(log)
    if code != 0:
        failures.append(f"chromium exited {code}")
    failures += [f"console: {m}" for m in messages]
    if not os.path.exists(shot):
        failures.append("chromium wrote no screenshot")
    else:
        width, height, bpp, rows = png_pixels(shot)
        colours, ink = set(), 0
        for row in rows[::4]:
            for x in range(0, width * bpp, bpp * 4):
                px = row[x:x + 3]
                colours.add(px)
                ink += px != b"\xff\xff\xff"
        samples = len(rows[::4]) * len(range(0, width * bpp, bpp * 4))
        print(f"screenshot {width}x{height}, {os.path.getsize(shot)} bytes, {len(colours)} colours, "
              f"{100.0 * ink / samples:.1f} % not white")
        if (width, height) != (1400, 3000):
            failures.append(f"screenshot is {width}x{height}, expected 1400x3000")
        if len(colours) < 50 or ink < 0.03 * samples:
            failures.append("the screenshot looks blank")
        shutil.copyfile(shot, args.screenshot)
        print(f"screenshot kept: {os.path.abspath(args.screenshot)}")
    print(f"report: {os.path.abspath(page)}")
    for f in failures:
        print("FAIL:", f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

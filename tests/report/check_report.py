"""Trains and runs a sample task with `segue run --report` (or runs its manual sequence, --manual), checks
the report's structure (one plot per softmax group, quantity, quantity component over time and joint,
the arm of a planar robot, the 3-D view of a URDF robot, every check in the table; self-contained),
renders it with headless Chromium, fails on any console message of the page, checks in the page that
no label of a plot lies outside its plot or on another label, that the 3-D view draws something and
that its phase slider moves the robot to the sample's joint frames, and keeps the screenshot.

usage: check_report.py --segue BIN --manifest MANIFEST --work DIR --screenshot PNG [--manual]
                       [--stress BIN] [--skip-probe] [--chromium BIN]
--stress BIN: plots with hard-to-fit labels (tests/report/label_stress.cpp), checked in the page too."""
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


# Checks run inside the rendered page (appended to a copy of the report): every <text> of a plot lies
# inside its <svg> and outside the clip path of its plot area (nothing clipped at the edges), the tick, axis and title texts do not overlap one
# another, and no two ticks of an axis read the same; the 3-D view (window.segueView) drew something on its WebGL canvas, and its phase slider
# moves the robot to the joint frames of the sample and redraws. The result goes into the DOM, which
# chromium --dump-dom prints.
PAGE_CHECKS = r"""<script>
(function () {
  var res = {plots: 0, texts: 0, clipped: [], overlaps: [], duplicates: [], view: null};
  var round = function (v) { return Math.round(v * 10) / 10; };
  document.querySelectorAll('svg.plot').forEach(function (svg) {
    res.plots++;
    var box = svg.getBoundingClientRect(), title = svg.querySelector('title').textContent, fixed = [], ticks = {};
    svg.querySelectorAll('text').forEach(function (t) {
      res.texts++;
      if (t.getAttribute('class') === 'tick') { // two ticks of an axis that read the same
        var key = t.getAttribute('text-anchor') + ' ' + t.textContent;
        if (ticks[key]) res.duplicates.push({plot: title, tick: t.textContent});
        ticks[key] = true;
      }
      var b = t.getBoundingClientRect();
      if (b.width === 0 && b.height === 0) return;
      var out = [box.left - b.left, b.right - box.right, box.top - b.top, b.bottom - box.bottom];
      if (Math.max.apply(null, out) > 0.5)
        res.clipped.push({plot: title, text: t.textContent, beyond_left_right_top_bottom: out.map(round)});
      if (t.getAttribute('class') !== 'label') fixed.push({t: t.textContent, b: b});
      if (t.closest('[clip-path]')) // cut off at the frame of the plot
        res.clipped.push({plot: title, text: t.textContent, inside: 'the clip path of the plot area'});
    });
    for (var i = 0; i < fixed.length; i++)
      for (var j = 0; j < i; j++) {
        var a = fixed[i].b, c = fixed[j].b;
        var w = Math.min(a.right, c.right) - Math.max(a.left, c.left);
        var h = Math.min(a.bottom, c.bottom) - Math.max(a.top, c.top);
        if (w > 1 && h > 1) res.overlaps.push({plot: title, texts: [fixed[i].t, fixed[j].t]});
      }
  });
  var v = window.segueView;
  if (v) {
    var canvas = document.getElementById('view3d-canvas'), slider = document.getElementById('view3d-phase');
    var gl = v.renderer.getContext(), w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    var grab = function () {
      var px = new Uint8Array(w * h * 4);
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
      return px;
    };
    var stats = function (px) {
      var colours = {}, ink = 0;
      for (var i = 0; i < px.length; i += 4) {
        colours[(px[i] >> 3) + ',' + (px[i + 1] >> 3) + ',' + (px[i + 2] >> 3)] = 1;
        ink += (px[i] < 245 || px[i + 1] < 245 || px[i + 2] < 245) ? 1 : 0;
      }
      return {colours: Object.keys(colours).length, ink: ink / (w * h)};
    };
    var differ = function (a, b) {
      var n = 0;
      for (var i = 0; i < a.length; i += 4)
        n += (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2]) ? 1 : 0;
      return n / (w * h);
    };
    var info = {canvas: !!canvas, slider: !!slider, width: w, height: h, samples: v.data.frames.length};
    var first = grab(), pose0 = v.pose();
    info.first = stats(first);
    info.pose_is_sample_0 = v.poseError(0);
    var k = Math.round(0.6 * (v.data.frames.length - 1));
    slider.value = String(k);
    slider.dispatchEvent(new Event('input'));
    var moved = grab(), pose1 = v.pose();
    info.sample = k;
    info.pose_is_sample = v.poseError(k);
    info.pose_moved = 0;
    for (var i = 0; i < pose0.length; i++) info.pose_moved = Math.max(info.pose_moved, Math.abs(pose1[i] - pose0[i]));
    info.slider_redraw = differ(first, moved);
    info.readout = document.getElementById('view3d-at').textContent;
    var camera0 = v.camera.position.clone();
    var r = canvas.getBoundingClientRect(), mouse = function (type, x) {
      canvas.dispatchEvent(new MouseEvent(type, {clientX: r.left + x, clientY: r.top + 100, buttons: 1, bubbles: true}));
    };
    mouse('mousedown', 100); mouse('mousemove', 180); mouse('mouseup', 180);
    info.drag_camera = v.camera.position.distanceTo(camera0);
    info.drag_redraw = differ(moved, grab());
    res.view = info;
  }
  var pre = document.createElement('pre');
  pre.id = 'segue-page-checks';
  pre.style.whiteSpace = 'pre-wrap';
  pre.textContent = JSON.stringify(res);
  document.body.appendChild(pre);
})();
</script>
"""


def render(chromium, page, screenshot, dump=False):
    """Renders `page` (its screenshot, and its DOM after the scripts ran when `dump`); returns the exit
    code, the DOM and chromium's log. WebGL runs on SwiftShader (software), as on a machine without GPU."""
    profile = tempfile.mkdtemp(prefix="segue-chromium-")
    try:
        cmd = [chromium, "--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
               "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               f"--user-data-dir={profile}", f"--screenshot={screenshot}", "--window-size=1400,3000",
               "--enable-logging=stderr", "--v=0"] + (["--dump-dom"] if dump else []) + \
              ["file://" + os.path.abspath(page)]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=400)
        return r.returncode, r.stdout, r.stderr
    finally:
        shutil.rmtree(profile, ignore_errors=True)


class ViewData(html.parser.HTMLParser):
    """The 3-D view's parts: its canvas, slider, the JSON of its frames, the scripts and the note."""

    def __init__(self):
        super().__init__()
        self.ids, self.scripts, self.json_text, self.in_data, self.note = set(), [], None, False, False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        if tag == "script":
            self.scripts.append(a)
            self.in_data = a.get("id") == "view3d-data"
        if a.get("class") == "view3d-missing":
            self.note = True

    def handle_data(self, data):
        if self.in_data:
            self.json_text = (self.json_text or "") + data

    def handle_endtag(self, tag):
        if tag == "script":
            self.in_data = False


def check_view_data(text, header, rows, failures):
    """The embedded joint frames against trajectory.csv: one entry per step, and the frame of every
    3-D position quantity where the run's columns put it (the report computed the frames with the
    SDK's robot model from the q_ columns)."""
    data = json.loads(text)
    frames = data["frames"]
    if len(frames) != len(rows):
        failures.append(f"the 3-D view has {len(frames)} samples for {len(rows)} steps")
        return data
    if not data["paths"]:
        failures.append("the 3-D view draws no position path")
    for path in data["paths"]:
        cols = [header.index(f"{path['quantity']}[{i}]") for i in range(3)]
        f = path["frame"]
        worst = max(abs(frames[k][3 * f + i] - float(rows[k][cols[i]])) for k in range(len(rows)) for i in range(3))
        if worst > 2e-4:
            failures.append(f"3-D view: frame {f} is {worst:.3g} m from {path['quantity']} of trajectory.csv")
        if len(path["run"]) != 3 * len(rows) or not path["demonstrations"]:
            failures.append(f"3-D view: the paths of {path['quantity']} are incomplete")
    return data


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--segue", required=True)
    ap.add_argument("--manifest", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--screenshot", required=True)
    ap.add_argument("--manual", action="store_true", help="run the manual sequence instead of training")
    ap.add_argument("--skip-probe", action="store_true",
                    help="skip the probe page that proves the console check sees messages (another test runs it)")
    ap.add_argument("--stress", help="a program printing plots with hard-to-fit labels, checked in the page too")
    ap.add_argument("--chromium", default=shutil.which("chromium") or shutil.which("chromium-browser"))
    args = ap.parse_args()
    failures = []
    os.makedirs(args.work, exist_ok=True)

    # 1. the report of a real run, both ways: `segue run --report` and `segue report DIR`
    model = os.path.join(args.work, "model.json")
    out = os.path.join(args.work, "run")
    if args.manual:
        mode, again = ["--manual"], []
    else:
        run([args.segue, "train", args.manifest, "-o", model, "--quiet"])
        mode, again = ["--model", model], ["--model", model]
    r = subprocess.run([args.segue, "run", args.manifest] + mode + ["-o", out, "--report", "--quiet"],
                       capture_output=True, text=True)
    if r.returncode not in (0, 1):
        sys.exit(f"check_report: segue run --report exited {r.returncode}: {r.stderr}")
    page = os.path.join(out, "report.html")
    from_run = open(page).read()
    run([args.segue, "report", out, "--quiet"] + again)
    if open(page).read() != from_run:
        failures.append("segue report DIR differs from segue run --report")

    # 2. structure: every plot present and drawn, every check in the table, nothing external
    manifest = json.load(open(args.manifest))
    lines = open(os.path.join(out, "trajectory.csv")).read().splitlines()
    header, rows = lines[0].split(","), [line.split(",") for line in lines[1:]]
    robot = manifest["robot"]
    if isinstance(robot, str):
        robot = json.load(open(os.path.join(os.path.dirname(args.manifest), robot)))
    urdf = robot.get("type") == "urdf"
    expected = {"weights": expected_groups(manifest), "quantity": len(manifest["quantities"]),
                "time": sum(q["dim"] for q in manifest["quantities"].values()),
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
    view = ViewData()
    view.feed(from_run)
    if urdf:
        # the 3-D view: a canvas, a slider, the frames as JSON, three.js and our script inline
        for part in ("view3d-canvas", "view3d-phase", "view3d-at", "view3d-data"):
            if part not in view.ids:
                failures.append(f"the URDF robot's report has no #{part} (the 3-D view)")
        if view.json_text is not None:
            check_view_data(view.json_text, header, rows, failures)
        if any("src" in a for a in view.scripts):
            failures.append("a <script> of the report has a src")
        # without three.js the report is still written, with a note in place of the view, and no script
        missing = subprocess.run([args.segue, "report", out, "--quiet"] + again, capture_output=True, text=True,
                                 env=dict(os.environ, SEGUE_THREE_JS=os.path.join(args.work, "no-three.min.js")))
        without = ViewData()
        without.feed(open(page).read())
        if missing.returncode != 0 or not without.note or without.scripts or "view3d-canvas" in without.ids:
            failures.append(f"without three.js: exit {missing.returncode} {missing.stderr.strip()}, note "
                            f"{without.note}, {len(without.scripts)} scripts (expected 0, a note, no canvas)")
        run([args.segue, "report", out, "--quiet"] + again)
    elif parser.tags & {"script", "canvas"}:
        failures.append("the report of a planar robot has a <script> or <canvas>")
    if parser.external or re.search(r"url\((?!#)|@import", from_run):
        failures.append(f"the report refers to external resources: {parser.external[:3]}")
    print(f"{len(parser.plots)} plots: " + ", ".join(f"{n} {k}" for k, n in expected.items()) +
          (f"; 3-D view: {len(view.scripts)} scripts" if urdf else ""))

    # 3. a real browser: no console message, a screenshot that is not blank
    if not args.chromium:
        sys.exit("check_report: chromium not found (Debian: apt-get install chromium, or run .ci/bootstrap)")
    # the console check must be able to fail: a page with a missing image and a console.error
    if not args.skip_probe:
        probe = os.path.join(args.work, "probe.html")
        with open(probe, "w") as f:
            f.write('<!DOCTYPE html><img src="missing.png"><script>console.error("segue probe")</script>')
        _, _, probe_log = render(args.chromium, probe, os.path.join(args.work, "probe.png"))
        if not console_messages(probe_log):
            failures.append("the console check does not see the probe page's errors; is --enable-logging working?")

    # the report with the page checks appended (they add one line of text below it)
    # (next to the run folder: segue run refuses to replace a folder holding files it does not write)
    checked = os.path.join(args.work, "report_checked.html")
    stress = run([args.stress]).stdout if args.stress else ""
    stress_plots = Plots()
    stress_plots.feed(stress)
    with open(checked, "w") as f:
        f.write(from_run.replace("</body>", stress + PAGE_CHECKS + "</body>"))
    shot = os.path.join(args.work, "report.png")
    if os.path.exists(shot):
        os.remove(shot)
    code, dom, log = render(args.chromium, checked, shot, dump=True)
    messages = console_messages(log)
    if code != 0:
        failures.append(f"chromium exited {code}")
    failures += [f"console: {m}" for m in messages]
    found = re.search(r'<pre id="segue-page-checks"[^>]*>(.*?)</pre>', dom, re.S)
    if not found:
        failures.append("the page checks did not run (no #segue-page-checks in the DOM)")
    else:
        res = json.loads(html.unescape(found.group(1)))
        print(f"page: {res['plots']} plots, {res['texts']} texts, {len(res['clipped'])} outside their plot, "
              f"{len(res['overlaps'])} overlapping")
        if res["plots"] != len(parser.plots) + len(stress_plots.plots):
            failures.append(f"the browser sees {res['plots']} plots, the HTML has {len(parser.plots)} "
                            f"(and {len(stress_plots.plots)} of --stress)")
        failures += [f"label outside its plot: {c}" for c in res["clipped"]]
        failures += [f"labels overlap: {o}" for o in res["overlaps"]]
        failures += [f"two ticks of an axis read the same: {d}" for d in res["duplicates"]]
        v = res["view"]
        if urdf and v is None:
            failures.append("the 3-D view did not start (no window.segueView)")
        if v is not None:
            print(f"3-D view: {v['width']}x{v['height']}, {v['first']['colours']} colours, "
                  f"{100 * v['first']['ink']:.1f} % drawn; slider to sample {v['sample']}: pose moved "
                  f"{v['pose_moved']:.3f} m, {100 * v['slider_redraw']:.1f} % of the pixels changed; drag: camera "
                  f"moved {v['drag_camera']:.3f}, {100 * v['drag_redraw']:.1f} % changed; readout '{v['readout']}'")
            if v["first"]["colours"] < 8 or v["first"]["ink"] < 0.02:
                failures.append(f"the 3-D view looks blank: {v['first']}")
            if v["pose_is_sample_0"] > 1e-6 or v["pose_is_sample"] > 1e-6:
                failures.append(f"the robot is not at the slider's sample (errors {v['pose_is_sample_0']}, "
                                f"{v['pose_is_sample']} m)")
            if v["pose_moved"] < 1e-3 or v["slider_redraw"] < 1e-3:
                failures.append("moving the phase slider does not move or redraw the robot")
            if f"step {v['sample']}" not in v["readout"]:
                failures.append(f"the slider's readout '{v['readout']}' does not name step {v['sample']}")
            if v["drag_camera"] < 1e-3 or v["drag_redraw"] < 1e-3:
                failures.append("dragging the mouse does not orbit the camera")
    if not os.path.exists(shot):
        failures.append("chromium wrote no screenshot")
    else:
        width, height, bpp, rows_px = png_pixels(shot)
        colours, ink = set(), 0
        for row in rows_px[::4]:
            for x in range(0, width * bpp, bpp * 4):
                px = row[x:x + 3]
                colours.add(px)
                ink += px != b"\xff\xff\xff"
        samples = len(rows_px[::4]) * len(range(0, width * bpp, bpp * 4))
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

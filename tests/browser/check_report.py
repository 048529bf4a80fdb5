#!/usr/bin/env python3
"""Opens a bathyslam report.html in headless Chromium and checks it as a reader would
see it: every image decoded, the tables present, the pairs table sortable, no console
error or uncaught exception. Drives Chromium over the DevTools protocol on a pipe
(--remote-debugging-pipe: no port, no network). Saves screenshots for a person to look at.

usage: check_report.py REPORT_HTML SCREENSHOT_DIR
exit: 0 pass, 1 fail, 77 skipped (no Chromium)
"""
import base64
import json
import os
import shutil
import sys
import tempfile
import time

SKIP = 77
EXPECTED_TABLES = ["survey-table", "metrics-table", "pairs-table"]
EXPECTED_SECTIONS = ["survey", "metrics", "depth", "consistency", "trajectories", "posegraph", "pairs",
                     "configuration"]


def find_chromium():
    for name in (os.environ.get("CHROMIUM", ""), "chromium", "chromium-browser", "google-chrome"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


class Browser:
    """Chromium with the DevTools protocol on fds 3 (commands in) and 4 (replies out)."""

    def __init__(self, exe, profile, log):
        to_child_r, self.to_child = os.pipe()
        self.from_child, from_child_w = os.pipe()
        args = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--disable-default-apps", "--disable-extensions", "--hide-scrollbars", "--disable-dev-shm-usage",
                "--user-data-dir=" + profile, "--remote-debugging-pipe", "about:blank"]
        self.pid = os.fork()
        if self.pid == 0:  # child: the pipe ends on fds 3 and 4, output to the log
            try:
                a, b = os.dup(to_child_r), os.dup(from_child_w)
                hi_a, hi_b = os.dup2(a, 200), os.dup2(b, 201)
                os.dup2(hi_a, 3)
                os.dup2(hi_b, 4)
                fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
                os.dup2(fd, 1)
                os.dup2(fd, 2)
                devnull = os.open(os.devnull, os.O_RDONLY)
                os.dup2(devnull, 0)
                os.closerange(5, 1024)
                os.execv(exe, args)
            finally:
                os._exit(127)
        os.close(to_child_r)
        os.close(from_child_w)
        self.buf = b""
        self.next_id = 0
        self.events = []

    def _read_message(self, deadline):
        while b"\0" not in self.buf:
            if time.time() > deadline:
                raise TimeoutError("no reply from Chromium")
            chunk = os.read(self.from_child, 1 << 20)
            if not chunk:
                raise RuntimeError("Chromium closed the DevTools pipe")
            self.buf += chunk
        msg, self.buf = self.buf.split(b"\0", 1)
        return json.loads(msg)

    def call(self, method, params=None, session=None, timeout=60):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self.to_child, json.dumps(msg).encode() + b"\0")
        deadline = time.time() + timeout
        while True:
            reply = self._read_message(deadline)
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(method + ": " + json.dumps(reply["error"]))
                return reply.get("result", {})
            self.events.append(reply)

    def wait_event(self, method, timeout=60):
        deadline = time.time() + timeout
        for e in self.events:
            if e.get("method") == method:
                return e
        while True:
            e = self._read_message(deadline)
            self.events.append(e)
            if e.get("method") == method:
                return e

    def close(self):
        try:
            self.call("Browser.close", timeout=10)
        except Exception:
            pass
        for _ in range(50):
            pid, _ = os.waitpid(self.pid, os.WNOHANG)
            if pid:
                return
            time.sleep(0.1)
        os.kill(self.pid, 9)
        os.waitpid(self.pid, 0)


PAGE_CHECK = r"""(() => {
  const imgs = Array.from(document.images).map(i => ({alt: i.alt, complete: i.complete,
      width: i.naturalWidth, height: i.naturalHeight, shown: i.getBoundingClientRect().width}));
  const tables = {};
  for (const id of %s) { const t = document.getElementById(id); tables[id] = t ? t.rows.length : -1; }
  const sections = {};
  for (const id of %s) sections[id] = !!document.getElementById(id);
  const svgs = document.querySelectorAll('svg.plot').length;
  // The pairs table sorts by a header click (RMS column, numeric).
  let sorted = null;
  const t = document.getElementById('pairs-table');
  if (t && t.tBodies[0].rows.length > 1) {
    const col = Array.from(t.tHead.rows[0].cells).findIndex(c => c.textContent.startsWith('RMS'));
    t.tHead.rows[0].cells[col].click();
    const v = Array.from(t.tBodies[0].rows).map(r => parseFloat(r.cells[col].textContent));
    sorted = v.every((x, k) => k === 0 || v[k - 1] <= x);
    t.tHead.rows[0].cells[0].click();  // back to ascending by target for the screenshot
  }
  const tops = {};
  for (const h of document.querySelectorAll('h2[id], h3[id]'))
    tops[h.id] = h.getBoundingClientRect().top + window.scrollY;
  return JSON.stringify({imgs, tables, sections, svgs, sorted,
                         height: document.documentElement.scrollHeight,
                         width: document.documentElement.scrollWidth, tops});
})()""" % (json.dumps(EXPECTED_TABLES), json.dumps(EXPECTED_SECTIONS))


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    report, shots = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    exe = find_chromium()
    if not exe:
        print("SKIPPED: Chromium not found (scripts/deps.sh installs Debian's chromium); "
              "report.html was NOT checked in a browser")
        return SKIP
    if not os.path.isfile(report):
        print("FAIL: no report at " + report)
        return 1
    os.makedirs(shots, exist_ok=True)
    profile = tempfile.mkdtemp(prefix="bathyslam-chromium-")
    failures = []
    browser = Browser(exe, profile, os.path.join(shots, "chromium.log"))
    try:
        target = browser.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = browser.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            browser.call(domain + ".enable", session=session)
        browser.call("Emulation.setDeviceMetricsOverride",
                     {"width": 1480, "height": 1000, "deviceScaleFactor": 1, "mobile": False}, session=session)
        browser.call("Page.navigate", {"url": "file://" + report}, session=session)
        browser.wait_event("Page.loadEventFired", timeout=120)
        result = browser.call("Runtime.evaluate", {"expression": PAGE_CHECK, "returnByValue": True},
                              session=session)
        if "exceptionDetails" in result:
            failures.append("page check script failed: " + json.dumps(result["exceptionDetails"]))
            state = None
        else:
            state = json.loads(result["result"]["value"])
        if state:
            if not state["imgs"]:
                failures.append("no images on the page")
            for i in state["imgs"]:
                if not i["complete"] or i["width"] == 0 or i["height"] == 0:
                    failures.append("image did not load: " + i["alt"])
                elif i["shown"] < 40:
                    failures.append("image shown too small (%d px): %s" % (i["shown"], i["alt"]))
            for name, rows in state["tables"].items():
                if rows < 2:
                    failures.append("table %s missing or empty (%d rows)" % (name, rows))
            for name, present in state["sections"].items():
                if not present:
                    failures.append("section #%s missing" % name)
            if state["svgs"] < 5:
                failures.append("expected >= 5 plots (trajectory, correction, pose graph, 2 histograms), found %d"
                                % state["svgs"])
            if state["sorted"] is False:
                failures.append("pairs table did not sort by the RMS column")
            print("page: %d images (%s), tables %s, %d plots, %d x %d px" % (
                len(state["imgs"]), ", ".join("%s %dx%d" % (i["alt"], i["width"], i["height"]) for i in state["imgs"]),
                state["tables"], state["svgs"], state["width"], state["height"]))
        # Console errors, uncaught exceptions, failed loads (Log domain).
        for e in browser.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.exceptionThrown":
                failures.append("uncaught exception: " + json.dumps(p.get("exceptionDetails", {}))[:400])
            elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                failures.append("console.%s: %s" % (p["type"], json.dumps(p.get("args", []))[:400]))
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                failures.append("browser log error: " + p["entry"].get("text", "")[:400])
        if state:
            full = browser.call("Page.captureScreenshot", {
                "format": "png", "captureBeyondViewport": True,
                "clip": {"x": 0, "y": 0, "width": state["width"], "height": state["height"], "scale": 1}},
                session=session)
            with open(os.path.join(shots, "report_full.png"), "wb") as f:
                f.write(base64.b64decode(full["data"]))
            # One picture per section (1480 x 1000 px from its heading), easier to look at.
            for name, top in state["tops"].items():
                shot = browser.call("Page.captureScreenshot", {
                    "format": "png", "captureBeyondViewport": True,
                    "clip": {"x": 0, "y": max(0, top - 10), "width": 1480, "height": 1000, "scale": 1}},
                    session=session)
                with open(os.path.join(shots, "section_%s.png" % name), "wb") as f:
                    f.write(base64.b64decode(shot["data"]))
            # The depth maps and their detail, half size: the README's picture (docs/report.png).
            if "depth" in state["tops"] and "consistency" in state["tops"]:
                top = state["tops"]["depth"] - 10
                shot = browser.call("Page.captureScreenshot", {
                    "format": "png", "captureBeyondViewport": True,
                    "clip": {"x": 0, "y": top, "width": 1480, "height": state["tops"]["consistency"] - top - 10,
                             "scale": 0.5}}, session=session)
                with open(os.path.join(shots, "readme.png"), "wb") as f:
                    f.write(base64.b64decode(shot["data"]))
            print("screenshots: %s/report_full.png and section_*.png" % shots)
    finally:
        browser.close()
        shutil.rmtree(profile, ignore_errors=True)
    if failures:
        print("FAIL:\n  " + "\n  ".join(failures))
        return 1
    print("PASS: report renders in Chromium, every image loaded, tables present, no console error")
    return 0


if __name__ == "__main__":
    sys.exit(main())

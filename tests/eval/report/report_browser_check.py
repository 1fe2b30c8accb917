#!/usr/bin/env python3
"""Opens an HTML report in headless Chromium and fails on what a reader would see broken.

usage: report_browser_check.py PAGE.html SCREENSHOT.png [--min-rows N]

Drives Chromium over the DevTools protocol on a pipe (--remote-debugging-pipe: fds 3 and 4, one
JSON message per NUL-terminated chunk), loads the page, waits for it to load, then fails (exit 1)
on: any console error or uncaught exception, any resource that failed to load, any <img> that did
not decode (naturalWidth 0), any <video> whose source the browser cannot decode, or fewer than
N rows in the page's tables (default 1). It writes a full-page PNG screenshot either way.

Chromium absent: exits 77 (ctest's SKIP_RETURN_CODE) with a message, unless CI is set, where a
missing browser fails the test.
"""
import base64
import fcntl
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time


def find_chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


class Browser:
    def __init__(self, exe, profile):
        # Pipes above fd 4, so that the child's fds 3 (commands) and 4 (replies) can be set
        # without clobbering them.
        def high(fd):
            moved = fcntl.fcntl(fd, fcntl.F_DUPFD, 10)
            os.close(fd)
            return moved
        to_child_r, self.to_child_w = (high(fd) for fd in os.pipe())
        self.from_child_r, from_child_w = (high(fd) for fd in os.pipe())

        def child_fds():
            os.dup2(to_child_r, 3)
            os.dup2(from_child_w, 4)

        self.proc = subprocess.Popen(
            [exe, "--headless", "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe",
             "--no-first-run", "--no-default-browser-check", "--hide-scrollbars",
             "--autoplay-policy=no-user-gesture-required", "--user-data-dir=" + profile,
             "about:blank"],
            pass_fds=(to_child_r, from_child_w, 3, 4), preexec_fn=child_fds,
            stdout=subprocess.DEVNULL, stderr=None if os.environ.get("REPORT_CHECK_DEBUG") else subprocess.DEVNULL)
        os.close(to_child_r)
        os.close(from_child_w)
        self.buffer = b""
        self.next_id = 0
        self.events = []

    def _read_message(self, deadline):
        while b"\0" not in self.buffer:
            if time.time() > deadline:
                raise TimeoutError("no reply from chromium")
            chunk = os.read(self.from_child_r, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed the DevTools pipe")
            self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)

    def call(self, method, session=None, timeout=60, **params):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        os.write(self.to_child_w, json.dumps(message).encode() + b"\0")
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
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()


CHECK_JS = r"""
(async () => {
  const images = [...document.images];
  await Promise.all(images.map(i => i.complete ? null : new Promise(r => {
    i.onload = r; i.onerror = r; })));
  const broken = images.filter(i => i.naturalWidth === 0).map(i => i.src.slice(0, 120));
  const videos = [...document.querySelectorAll('video')];
  const undecodable = [];
  for (const v of videos) {
    const src = v.currentSrc || (v.querySelector('source') || {}).src || v.src;
    if (v.readyState >= 1) continue;
    await new Promise(r => { v.onloadedmetadata = r; v.onerror = r; setTimeout(r, 5000); });
    if (v.readyState < 1 || v.error) undecodable.push(String(src).slice(0, 120));
  }
  const rows = [...document.querySelectorAll('table tbody tr')].length;
  return JSON.stringify({images: images.length, broken, videos: videos.length, undecodable,
                         rows, tables: document.querySelectorAll('table').length,
                         height: document.documentElement.scrollHeight});
})()
"""


def main():
    args = sys.argv[1:]
    min_rows = 1
    if "--min-rows" in args:
        i = args.index("--min-rows")
        min_rows = int(args[i + 1])
        del args[i:i + 2]
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    page, screenshot = os.path.abspath(args[0]), args[1]
    if not os.path.isfile(page):
        print("report_browser_check: no page at " + page, file=sys.stderr)
        return 1
    exe = find_chromium()
    if exe is None:
        if os.environ.get("CI"):
            print("report_browser_check: chromium not installed but CI is set; "
                  "scripts/install_deps.sh installs it", file=sys.stderr)
            return 1
        print("report_browser_check: SKIPPED: chromium not installed "
              "(apt-get install chromium, or scripts/install_deps.sh)")
        return 77

    with tempfile.TemporaryDirectory(prefix="ffdtb_chromium_") as profile:
        b = Browser(exe, profile)
        try:
            b.call("Target.setDiscoverTargets", discover=True)
            target = b.call("Target.createTarget", url="about:blank")["targetId"]
            session = b.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
            for domain in ("Page.enable", "Runtime.enable", "Log.enable", "Network.enable"):
                b.call(domain, session=session)
            b.call("Emulation.setDeviceMetricsOverride", session=session, width=1280,
                   height=900, deviceScaleFactor=1, mobile=False)
            b.call("Page.navigate", session=session, url="file://" + page)
            b.wait_event("Page.loadEventFired", timeout=120)
            result = b.call("Runtime.evaluate", session=session, expression=CHECK_JS,
                            awaitPromise=True, returnByValue=True, timeout=120)
            if "exceptionDetails" in result:
                raise RuntimeError("page check failed: " + json.dumps(result["exceptionDetails"]))
            facts = json.loads(result["result"]["value"])
            height = min(int(facts["height"]), 16000)
            b.call("Emulation.setDeviceMetricsOverride", session=session, width=1280,
                   height=max(height, 600), deviceScaleFactor=1, mobile=False)
            shot = b.call("Page.captureScreenshot", session=session, format="png",
                          captureBeyondViewport=True)
            with open(screenshot, "wb") as f:
                f.write(base64.b64decode(shot["data"]))
        finally:
            b.close()

    problems = []
    for e in b.events:
        method, params = e.get("method"), e.get("params", {})
        if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in params["args"])
            problems.append("console error: " + text)
        elif method == "Runtime.exceptionThrown":
            d = params.get("exceptionDetails", {})
            problems.append("uncaught exception: " +
                            d.get("exception", {}).get("description", d.get("text", "")))
        elif method == "Log.entryAdded" and params["entry"].get("level") == "error":
            problems.append("browser error: " + params["entry"].get("text", "") + " " +
                            params["entry"].get("url", ""))
        elif method == "Network.loadingFailed" and not params.get("canceled"):
            problems.append("failed to load: " + params.get("errorText", ""))
    for src in facts["broken"]:
        problems.append("broken image: " + src)
    for src in facts["undecodable"]:
        problems.append("video the browser cannot play: " + src)
    if facts["rows"] < min_rows:
        problems.append("tables have %d rows, expected at least %d" % (facts["rows"], min_rows))
    print("report_browser_check: %s: %d images, %d videos, %d tables, %d rows; screenshot %s" %
          (page, facts["images"], facts["videos"], facts["tables"], facts["rows"], screenshot))
    for p in problems:
        print("report_browser_check: " + p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

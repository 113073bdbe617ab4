#!/usr/bin/env python3
"""Opens a segheap report in headless Chromium over the DevTools protocol (a pipe, no port)
and checks what a reader would see:

- it loads with no console message, script error or CSP violation;
- it makes no network request (only the page's own file:// load);
- every image decodes (complete, natural width > 0) and no <script> element exists;
- every CoV cell shows its result.json's value (4 decimals), found by its data-result,
  data-species and data-layer attributes;
- each text given with --expect-text shows literally (hostile names stay text);
- a full-page screenshot (written to --screenshot) is not blank.

Exit 0 when all hold, 1 with one line per failure, 77 when Chromium is not installed.
"""
import argparse
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import zlib


class DevTools:
    def __init__(self, chromium, user_dir):
        cmd_r, self.cmd_w = os.pipe()
        self.out_r, out_w = os.pipe()

        def wire():  # the child's fd 3 reads commands, fd 4 writes replies (inheritable)
            a, b = os.dup(cmd_r), os.dup(out_w)  # (out of the way of 3 and 4 first)
            os.dup2(a, 3)
            os.dup2(b, 4)

        self.proc = subprocess.Popen(
            [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--disable-extensions", "--user-data-dir=" + user_dir, "--remote-debugging-pipe", "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=open(os.environ.get("CHROMIUM_LOG", os.devnull), "w"),
            preexec_fn=wire, close_fds=False)
        os.close(cmd_r)
        os.close(out_w)
        self.buf = b""
        self.next_id = 0
        self.events = []

    def _read_message(self, deadline):
        while b"\0" not in self.buf:
            if time.time() > deadline:
                raise TimeoutError("no reply from Chromium")
            chunk = os.read(self.out_r, 1 << 20)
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
        os.write(self.cmd_w, json.dumps(msg).encode() + b"\0")
        deadline = time.time() + timeout
        while True:
            m = self._read_message(deadline)
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def wait_for(self, method, timeout=60):
        deadline = time.time() + timeout
        for i, e in enumerate(self.events):
            if e.get("method") == method:
                return e
        while True:
            m = self._read_message(deadline)
            self.events.append(m)
            if m.get("method") == method:
                return m

    def close(self):
        try:
            self.call("Browser.close", timeout=10)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()


def png_not_blank(png):
    """True when the screenshot has content: its filtered scanlines are mostly zero bytes
    for a page of one colour, and far from it with text, tables and images."""
    if png[:8] != b"\x89PNG\r\n\x1a\n":
        return False
    pos, idat = 8, b""
    while pos < len(png):
        n = int.from_bytes(png[pos:pos + 4], "big")
        kind = png[pos + 4:pos + 8]
        if kind == b"IDAT":
            idat += png[pos + 8:pos + 8 + n]
        pos += 12 + n
    raw = zlib.decompress(idat)
    nonzero = sum(1 for b in raw[:: max(1, len(raw) // 2_000_000)] if b)
    sampled = len(raw[:: max(1, len(raw) // 2_000_000)])
    return nonzero / max(1, sampled) > 0.02


CHECK_PAGE = r"""
(() => {
  const imgs = [...document.images].map(i => ({alt: i.alt, ok: i.complete && i.naturalWidth > 0}));
  const covs = [...document.querySelectorAll('td.cov')].map(td => ({
    result: td.dataset.result, species: td.dataset.species, layer: td.dataset.layer || null, text: td.textContent}));
  return {imgs, covs, scripts: document.scripts.length, text: document.body.innerText,
          svgs: document.querySelectorAll('svg').length, title: document.title};
})()
"""


def expected_cov(result_file, species, layer, cache):
    if result_file not in cache:
        with open(result_file) as f:
            cache[result_file] = json.load(f)
    r = cache[result_file]
    if layer is not None:
        r = next(l for l in r["layers"] if l["layer"]["name"] == layer)
    v = next(s for s in r["species"] if s["name"] == species)["cov"]
    return "\u2013" if v is None else f"{v:.4f}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("page")
    ap.add_argument("--screenshot", required=True)
    ap.add_argument("--expect-text", action="append", default=[])
    ap.add_argument("--min-images", type=int, default=1)
    ap.add_argument("--min-covs", type=int, default=1)
    a = ap.parse_args()
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("skip: Chromium is not installed (scripts/install-deps.sh installs it)")
        return 77
    failures = []
    user_dir = tempfile.mkdtemp(prefix="segheap-chromium-")
    dt = DevTools(chromium, user_dir)
    try:
        target = dt.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = dt.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for m in ("Page.enable", "Runtime.enable", "Log.enable", "Network.enable"):
            dt.call(m, session=session)
        dt.call("Emulation.setDeviceMetricsOverride",
                {"width": 1200, "height": 900, "deviceScaleFactor": 1, "mobile": False}, session=session)
        url = "file://" + os.path.abspath(a.page)
        dt.events.clear()
        dt.call("Page.navigate", {"url": url}, session=session)
        dt.wait_for("Page.loadEventFired")
        time.sleep(0.5)  # late console messages and requests
        page = dt.call("Runtime.evaluate", {"expression": CHECK_PAGE, "returnByValue": True}, session=session)
        page = page["result"]["value"]
        shot = dt.call("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True}, session=session)
        png = base64.b64decode(shot["data"])
        with open(a.screenshot, "wb") as f:
            f.write(png)
        # drain what arrived while the page was checked
        dt.call("Runtime.evaluate", {"expression": "1"}, session=session)
    finally:
        dt.close()
        shutil.rmtree(user_dir, ignore_errors=True)

    for e in dt.events:
        method, p = e.get("method", ""), e.get("params", {})
        if method == "Runtime.consoleAPICalled":
            failures.append("console " + p.get("type", "") + ": " +
                            " ".join(str(x.get("value", x.get("description", ""))) for x in p.get("args", [])))
        elif method == "Runtime.exceptionThrown":
            failures.append("script error: " + json.dumps(p.get("exceptionDetails", {}))[:300])
        elif method == "Log.entryAdded":
            entry = p.get("entry", {})
            if entry.get("level") in ("error", "warning"):
                failures.append(f"console {entry.get('level')} ({entry.get('source')}): {entry.get('text')}")
        elif method == "Page.javascriptDialogOpening":
            failures.append("a dialog opened: " + p.get("message", ""))
        elif method == "Network.requestWillBeSent":
            req = p.get("request", {}).get("url", "")
            if req != url and not req.startswith("data:"):
                failures.append("network request: " + req[:200])
    if page["scripts"] != 0:
        failures.append(f"{page['scripts']} script element(s) in the page")
    bad = [i["alt"] for i in page["imgs"] if not i["ok"]]
    if bad:
        failures.append("images that do not decode: " + "; ".join(bad))
    if len(page["imgs"]) < a.min_images:
        failures.append(f"{len(page['imgs'])} images, expected at least {a.min_images}")
    if len(page["covs"]) < a.min_covs:
        failures.append(f"{len(page['covs'])} CoV cells, expected at least {a.min_covs}")
    cache = {}
    for c in page["covs"]:
        want = expected_cov(c["result"], c["species"], c["layer"], cache)
        if c["text"].strip() != want:
            failures.append(f"CoV of {c['species']} ({c['result']}, layer {c['layer']}): page {c['text']!r}, result.json {want}")
    for t in a.expect_text:
        if t not in page["text"]:
            failures.append("text not shown as typed: " + t)
    if page["svgs"] < 1:
        failures.append("no SVG chart")
    if not png_not_blank(png):
        failures.append("the screenshot is blank")
    for f in failures:
        print("FAIL", f)
    if not failures:
        print(f"ok   browser: {len(page['imgs'])} images decoded, {len(page['covs'])} CoV cells equal result.json, "
              f"{page['svgs']} charts, no request, no console message")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

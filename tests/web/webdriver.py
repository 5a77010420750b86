"""A small W3C WebDriver client over the standard library, for Debian's chromium-driver.

ChromeDriver speaks plain JSON over HTTP, so the browser test needs no npm package and no
download: Debian's `chromium` and `chromium-driver` come from the same source and match."""
import base64
import http.client
import json
import pathlib
import socket
import subprocess
import time

CHROMIUM = pathlib.Path("/usr/bin/chromium")
CHROMEDRIVER = pathlib.Path("/usr/bin/chromedriver")

# Headless and quiet: no GPU, no QUIC, no first-run UI, and nothing that phones home.
CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--disable-dev-shm-usage", "--window-size=1400,1000",
]

ELEMENT_KEY = "element-6066-11e4-a52e-4f735466cecf"


class WebDriverError(AssertionError):
    pass


def wait_until(predicate, timeout, what, interval=0.1):
    """Polls `predicate` until it returns something truthy, at most `timeout` seconds."""
    deadline = time.monotonic() + timeout
    last = None
    while time.monotonic() < deadline:
        last = predicate()
        if last:
            return last
        time.sleep(interval)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}; last: {last!r}")


def _free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class ChromeDriver:
    """One chromedriver process on a loopback port and one browser session in it."""

    def __init__(self, user_data_dir, log_path):
        for binary in (CHROMIUM, CHROMEDRIVER):
            assert binary.exists(), (f"{binary} is missing: run deploy/install-deps.sh "
                                     "(Debian packages chromium and chromium-driver)")
        self.user_data_dir = pathlib.Path(user_data_dir)
        self.log_path = pathlib.Path(log_path)
        self.proc = None
        self.port = None
        self.session = None

    def start(self, timeout=30):
        self.port = _free_port()
        self.proc = subprocess.Popen(
            [str(CHROMEDRIVER), f"--port={self.port}", f"--log-path={self.log_path}"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wait_until(self._ready, timeout, "chromedriver to answer /status")
        caps = {"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {
                "binary": str(CHROMIUM),
                "args": CHROMIUM_FLAGS + [f"--user-data-dir={self.user_data_dir}"],
            },
            "timeouts": {"script": 30000, "pageLoad": 30000},
        }}}
        value = self._call("POST", "/session", caps, timeout=60)
        self.session = value["sessionId"]
        return self

    def _ready(self):
        if self.proc.poll() is not None:
            raise WebDriverError(f"chromedriver exited with {self.proc.returncode}; "
                                 f"log: {self.log_path}")
        try:
            return self._call("GET", "/status", timeout=2).get("ready")
        except OSError:
            return False

    def _call(self, method, path, body=None, timeout=60):
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        try:
            data = json.dumps(body).encode() if body is not None else None
            conn.request(method, path, body=data,
                         headers={"Content-Type": "application/json"} if data else {})
            r = conn.getresponse()
            payload = json.loads(r.read() or b"{}")
        finally:
            conn.close()
        value = payload.get("value")
        if r.status != 200:
            err = value if isinstance(value, dict) else {}
            raise WebDriverError(f"{method} {path}: {r.status} {err.get('error')}: "
                                 f"{str(err.get('message'))[:500]}")
        return value

    def _session(self, method, path, body=None):
        return self._call(method, f"/session/{self.session}{path}", body)

    def quit(self):
        try:
            if self.session:
                self._call("DELETE", f"/session/{self.session}", timeout=30)
        except (OSError, WebDriverError):
            pass
        finally:
            self.session = None
            if self.proc and self.proc.poll() is None:
                self.proc.terminate()
                try:
                    self.proc.wait(10)
                except subprocess.TimeoutExpired:
                    self.proc.kill()
                    self.proc.wait()

    # Browsing.
    def get(self, url):
        self._session("POST", "/url", {"url": url})

    def execute(self, script, *args):
        """Runs `script` (a function body; `arguments` holds args) in the page, returns its value."""
        return self._session("POST", "/execute/sync", {"script": script, "args": list(args)})

    def execute_async(self, script, *args):
        """Runs `script` in the page; it ends by calling arguments[arguments.length - 1](value)."""
        return self._session("POST", "/execute/async", {"script": script, "args": list(args)})

    def find(self, css):
        value = self._session("POST", "/element", {"using": "css selector", "value": css})
        return value[ELEMENT_KEY]

    def click(self, element):
        self._session("POST", f"/element/{element}/click", {})

    def clear(self, element):
        self._session("POST", f"/element/{element}/clear", {})

    def type(self, element, text):
        self._session("POST", f"/element/{element}/value", {"text": text})

    def fill(self, css, text):
        """Clears a text field and types into it, as a person would."""
        element = self.find(css)
        self.clear(element)
        self.type(element, text)

    def text(self, css):
        return self._session("GET", f"/element/{self.find(css)}/text")

    def screenshot(self, path):
        png = base64.b64decode(self._session("GET", "/screenshot"))
        pathlib.Path(path).write_bytes(png)
        return png

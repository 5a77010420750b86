"""The web viewer in a real browser (headless Chromium) against a real server on loopback:
submit from the form, watch the job live, draw its frames, and show API strings as text."""
import http.client
import json
import math
import time

from conftest import ARTIFACTS
from webdriver import wait_until

# Markup in a tag and in a body name: the page must show it as text, never build elements
# from it; `window.__xss` would be set if it ever ran.
XSS = "<img src=x onerror=window.__xss=1>"

# The channel without its leaflet, coarse (dx = 2 mm puts 10 particles across the 20 mm
# channel): a run of seconds.
DX = "0.002"
END = "0.3"
FRAME_INTERVAL = "0.03"

PAGE_STATE = """
const c = document.getElementById('viewer-canvas');
const s = document.getElementById('viewer-job-status');
return {status: s ? s.textContent : null, frame: c.dataset.frame ?? null,
        live: Number(document.getElementById('viewer-panel').dataset.liveFrames || 0)};
"""

# Counts the canvas pixels painted in each kind's colour (exact RGB) and in any colour.
CANVAS_PIXELS = """
const c = document.getElementById('viewer-canvas');
const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
const want = arguments[0];
const counts = Object.fromEntries(Object.keys(want).map((k) => [k, 0]));
let painted = 0;
for (let i = 0; i < d.length; i += 4) {
  const r = d[i], g = d[i + 1], b = d[i + 2];
  if (r === 255 && g === 255 && b === 255) continue;
  painted++;
  for (const [k, rgb] of Object.entries(want))
    if (r === rgb[0] && g === rgb[1] && b === rgb[2]) counts[k]++;
}
return {width: c.width, height: c.height, painted, counts,
        frame: c.dataset.frame, particles: Number(c.dataset.particles)};
"""

# The colours of clients/web/colour.js.
KIND_RGB = {"fluid": [0x3b, 0x82, 0xc4], "wall": [0x6b, 0x6b, 0x6b]}


def api(port, method, path, body=None):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    try:
        data = json.dumps(body).encode() if body is not None else None
        conn.request(method, path, body=data,
                     headers={"Content-Type": "application/json"} if data else {})
        r = conn.getresponse()
        return r.status, {k.lower(): v for k, v in r.getheaders()}, r.read()
    finally:
        conn.close()


def get_json(port, path):
    status, _, body = api(port, "GET", path)
    assert status == 200, (path, status, body[:300])
    return json.loads(body)


def open_page(browser, server):
    browser.get(f"http://127.0.0.1:{server.port}/")
    defaults = get_json(server.port, "/v1/scene/defaults")
    # The form fills itself from GET /v1/scene/defaults.
    wait_until(lambda: browser.execute(
        "return document.getElementById('f-resolution-dx').value") != "", 30,
        "the form to fill in the defaults")
    shown = float(browser.execute("return document.getElementById('f-resolution-dx').value"))
    assert shown == defaults["resolution"]["dx"], (shown, defaults["resolution"])
    editor = json.loads(browser.execute("return document.getElementById('scene-editor').value"))
    assert editor == defaults, "the JSON editor starts from the defaults"
    return defaults


def no_markup_ran(browser):
    return browser.execute(
        "return {imgs: document.querySelectorAll('img').length, xss: window.__xss ?? null};")


def test_page_and_files_are_a_fixed_set(server):
    status, headers, body = api(server.port, "GET", "/")
    assert status == 200 and headers["content-type"].startswith("text/html"), (status, headers)
    assert b'src="/web/app.js"' in body
    assert "script-src 'self'" in headers["content-security-policy"]
    assert headers["x-content-type-options"] == "nosniff"
    status, headers, _ = api(server.port, "GET", "/web/app.js")
    assert status == 200 and headers["content-type"].startswith("text/javascript")
    etag = headers["etag"]
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=30)
    conn.request("GET", "/web/app.js", headers={"If-None-Match": etag})
    r = conn.getresponse()
    r.read()
    conn.close()
    assert r.status == 304, r.status
    # Only the compiled-in names answer; nothing reaches the file system by a client's path.
    for path in ("/web/", "/web/missing.js", "/web/../CMakeLists.txt", "/web/%2e%2e/README.md",
                 "/web/app.js/", "/index.html", "/web//etc/passwd", "/CMakeLists.txt"):
        status, headers, body = api(server.port, "GET", path)
        assert status in (400, 404), (path, status, body[:200])
        assert headers["content-type"] == "application/problem+json", (path, headers)
    print("fixed files: / and /web/* answered; 8 other paths refused")


def test_refused_submit_shows_the_problem_as_text(server, browser):
    open_page(browser, server)
    # The leaflet's name carries markup: body names must match a pattern (they become HDF5
    # group names), so the submit is refused, and the server's message quotes the name.
    scene = json.loads(browser.execute("return document.getElementById('scene-editor').value"))
    scene["bodies"][0]["name"] = XSS
    browser.click(browser.find("#editor-box summary"))
    browser.execute("""
        const e = document.getElementById('scene-editor');
        e.value = arguments[0];
        e.dispatchEvent(new Event('input'));""", json.dumps(scene, indent=2))
    browser.fill("#f-tags", XSS)
    browser.click(browser.find("#submit-job"))
    wait_until(lambda: browser.execute(
        "return document.querySelector('#form-message .problem') !== null"), 30,
        "the refusal to show")
    shown = browser.text("#form-message")
    status, _, body = api(server.port, "POST", "/v1/jobs", {"scene": scene, "tags": [XSS]})
    problem = json.loads(body)
    print(f"refused with {status}: {problem.get('title')!r}; the page shows {shown!r}")
    assert status >= 400
    assert problem["title"] in shown and str(status) in shown
    if problem.get("detail"):
        assert problem["detail"] in shown
    for e in problem.get("errors", []):
        assert e["message"] in shown
    assert XSS in shown, "the server's message quotes the body name; the page shows it as text"
    assert no_markup_ran(browser) == {"imgs": 0, "xss": None}
    # A field whose text is no number goes to the server as the string typed; the server's
    # problem+json names the field by its JSON pointer.
    browser.fill("#f-time-end", XSS)
    browser.click(browser.find("#submit-job"))
    wait_until(lambda: "/scene/time/end" in browser.text("#form-message"), 30,
               "the refusal of /scene/time/end")
    print("then:", browser.text("#form-message"))
    assert no_markup_ran(browser) == {"imgs": 0, "xss": None}
    assert get_json(server.port, "/v1/jobs")["jobs"] == [], "nothing was queued"


def test_submit_watch_and_view_a_job(server, browser):
    open_page(browser, server)
    browser.click(browser.find("#f-leaflet"))  # the channel without its leaflet
    editor = json.loads(browser.execute("return document.getElementById('scene-editor').value"))
    assert editor["bodies"] == []
    browser.fill("#f-resolution-dx", DX)
    browser.fill("#f-time-end", END)
    browser.fill("#f-time-output_interval", FRAME_INTERVAL)
    browser.fill("#f-tags", f"web-test, {XSS}")
    browser.click(browser.find("#submit-job"))
    wait_until(lambda: browser.execute(
        "return document.querySelector('#form-message .submitted code')?.textContent"), 30,
        "the submit to be accepted")
    job_id = browser.text("#form-message .submitted code")
    submitted = get_json(server.port, f"/v1/jobs/{job_id}/scene")
    assert submitted["resolution"]["dx"] == float(DX) and submitted["time"]["end"] == float(END)
    assert submitted["bodies"] == []

    # The first frame is drawn (the viewer opens the submitted job by itself).
    t0 = time.monotonic()
    seen = []

    def first_frame():
        state = browser.execute(PAGE_STATE)
        seen.append(state)
        return state if state["frame"] is not None else None

    first = wait_until(first_frame, 120, "the first frame to be drawn")
    pixels = browser.execute(CANVAS_PIXELS, KIND_RGB)
    area = pixels["width"] * pixels["height"]
    print(f"first frame {first['frame']} drawn after {time.monotonic() - t0:.1f} s while "
          f"{first['status']}: {pixels['particles']} particles, {pixels['painted']} of {area} "
          f"pixels painted, fluid {pixels['counts']['fluid']}, wall {pixels['counts']['wall']}")
    # The pixels and the frame number are read in one script: "follow" may have moved on since.
    frame = get_json(server.port, f"/v1/jobs/{job_id}/snapshots/{pixels['frame']}?fields=kind")
    assert pixels["particles"] == frame["count"] > 0
    # Fluid fills the channel between its walls: most of the canvas, in the fluid's colour.
    assert pixels["painted"] > 0.3 * area, pixels
    assert pixels["counts"]["fluid"] > 0.2 * area, pixels
    assert 0 in frame["kind"] and 1 in frame["kind"]
    assert pixels["counts"]["wall"] > 0.01 * area, pixels

    # The status turns to succeeded, live, in the viewer and in the job list.
    def done():
        state = browser.execute(PAGE_STATE)
        seen.append(state)
        return state if state["status"] in ("succeeded", "failed", "cancelled") else None

    final = wait_until(done, 180, "the job to finish")
    job = get_json(server.port, f"/v1/jobs/{job_id}")
    assert final["status"] == job["status"] == "succeeded", (final, job)
    statuses = [s["status"] for s in seen]
    frames_drawn = sorted({int(s["frame"]) for s in seen if s["frame"] is not None})
    print(f"succeeded after {time.monotonic() - t0:.1f} s; statuses seen {sorted(set(statuses))}; "
          f"frames drawn {frames_drawn}")
    n = job["frames"]
    assert n >= 5, job
    wait_until(lambda: browser.execute(
        "return document.querySelector(`#job-list [data-job-id='${arguments[0]}']`)"
        "?.dataset.status", job_id) == "succeeded", 10, "the job list to show succeeded")
    # Every frame came through the event stream; "follow" shows the newest.
    # (A job that ended before the page opened it is drawn from the frame list first and its
    # events replayed after, so wait for both.)
    state = wait_until(lambda: (lambda s: s if s["frame"] == str(n - 1) and s["live"] >= n
                                else None)(browser.execute(PAGE_STATE)), 20,
                       f"frame {n - 1} drawn and {n} frames announced by the stream")
    assert state["live"] == n, state
    assert browser.execute("return document.getElementById('time-slider').max") == str(n - 1)

    # Tags are text: the markup one is shown verbatim and made no element.
    tags = browser.execute(
        "return [...document.querySelectorAll(`#job-list [data-job-id='${arguments[0]}'] .tag`)]"
        ".map((t) => t.textContent)", job_id)
    assert tags == ["web-test", XSS], tags
    assert no_markup_ran(browser) == {"imgs": 0, "xss": None}

    # The time slider goes back to the first frame (keyboard, as a person would).
    slider = browser.find("#time-slider")
    browser.click(slider)
    browser.type(slider, "\ue011")  # Home
    wait_until(lambda: browser.execute(PAGE_STATE)["frame"] == "0", 20, "frame 0 after Home")
    browser.type(slider, "\ue010")  # End
    wait_until(lambda: browser.execute(PAGE_STATE)["frame"] == str(n - 1), 20, "the last frame")

    # Colour by velocity magnitude and by pressure: the colour bar spans the frame's range.
    last = get_json(server.port, f"/v1/jobs/{job_id}/snapshots/{n - 1}")
    speed = [math.hypot(u, v) for u, v in last["velocity"]]
    for mode, values in (("speed", speed), ("pressure", last["pressure"])):
        browser.click(browser.find(f"#colour-by option[value={mode}]"))
        bar = wait_until(lambda: browser.execute("""
            const c = document.getElementById('viewer-canvas');
            const b = document.getElementById('colour-bar');
            return c.dataset.mode === arguments[0] && !b.hidden ? b.dataset : null;""", mode),
            10, f"colour by {mode}")
        lo, hi = float(bar["lo"]), float(bar["hi"])
        print(f"{mode}: colour bar {lo:.6g} .. {hi:.6g}; from the API {min(values):.6g} .. "
              f"{max(values):.6g}")
        assert math.isclose(lo, min(values), rel_tol=1e-12, abs_tol=1e-300)
        assert math.isclose(hi, max(values), rel_tol=1e-12, abs_tol=1e-300)
        assert hi > lo, f"{mode} varies over the channel"
        painted = browser.execute(CANVAS_PIXELS, {})["painted"]
        assert painted > 0.3 * area

    browser.click(browser.find("#colour-by option[value=speed]"))
    png = browser.screenshot(ARTIFACTS / "viewer.png")
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10000
    print(f"screenshot: {ARTIFACTS / 'viewer.png'} ({len(png)} bytes)")


def test_event_stream_parser_in_the_browser(server, browser):
    """The page reads SSE with fetch (EventSource cannot send a bearer token): its parser,
    fed a stream cut at awkward places, yields the events the server's format holds."""
    browser.get(f"http://127.0.0.1:{server.port}/")
    stream = ("retry: 2000\r\n\r\n: heartbeat\n\nid: 7\nevent: progress\ndata: {\"step\": 3}\n\n"
              "id: 8\r\nevent: snapshot\r\ndata: {\"frame\": 0,\r\ndata:  \"time\": 0}\r\n\r\n"
              "data: no id\n\nid: 9\nevent: status\ndata: {\"status\": \"succeeded\"}\n\n")
    events = browser.execute_async("""
        const [text, done] = arguments;
        import('/web/event_stream.js').then(({EventParser}) => {
          const out = [];
          const p = new EventParser((e) => out.push(e));
          // Cut into 1..5-character pieces, splitting \\r\\n pairs and lines.
          for (let i = 0, k = 1; i < text.length; i += k, k = k % 5 + 1) p.push(text.slice(i, i + k));
          done({events: out, retry: p.retryMs});
        }, (e) => done({error: String(e)}));""", stream)
    assert events.get("retry") == 2000, events
    assert events["events"] == [
        {"id": "7", "event": "progress", "data": "{\"step\": 3}"},
        {"id": "8", "event": "snapshot", "data": "{\"frame\": 0,\n \"time\": 0}"},
        {"id": None, "event": "message", "data": "no id"},
        {"id": "9", "event": "status", "data": "{\"status\": \"succeeded\"}"},
    ], events


def test_with_auth_required_the_token_field_carries_the_token(tmp_path, browser):
    """Against a server with --auth required: without a token the page shows the 401 problem;
    with one pasted into the Token field it lists, submits and follows the event stream (read
    with fetch so that it carries the token too) to the end."""
    import subprocess
    from e2e_support import SERVER_BIN, Server
    data = tmp_path / "data"
    out = subprocess.run([str(SERVER_BIN), "token", "create", "--data", str(data), "--name",
                          "web", "--role", "submit"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    token = out.stdout.strip().splitlines()[0]
    server = Server(data, "--auth", "required", "--workers", "1", "--threads-per-job", "1",
                    "--progress-interval-s", "0.2").start()
    try:
        browser.get(f"http://127.0.0.1:{server.port}/")
        browser.execute("sessionStorage.clear()")
        browser.get(f"http://127.0.0.1:{server.port}/")
        wait_until(lambda: "401" in browser.text("#job-list-error"), 30, "the 401 problem")
        print("without a token:", browser.text("#job-list-error").replace("\n", " | "))
        browser.fill("#api-token", token + "\n")
        browser.execute("document.getElementById('api-token').dispatchEvent(new Event('change'))")
        wait_until(lambda: browser.text("#job-list-error") == "", 30, "the list with the token")
        wait_until(lambda: browser.execute(
            "return document.getElementById('f-resolution-dx').value") != "", 30, "the form")
        browser.execute("location.reload()")
        wait_until(lambda: browser.execute(
            "return document.getElementById('f-resolution-dx').value") != "", 30,
            "the form after a reload (the token stays for the tab)")
        if browser.execute("return document.getElementById('f-leaflet').checked"):
            browser.click(browser.find("#f-leaflet"))
        browser.fill("#f-resolution-dx", DX)
        browser.fill("#f-time-end", END)
        browser.fill("#f-time-output_interval", FRAME_INTERVAL)
        browser.click(browser.find("#submit-job"))
        wait_until(lambda: browser.execute(
            "return document.querySelector('#form-message .submitted code')?.textContent"), 30,
            "the submit to be accepted with the token")
        state = wait_until(lambda: (lambda s: s if s["status"] == "succeeded" else None)(
            browser.execute(PAGE_STATE)), 180, "succeeded through the token-carrying stream")
        assert state["live"] > 0 and state["frame"] is not None, state
        print(f"with the token: succeeded, {state['live']} frames announced by the stream")
    finally:
        server.stop()

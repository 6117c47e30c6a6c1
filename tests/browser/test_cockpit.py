"""The cockpit page (web/) in a real browser: Debian's Chromium driven by Playwright, WebGL on
SwiftShader (no GPU), against `headsteer live` (free ports, a prefix of its own per run).

Playwright never downloads a browser here: it launches the system's `chromium`
(`apt-get install chromium`; scripts/test installs it). Without chromium the tests fail,
unless the machine has no apt-get to install it with: then they are skipped.

The page's test surface is documented in web/README.md ("For browser tests"): `#status` reads
`connected`, `window.cockpit` holds the latest state, health, frames, the page's own axes, and
`project([x, y, z])` gives the CSS pixel of a world point in the main view.

A Python Foxglove client (tests/python/foxglove_client.py, in a thread of its own: Playwright's
sync API owns the main thread's event loop) watches `/controller/state` in sim time beside the
page, to tell when the head stops after the page's input does.

Screenshots: target/cockpit-figures/cockpit_*.png ($HEADSTEER_COCKPIT_FIGURES=docs/figures refreshes the README's).
"""

from __future__ import annotations

import asyncio
import base64
import io
import math
import os
import shutil
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "python"))
from foxglove_client import FoxgloveClient  # noqa: E402
from headsteer_live import LiveRun  # noqa: E402

# From requirements-dev.txt (Pillow comes with matplotlib): missing, the tests fail.
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402
from playwright import sync_api  # noqa: E402

PlaywrightTimeout = sync_api.TimeoutError

VIEWPORT = {"width": 640, "height": 480}  # SwiftShader WebGL is slow: keep it small
CHROMIUM_ARGS = ["--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader"]
# The watchdog (100 ms), then the minimum-jerk filter brings the zero command to the head: its
# horizon D = 5/6 s, the head at rest about 1.2 s after the input stopped (measured;
# docs/live.md), with margin. (The 250 ms stop of the filter is the stepper's, before a step.)
STOP_WITHIN_S = 1.5  # the same bound as tests/python/test_live_server.py
STILL_M = 0.001  # the head "does not move": within 1 mm over a second
STEP_WITHIN_S = 20.0  # holding forward makes the robot step within this
LOAD_TIMEOUT_S = 30  # the page and its modules, from the page server
TARGET_RGB = (230, 40, 200)  # the hidden object's colour (the "object" prop of hidden-object)
# Screenshots: into target/ unless asked for elsewhere (the README's are refreshed with
# HEADSTEER_COCKPIT_FIGURES=docs/figures), so a test run changes no tracked file.
FIGURES = Path(os.environ.get("HEADSTEER_COCKPIT_FIGURES", ROOT / "target" / "cockpit-figures"))
# Overlays the pixel checks look through (the GL canvas is under them).
HIDE_OVERLAYS = "#hud, #main-caption, .caption { visibility: hidden !important; }"


# --- the browser ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def chromium():
    path = shutil.which("chromium")
    if path is None:
        if shutil.which("apt-get") is None:
            pytest.skip("no chromium, and no apt-get to install it (Debian's `chromium`)")
        pytest.fail("chromium is not installed: `apt-get install -y chromium` "
                    "(./scripts/test installs it)")
    return path


@pytest.fixture(scope="module")
def browser(chromium):
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        yield b
        b.close()


@dataclass
class Cockpit:
    """An open cockpit page and what it logged."""

    page: object
    context: object
    errors: list = field(default_factory=list)  # console errors and uncaught exceptions

    def eval(self, js, arg=None):
        return self.page.evaluate(js, arg)

    def head(self):
        """{time, x, y, z, steps, phase, yaw} of the page's latest /controller/state."""
        return self.eval("""() => { const s = window.cockpit.state; if (!s) return null;
            const p = s.head.position, q = s.base.orientation;
            return {time: s.time, x: p.x, y: p.y, z: p.z, steps: s.steps, phase: s.phase,
                    yaw: Math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))}; }""")

    def wait(self, js, timeout_s, what, arg=None):
        try:
            self.page.wait_for_function(js, arg=arg, timeout=timeout_s * 1000, polling=50)
        except PlaywrightTimeout:
            raise AssertionError(f"{what}: not within {timeout_s} s; page: {self.summary()}") from None

    def summary(self):
        return self.eval("""() => { const c = window.cockpit || {}; const s = c.state;
            return {status: document.getElementById('status')?.textContent, connected: c.connected,
                    frameCount: c.frameCount, published: c.published, axes: c.axes, error: c.error,
                    time: s && s.time, head_x: s && s.head.position.x, steps: s && s.steps,
                    phase: s && s.phase, health: c.health}; }""")

    def close(self):
        self.context.close()


def open_cockpit(browser, run, token=True, init_script=None) -> Cockpit:
    """Opens the page (with the run's token in the URL, or none) and waits for `connected`."""
    context = browser.new_context(viewport=VIEWPORT)
    if init_script:
        context.add_init_script(init_script)
    page = context.new_page()
    c = Cockpit(page, context)
    page.on("console", lambda m: m.type == "error" and c.errors.append(
        f"console error: {m.text} ({m.location.get('url', '')})"))
    page.on("pageerror", lambda e: c.errors.append(f"uncaught: {e}"))
    pending = {}
    page.on("request", lambda r: pending.__setitem__(r.url, time.monotonic()))
    page.on("requestfinished", lambda r: pending.pop(r.url, None))
    page.on("requestfailed", lambda r: pending.pop(r.url, None))
    url = run.page_url if token else run.http + "/"
    try:
        page.goto(url, timeout=LOAD_TIMEOUT_S * 1000)
    except PlaywrightTimeout:
        c.close()
        raise AssertionError(f"the page did not load in {LOAD_TIMEOUT_S} s; requests never "
                             f"answered by the page server: {sorted(pending)}") from None
    c.wait("() => document.getElementById('status')?.textContent === 'connected'", 30,
           "#status 'connected'")
    c.wait("() => window.cockpit.state && window.cockpit.frames.size > 0 && "
           "window.cockpit.frameCount > 5", 20, "state, /tf and frames drawn")
    return c


# --- a Python viewer beside the page ------------------------------------------------------

class Watcher:
    """A FoxgloveClient in a thread with its own event loop, collecting `topics`."""

    def __init__(self, url, topics=("/controller/state", "/live/health", "/input/raw")):
        self.url, self.topics = url, topics
        self.loop = asyncio.new_event_loop()
        self.fx = None
        self.ready = threading.Event()
        self.error = None
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()
        if not self.ready.wait(20) or self.error:
            raise AssertionError(f"the watcher did not connect: {self.error!r}")

    def _run(self):
        asyncio.set_event_loop(self.loop)
        try:
            self.loop.run_until_complete(self._main())
        except BaseException as e:  # reported by __init__ or ignored at the end
            self.error = e
            self.ready.set()

    async def _main(self):
        self._stop = asyncio.Event()
        async with FoxgloveClient.connect(self.url) as fx:
            await fx.subscribe(*self.topics)
            await fx.wait_for(lambda: all(fx.latest(t) for t in self.topics if t != "/input/raw"),
                              10, "state and health")
            self.fx = fx
            self.ready.set()
            await self._stop.wait()

    def run(self, coro, timeout=None):
        """Runs a coroutine (e.g. on self.fx) in the watcher's loop; returns its result."""
        return asyncio.run_coroutine_threadsafe(coro, self.loop).result(timeout)

    def states(self):
        return [m.data for m in list(self.fx.messages) if m.topic == "/controller/state"]

    def latest(self, topic="/controller/state"):
        return self.fx.latest(topic)

    def stop(self):
        if self.fx is not None:
            self.loop.call_soon_threadsafe(self._stop.set)
        self.thread.join(10)


def states_after(watcher, t_stop, within=STOP_WITHIN_S):
    """Waits for the states of the second that starts `within` s after t_stop; returns them."""
    t_end = t_stop + within + 1.0
    deadline = time.monotonic() + within + 10
    while watcher.latest()["time"] < t_end:
        assert time.monotonic() < deadline, "no state after the stop"
        time.sleep(0.05)
    return [s for s in watcher.states() if t_stop + within <= s["time"] <= t_end]


def assert_still(settled, t_stop, within=STOP_WITHIN_S, what="the input stopped"):
    """The head moved less than STILL_M over `settled` (states_after)."""
    xs = [s["head"]["position"]["x"] for s in settled]
    assert len(xs) > 100, len(xs)
    trail = [(round(s["time"], 2), round(s["head"]["position"]["x"], 4), s["phase"])
             for s in settled[::20]]
    assert max(xs) - min(xs) < STILL_M, (
        f"head still moving {within} s after {what} at t={t_stop:.3f}: x {min(xs):.4f}.."
        f"{max(xs):.4f} m over the next second (time, x, phase): {trail}")


def wait_until_at_rest(watcher, timeout_s, what):
    """Waits until the head moved less than STILL_M over the last second of sim time."""
    deadline = time.monotonic() + timeout_s
    while True:
        st = watcher.states()
        t = st[-1]["time"]
        last = [s["head"]["position"]["x"] for s in st if s["time"] >= t - 1.0]
        if len(last) > 100 and max(last) - min(last) < STILL_M:
            return st[-1]
        if time.monotonic() > deadline:
            raise AssertionError(f"{what}: the head is not at rest after {timeout_s} s: "
                                 f"x {min(last):.4f}..{max(last):.4f}, phase {st[-1]['phase']}")
        time.sleep(0.1)


# --- pixels -------------------------------------------------------------------------------

def main_view_pixels(c: Cockpit):
    """The main view as an RGB array (H, W, 3), screenshot without the HUD's overlays, with
    the inset rectangles (drawn into the same canvas) masked out (-1)."""
    style = c.page.add_style_tag(content=HIDE_OVERLAYS)
    c.page.wait_for_timeout(100)  # a frame without them
    png = c.page.screenshot()
    style.evaluate("e => e.remove()")
    insets = c.eval("""() => [...document.querySelectorAll('.inset')].map(e => {
        const r = e.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; })""")
    img = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(np.int32)
    pad = 4
    for left, top, right, bottom in insets:
        img[max(0, int(top) - pad):int(bottom) + pad, max(0, int(left) - pad):int(right) + pad] = -1
    return img


def patch(img, x, y, r=2):
    """Mean RGB of the (2r+1)^2 pixels around (x, y) (None if any is masked or outside)."""
    x, y = int(round(x)), int(round(y))
    if not (r <= x < img.shape[1] - r and r <= y < img.shape[0] - r):
        return None
    p = img[y - r:y + r + 1, x - r:x + r + 1].reshape(-1, 3)
    return None if (p < 0).any() else tuple(float(v) for v in p.mean(axis=0))


def shaded_like(rgb, colour):
    """Whether `rgb` is `colour` (0..255) under Lambert shading: k * colour, k in [0.3, 1.05]."""
    cc = sum(c * c for c in colour)
    k = sum(a * c for a, c in zip(rgb, colour)) / cc
    resid = math.sqrt(sum((a - k * c) ** 2 for a, c in zip(rgb, colour)))
    return 0.3 <= k <= 1.05 and resid < 0.12 * math.sqrt(sum(a * a for a in rgb)) + 6, (k, resid)


def count_target(img):
    """Pixels of the hidden object's magenta (230, 40, 200), lit or in shade."""
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    m = (r >= 70) & (b >= 60) & (g <= 0.3 * np.minimum(r, b)) & (r >= 0.95 * b) & (r <= 1.4 * b)
    return int(m.sum())


def save(c: Cockpit, name):
    FIGURES.mkdir(parents=True, exist_ok=True)
    c.page.screenshot(path=str(FIGURES / name))
    return FIGURES / name


# --- tests --------------------------------------------------------------------------------

def test_page_loads_without_errors_and_draws_the_robot_where_it_projects(browser):
    with LiveRun(duration=40) as run:
        c = open_cockpit(browser, run)
        try:
            config = c.eval("() => window.cockpit.config")
            assert config["websocket"] == run.ws_url
            assert c.eval("() => window.cockpit.error") is None
            # The head camera's view: a lit scene, not one colour.
            img = main_view_pixels(c)
            px = img.reshape(-1, 3)
            px = px[(px >= 0).all(axis=1)]
            colours, counts = np.unique(px, axis=0, return_counts=True)
            assert len(colours) >= 10 and counts.max() < 0.9 * len(px), (
                f"main view blank: {len(colours)} colours, the commonest "
                f"{colours[counts.argmax()]} on {counts.max() / len(px):.0%}")
            # The follow camera as the main view: the robot's links where project() says.
            c.eval("() => window.cockpit.swap('left')")
            c.wait("() => window.cockpit.slots.main === 'chase'", 5, "swap")
            c.page.wait_for_timeout(300)
            links = {link["name"]: link["shapes"][0] for link in config["links"]}
            points = c.eval("""(names) => names.map(([name, xyz]) => {
                const f = window.cockpit.frames.get(name); if (!f) return null;
                const p = [0, 1, 2].map(i => f[i] * xyz[0] + f[4 + i] * xyz[1] + f[8 + i] * xyz[2] + f[12 + i]);
                // Beside the robot, at the same height: background.
                const bg = [1.2, -1.2, 0.8, -0.8, 0.5, -0.5].map(dy => window.cockpit.project([p[0], p[1] + dy, p[2]]));
                return {name, p, px: window.cockpit.project(p), bg}; })""",
                            [[n, links[n]["xyz"]] for n in ("BODY", "HEAD_LINK1", "RARM_LINK6", "LARM_LINK6")])
            img = main_view_pixels(c)
            for pt in points:
                assert pt and pt["px"], pt
                seen = patch(img, *pt["px"])
                bg = next((b for b in (patch(img, *q) for q in pt["bg"] if q) if b), None)
                assert seen and bg, f"{pt} off the main view or under an inset"
                x, y = pt["px"]
                colour = [round(v * 255) for v in links[pt["name"]]["rgba"][:3]]
                ok, fit = shaded_like(seen, colour)
                assert ok, f"{pt['name']} at pixel {x:.0f},{y:.0f}: {seen} is not its colour {colour} {fit}"
                assert math.dist(seen, bg) > 25, f"{pt['name']}: {seen} like the background {bg}"
            assert not c.errors, c.errors
        finally:
            c.close()


def test_holding_w_moves_the_head_forward_and_makes_the_robot_step(browser):
    with LiveRun(duration=60) as run:
        c = open_cockpit(browser, run)
        watcher = Watcher(run.ws_url)
        try:
            h0 = c.head()
            published0 = c.eval("() => window.cockpit.published")
            trips0 = watcher.latest("/live/health")["watchdog_trips"]
            t_down = time.monotonic()
            c.page.keyboard.down("KeyW")
            c.wait("() => window.cockpit.axes[0] === 1", 2, "W: axes[0] = 1")
            c.wait("(x0) => window.cockpit.state.head.position.x > x0 + 0.01", 5,
                   "head forward by 1 cm", h0["x"])
            c.wait("() => window.cockpit.state.steps > 0", STEP_WITHIN_S, "a step")
            published = c.eval("() => window.cockpit.published") - published0
            held_s = time.monotonic() - t_down
            trips = watcher.latest("/live/health")["watchdog_trips"] - trips0
            c.page.keyboard.up("KeyW")
            c.wait("() => window.cockpit.axes.every(a => a === 0)", 1, "released: axes zero")
            c.wait("() => window.cockpit.inputRaw && window.cockpit.inputRaw.axes[0] === 0", 2,
                   "the server's command zero")
            rest = wait_until_at_rest(watcher, 15, "after releasing W")
            assert rest["steps"] > 0
            health = watcher.latest("/live/health")
            assert health["fell"] is False and health["source"] == "page", health
            # Printed, not asserted: under SwiftShader the page's main thread is busy drawing.
            print(f"\nW held {held_s:.1f} s: the page published {published} inputs "
                  f"({published / held_s:.0f} Hz, publish_hz 100), watchdog trips meanwhile: "
                  f"{trips}; late ticks of the run: {health['late_ticks']}")
            assert not c.errors, c.errors
        finally:
            watcher.stop()
            c.close()
        run.stop()
        report = run.report()
    refusals = {k: v for k, v in report.items() if k.startswith("refused_") or "refused" in k}
    print(f"refusals: {refusals}")  # a tick later than 100 ms refuses a queued sample as stale
    assert report["steps"] > 0 and report["page_inputs_accepted"] > 100, report
    assert report["clients_refused"] == 0 and report["messages_refused"] == 0, refusals


def test_releasing_w_stops_the_head(browser):
    with LiveRun(duration=40) as run:
        c = open_cockpit(browser, run)
        watcher = Watcher(run.ws_url)
        try:
            x0 = watcher.latest()["head"]["position"]["x"]
            c.page.keyboard.down("KeyW")
            c.page.wait_for_timeout(150)  # short: the head stays inside the safe circle
            c.page.keyboard.up("KeyW")
            t_release = watcher.latest()["time"]
            settled = states_after(watcher, t_release)
            states = watcher.states()
            assert max(s["head"]["position"]["x"] for s in states) > x0 + 0.003, "no push"
            assert all(s["steps"] == 0 for s in states), "a step started"
            assert not c.errors, c.errors
            assert_still(settled, t_release, what="W was released")
        finally:
            watcher.stop()
            c.close()


FAKE_PAD = """
(() => {
  const button = () => ({ pressed: false, touched: false, value: 0 });
  const pad = { id: 'Test pad (STANDARD GAMEPAD)', index: 0, connected: true, mapping: 'standard',
                timestamp: 0, axes: [0, 0, 0, 0], buttons: Array.from({ length: 17 }, button),
                vibrationActuator: null };
  window.__testPad = pad;
  window.__setPad = (axes, buttons) => {
    pad.axes = axes.slice();
    pad.buttons = Array.from({ length: 17 }, (_, i) => {
      const v = (buttons || {})[i] || 0; return { pressed: v > 0.5, touched: v > 0, value: v }; });
    pad.timestamp = performance.now();
  };
  Object.defineProperty(Navigator.prototype, 'getGamepads',
    { configurable: true, value: function () { return [pad, null, null, null]; } });
  const connect = () => { const e = new Event('gamepadconnected'); e.gamepad = pad; window.dispatchEvent(e); };
  if (document.readyState === 'complete') connect(); else window.addEventListener('load', connect);
})();
"""


def test_keys_and_gamepad_map_to_the_documented_axes(browser):
    """web/README.md's tables, read back from window.cockpit.axes (a page without the token:
    it computes its axes but publishes nothing, so the robot does not move)."""
    with LiveRun(duration=60) as run:
        c = open_cockpit(browser, run, token=False, init_script=FAKE_PAD)
        try:
            keys = {"KeyW": (0, 1), "KeyS": (0, -1), "KeyA": (1, 1), "KeyD": (1, -1),
                    "KeyR": (2, 1), "KeyF": (2, -1), "KeyQ": (3, -1), "KeyE": (3, 1),
                    "ArrowUp": (4, -1), "ArrowDown": (4, 1), "ArrowLeft": (5, 1),
                    "ArrowRight": (5, -1)}
            for key, (axis, sign) in keys.items():
                want = [0] * 6
                want[axis] = sign
                c.page.keyboard.down(key)
                c.wait("(w) => JSON.stringify(window.cockpit.axes) === JSON.stringify(w)", 2,
                       f"{key} -> {want}", want)
                c.page.keyboard.up(key)
                c.wait("() => window.cockpit.axes.every(a => a === 0)", 2, f"{key} released")
            pad_cases = [
                ({"axes": [0, -1, 0, 0]}, [1, 0, 0, 0, 0, 0]),  # left stick up: forward
                ({"axes": [-1, 0, 0, 0]}, [0, 1, 0, 0, 0, 0]),  # left stick left: y +
                ({"axes": [0, 0, -1, 0]}, [0, 0, 0, 0, 0, 1]),  # right stick left: yaw +
                ({"axes": [0, 0, 0, -1]}, [0, 0, 0, 0, -1, 0]),  # right stick up: pitch -
                ({"axes": [0, 0, 0, 0], "buttons": {7: 1}}, [0, 0, 1, 0, 0, 0]),  # RT: z +
                ({"axes": [0, 0, 0, 0], "buttons": {6: 1}}, [0, 0, -1, 0, 0, 0]),  # LT: z -
                ({"axes": [0, 0, 0, 0], "buttons": {5: 1}}, [0, 0, 0, 1, 0, 0]),  # RB: roll +
                ({"axes": [0, 0, 0, 0], "buttons": {4: 1}}, [0, 0, 0, -1, 0, 0]),  # LB: roll -
                ({"axes": [0, -0.1, 0, 0]}, [0, 0, 0, 0, 0, 0]),  # inside the dead zone (0.12)
                ({"axes": [0, -0.56, 0, 0]}, [0.5, 0, 0, 0, 0, 0]),  # rescaled: (0.56-0.12)/0.88
            ]
            for pad, want in pad_cases:
                c.eval("(p) => window.__setPad(p.axes, p.buttons)", pad)
                c.wait("(w) => window.cockpit.axes.every((a, i) => Math.abs(a - w[i]) < 1e-6)", 2,
                       f"pad {pad} -> {want}", want)
            # Keyboard and pad add and are clamped; both keys of an axis cancel.
            c.eval("() => window.__setPad([0, -1, 0, 0])")
            c.page.keyboard.down("KeyW")
            c.wait("() => window.cockpit.axes[0] === 1", 2, "W + stick up clamped to 1")
            c.page.keyboard.down("KeyS")
            c.wait("() => window.cockpit.axes[0] === 1", 2, "W + S cancel, the stick remains")
            c.page.keyboard.up("KeyW")
            c.page.keyboard.up("KeyS")
            c.eval("() => window.__setPad([0, 0, 0, 0])")
            c.wait("() => window.cockpit.axes.every(a => a === 0)", 2, "all released")
            assert c.eval("() => window.cockpit.published") == 0, "published without a token"
            assert not c.errors, c.errors
        finally:
            c.close()
        run.stop()
        report = run.report()
    assert report["page_inputs_accepted"] == 0 and report["clients_refused"] == 0, report


def test_a_gamepad_steers_the_same_way(browser):
    with LiveRun(duration=60) as run:
        c = open_cockpit(browser, run, init_script=FAKE_PAD)
        watcher = Watcher(run.ws_url)
        try:
            x0 = c.head()["x"]
            c.eval("() => window.__setPad([0, -1, 0, 0])")  # left stick full up
            c.wait("() => window.cockpit.axes[0] === 1", 2, "stick up: axes[0] = 1")
            c.wait("(x0) => window.cockpit.state.head.position.x > x0 + 0.01", 5,
                   "head forward by 1 cm", x0)
            c.wait("() => window.cockpit.state.steps > 0", STEP_WITHIN_S, "a step")
            c.eval("() => window.__setPad([0, 0, 0, 0])")
            c.wait("() => window.cockpit.axes.every(a => a === 0)", 1, "stick released")
            rest = wait_until_at_rest(watcher, 15, "after releasing the stick")
            assert rest["steps"] > 0
            assert not c.errors, c.errors
        finally:
            watcher.stop()
            c.close()
        run.stop()
        report = run.report()
    assert report["steps"] > 0 and report["fell"] is False, report


def test_closing_the_page_stops_the_head_and_the_robot_stands(browser):
    with LiveRun("--world", "rapier", duration=40) as run:
        c = open_cockpit(browser, run)
        watcher = Watcher(run.ws_url)
        try:
            x0 = watcher.latest()["head"]["position"]["x"]
            # Briefly: the head must stay inside the safe circle, or the robot steps (and the
            # step, not the page, moves the head on).
            c.page.keyboard.down("KeyW")
            c.page.wait_for_timeout(150)
            errors = list(c.errors)
            c.close()  # W still held: the page's last message said x = 1
            t_close = watcher.latest()["time"]
            settled = states_after(watcher, t_close)
            assert max(s["head"]["position"]["x"] for s in watcher.states()) > x0 + 0.003
            assert all(s["phase"] == "steering" for s in settled), "a step was triggered"
            health = watcher.latest("/live/health")
            assert not health["input_fresh"] and health["source"] == "none", health
            assert not errors, errors
        finally:
            watcher.stop()
            c.close()
        run.stop()
        report = run.report()
    assert report["fell"] is False and report["watchdog_trips"] >= 1, report
    assert_still(settled, t_close, what="the page was closed")


def scenario(name):
    """The rows (t, [x, y, z, roll, pitch, yaw]) of scenarios/<name>.csv."""
    rows = []
    for line in (ROOT / "scenarios" / f"{name}.csv").read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            v = [float(s) for s in line.split(",")]
            rows.append((v[0], v[1:7]))
    return rows


def command_at(rows, t):
    """The scenario's command at t: linear between rows, the last row after the end."""
    if t <= rows[0][0]:
        return rows[0][1]
    for (t0, a), (t1, b) in zip(rows, rows[1:]):
        if t0 <= t <= t1:
            f = (t - t0) / (t1 - t0) if t1 > t0 else 1.0
            return [x + f * (y - x) for x, y in zip(a, b)]
    return rows[-1][1]


def test_the_hidden_object_appears_in_the_head_camera_after_the_turn(browser):
    """find-hidden-object, live: its commands published at 100 Hz on the page's channel with the
    token (the page itself is opened without one: it only watches), in real time (93 s). The
    object's magenta is absent from the head camera at the start, present after the turn."""
    rows = scenario("find-hidden-object")
    end = rows[-1][0]
    with LiveRun("--world", "rapier", "--scene", "hidden-object", duration=end + 40) as run:
        c = open_cockpit(browser, run, token=False)
        watcher = Watcher(run.ws_url, topics=("/controller/state", "/live/health", "/input/raw",
                                              "/camera/head/image"))
        counts = []
        visible_at_start = watcher.latest("/live/health")["object_visible"]
        try:
            config = c.eval("() => window.cockpit.config")
            target = next(p for p in config["props"] if p["name"] == "object")
            assert [round(v * 255) for v in target["rgba"][:3]] == list(TARGET_RGB)
            at_start = count_target(main_view_pixels(c))
            save(c, "cockpit_start.png")

            # The script is played by the robot's clock (its sim time), not the wall clock:
            # on a loaded machine the live loop falls behind real time, and a script played
            # by the wall would be squeezed into fewer ticks.
            t_start = watcher.latest()["time"]

            def script_time():
                return watcher.latest()["time"] - t_start

            async def drive():
                fx = watcher.fx
                ch = await fx.advertise("/cockpit/input", "headsteer.CockpitInput")
                await asyncio.sleep(0.2)
                seq = 0
                while (t := script_time()) < end:
                    seq += 1
                    await fx.publish(ch, {"token": run.token, "sequence": seq, "buttons": 0,
                                          "axes": command_at(rows, t)})
                    await asyncio.sleep(0.01)
                return seq

            driving = asyncio.run_coroutine_threadsafe(drive(), watcher.loop)
            best = (0, None)
            while not driving.done():
                t = script_time()
                if t >= 70.0:  # the turn starts at 67 s
                    n = count_target(main_view_pixels(c))
                    counts.append((round(t, 1), n, round(c.head()["yaw"], 2)))
                    if n > best[0]:
                        best = (n, t)
                        save(c, "cockpit_object.png")
                time.sleep(0.5)
            sent = driving.result()
            last = watcher.latest()
            images = [m.data for m in list(watcher.fx.messages) if m.topic == "/camera/head/image"]
            seen_by_world = [m.data["object_visible"] for m in list(watcher.fx.messages)
                             if m.topic == "/live/health"]
            assert not c.errors, c.errors
        finally:
            watcher.stop()
            c.close()
        run.stop()
        report = run.report()
    print(f"\ntarget pixels at the start: {at_start}; after the turn (time s, pixels, base yaw): "
          f"{counts}")
    assert sent >= 0.5 * end * 100, sent  # about 100 Hz (fewer while the machine is busy)
    assert report["fell"] is False, report
    assert last["steps"] >= 5, last["steps"]
    assert at_start < 10, f"the object is seen at the start: {at_start} pixels"
    assert best[0] >= 200, f"the object is not seen after the turn: {counts}"
    # A second method agrees: the server's ray-cast head camera (foxglove.RawImage) has no
    # magenta in its first image and has it after the turn, as the page's WebGL view.
    def raycast(m):
        rgb = np.frombuffer(base64.b64decode(m["data"]), np.uint8)
        return count_target(rgb.reshape(m["height"], m["width"], 3))
    assert len(images) > 10, len(images)
    assert raycast(images[0]) == 0, raycast(images[0])
    assert max(raycast(m) for m in images) > 20
    # And a third: the world's visibility check (view frustum and occluders, /live/health):
    # not visible at the start, visible after the turn.
    assert visible_at_start is False and any(seen_by_world), (visible_at_start, seen_by_world[-5:])
    assert raycast(images[0]) == 0 and raycast(images[-1]) > 20, (
        raycast(images[0]), raycast(images[-1]))

"""`headsteer view FILE.mcap`: a recorded run played back over the live server's protocol.

The log is read back independently with the official `mcap` package: what the server plays
must be the log's own messages (same JSON), paced by the speed, and a seek must show the
state recorded at that time. Playback requests without the run's token change nothing.
"""

import asyncio
import json
import re
import subprocess
import time
import urllib.request
from urllib.parse import parse_qs, urlparse

import mcap.reader
import pytest

from foxglove_client import FoxgloveClient
from headsteer_live import headsteer_bin


@pytest.fixture(scope="module")
def log(tmp_path_factory):
    path = tmp_path_factory.mktemp("view") / "turn.mcap"
    subprocess.run([headsteer_bin(), "run", "--scenario", "turn-on-spot", "--log", str(path)],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(path, "rb") as f:
        states = {m.log_time: json.loads(m.data)
                  for _, ch, m in mcap.reader.make_reader(f).iter_messages()
                  if ch.topic == "/controller/state"}
    return path, states


class View:
    def __init__(self, path):
        self.proc = subprocess.Popen(
            [headsteer_bin(), "view", str(path), "--foxglove", "127.0.0.1:0",
             "--web", "127.0.0.1:0", "--duration", "60"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        lines = [self.proc.stdout.readline(), self.proc.stdout.readline()]
        page = re.search(r"cockpit: (http://\S+)", lines[0])
        ws = re.search(r"foxglove: (ws://\S+)", lines[1])
        assert page and ws, (lines, self.proc.stderr.read() if self.proc.poll() else "")
        self.page_url, self.ws_url = page.group(1), ws.group(1)
        u = urlparse(self.page_url)
        self.http = f"http://{u.netloc}"
        self.token = parse_qs(u.query)["token"][0]

    def close(self):
        self.proc.kill()
        self.proc.wait()


async def playback(url, token, states, end_s):
    async with FoxgloveClient.connect(url) as fx:
        await fx.subscribe("/controller/state", "/view/status")
        await fx.wait_for(lambda: len(fx.of("/view/status")) >= 3, 10, "view status")
        status = fx.latest("/view/status")
        assert status["playing"] and status["speed"] == 1.0 and status["end"] == end_s
        # Playing at 1x: sim time advances about as fast as the wall clock.
        s0, w0 = fx.latest("/controller/state")["time"], time.monotonic()
        await asyncio.sleep(1.0)
        s1, w1 = fx.latest("/controller/state")["time"], time.monotonic()
        assert 0.5 < (s1 - s0) / (w1 - w0) < 1.5, (s0, s1)
        # Every state played is the log's, byte for byte after JSON decoding.
        for m in fx.of("/controller/state"):
            assert m.data == states[m.log_time], m.log_time

        ch = await fx.advertise("/cockpit/playback", "headsteer.Playback")
        await asyncio.sleep(0.2)
        # Without the token nothing changes (still playing, no jump).
        await fx.publish(ch, {"op": "seek", "time": 30.0, "speed": 0})
        await fx.publish(ch, {"token": "0" * 32, "op": "pause", "time": 0, "speed": 0})
        await asyncio.sleep(0.5)
        assert fx.latest("/view/status")["playing"]
        assert fx.latest("/controller/state")["time"] < 10.0

        # Pause, then seek to 30 s: the state recorded at 30 s is shown at once, and stays.
        await fx.publish(ch, {"token": token, "op": "pause", "time": 0, "speed": 0})
        await fx.publish(ch, {"token": token, "op": "seek", "time": 30.0, "speed": 0})
        await fx.wait_for(lambda: fx.latest("/controller/state")["time"] >= 29.9, 5, "the seek")
        await asyncio.sleep(0.5)
        shown = fx.latest("/controller/state")
        assert shown == states[30_000_000_000]
        status = fx.latest("/view/status")
        assert not status["playing"] and abs(status["time"] - 30.0) < 1e-9
        # Faster: 4x from 30 s.
        await fx.publish(ch, {"token": token, "op": "speed", "time": 0, "speed": 4.0})
        await fx.publish(ch, {"token": token, "op": "play", "time": 0, "speed": 0})
        await asyncio.sleep(1.0)
        status = fx.latest("/view/status")
        assert status["playing"] and status["speed"] == 4.0
        assert 31.5 < fx.latest("/controller/state")["time"] < 36.0


def test_view_plays_the_log_seeks_and_obeys_only_the_token(log):
    path, states = log
    end_s = max(states) / 1e9
    view = View(path)
    try:
        page = json.loads(urllib.request.urlopen(view.http + "/cockpit.json").read())
        assert page["mode"] == "view" and page["view"]["end_s"] == end_s
        assert page["playback_topic"] == "/cockpit/playback"
        assert page["websocket"] == view.ws_url
        asyncio.run(playback(view.ws_url, view.token, states, end_s))
    finally:
        view.close()

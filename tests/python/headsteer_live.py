"""Shared by the Python and browser tests: the headsteer binary and a running `headsteer live`.

The binary is `$HEADSTEER_BIN` if set, else `<target>/debug/headsteer` as `cargo test
--workspace --locked` builds it (`./scripts/test` runs that before pytest, so the build here
is a no-op; `cargo build --bin headsteer` would select other dependency features and rebuild
half the tree).

`LiveRun` starts `headsteer live --json` on free ports (`--foxglove 127.0.0.1:0 --web
127.0.0.1:0`) with a prefix of its own (`hs-test-<pid>-<n>`), so runs never collide, reads the
two URLs it prints first, and at the end parses the exit report (the last line of stdout).
"""

from __future__ import annotations

import functools
import itertools
import json
import os
import queue
import re
import shutil
import signal
import subprocess
import threading
import time
from pathlib import Path
from urllib.parse import parse_qs, urlparse

ROOT = Path(__file__).resolve().parents[2]


@functools.cache
def headsteer_bin() -> str:
    if os.environ.get("HEADSTEER_BIN"):
        return os.environ["HEADSTEER_BIN"]
    cargo = shutil.which("cargo")
    assert cargo, "no $HEADSTEER_BIN and no cargo"
    # The same selection as the README's test command, so the binary is fresh and nothing
    # is rebuilt with other features.
    subprocess.run(
        [cargo, "test", "--workspace", "--locked", "--no-run", "--quiet",
         "--manifest-path", str(ROOT / "Cargo.toml")],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return str(target / "debug" / "headsteer")


_runs = itertools.count(1)


def unique_prefix() -> str:
    """A service prefix no other run of this or another test process uses."""
    return f"hs-test-{os.getpid()}-{next(_runs)}"


class LiveRun:
    """`headsteer live` in a subprocess. Use as a context manager; `report()` waits for the end.

    Attributes once started: `page_url` (with the token), `token`, `http` (`http://host:port`),
    `host` (`127.0.0.1:port`), `ws_url` (`ws://127.0.0.1:port`), `prefix`.
    """

    def __init__(self, *args: str, duration: float | None = 20.0, start_timeout: float = 60.0):
        self.prefix = unique_prefix()
        cmd = [headsteer_bin(), "live", "--json", "--prefix", self.prefix,
               "--foxglove", "127.0.0.1:0", "--web", "127.0.0.1:0", *args]
        if duration is not None:
            cmd += ["--duration", str(duration)]
        self.cmd = cmd
        self.start_timeout = start_timeout
        self.proc: subprocess.Popen | None = None
        self._lines: queue.Queue = queue.Queue()
        self.stdout: list[str] = []
        self.stderr = ""
        self._report = None

    def __enter__(self) -> "LiveRun":
        self.proc = subprocess.Popen(self.cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     text=True, bufsize=1)
        self._stderr_chunks: list[str] = []
        self._pumps = [threading.Thread(target=f, daemon=True)
                       for f in (self._pump_stdout, self._pump_stderr)]
        for t in self._pumps:
            t.start()
        deadline = time.monotonic() + self.start_timeout
        self.page_url = self.ws_url = None
        while self.page_url is None or self.ws_url is None:
            try:
                line = self._lines.get(timeout=max(0.01, deadline - time.monotonic()))
            except queue.Empty:
                self.kill()
                raise AssertionError(f"headsteer live printed no URLs in {self.start_timeout} s: "
                                     f"{self.stdout} {self.stderr_text()}") from None
            if line is None:
                self.proc.wait()
                raise AssertionError(f"headsteer live exited {self.proc.returncode} before its "
                                     f"URLs: {self.stdout} {self.stderr_text()}")
            if m := re.match(r"cockpit: (http://\S+)", line):
                self.page_url = m.group(1)
            elif m := re.match(r"foxglove: (ws://\S+)", line):
                self.ws_url = m.group(1)
        u = urlparse(self.page_url)
        self.host = u.netloc
        self.http = f"http://{u.netloc}"
        self.token = parse_qs(u.query)["token"][0]
        return self

    def __exit__(self, *exc):
        self.kill()

    def _pump_stdout(self):
        for line in self.proc.stdout:
            line = line.rstrip("\n")
            self.stdout.append(line)
            self._lines.put(line)
        self._lines.put(None)

    def _pump_stderr(self):
        for line in self.proc.stderr:
            self._stderr_chunks.append(line)

    def stderr_text(self) -> str:
        return "".join(getattr(self, "_stderr_chunks", []))

    def stop(self):
        """Asks the run to stop now (SIGTERM: it still prints its report)."""
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)

    def report(self, timeout: float = 90.0) -> dict:
        """Waits for the run to end and returns its exit report (the last stdout line)."""
        if self._report is None:
            try:
                self.proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.kill()
                raise AssertionError(f"headsteer live still running after {timeout} s") from None
            for t in self._pumps:  # they end at the pipes' end of file
                t.join(timeout=10)
            assert self.proc.returncode == 0, (
                f"headsteer live exited {self.proc.returncode}: {self.stderr_text()}")
            self._report = json.loads(self.stdout[-1])
        return self._report

    def kill(self):
        if self.proc and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()

"""Start a ``branchguard`` server (fog, attack proxy) in its own process, know when it is
ready and what it did from the structured events it reports, and stop it cleanly.

One launcher for the demo, the experiments, the tests and the benchmarks. The server writes
one JSON object per line to its ``--events`` file (``{"event": "listening", "port": ...}``,
``accepted``, ``refused``, ``closed``, ``protocol-error``, ``stopped``; the proxy:
``touched``), so nothing here depends on the wording of a log line.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

from branchguard.errors import BranchguardError


class ServerProcess:
    """``branchguard ARGS --events FILE`` (or ``--port-file FILE`` with ``events=False``, for
    servers older than events); ``port`` is known once the constructor returns."""

    def __init__(self, args: list[str], workdir: str, name: str = "server",
                 env: dict | None = None, timeout: float = 120.0, events: bool = True):
        stamp = time.monotonic_ns()
        base = os.path.join(str(workdir), f"{name}-{stamp}")
        self.name, self.log_path = name, base + ".log"
        self.events_path, self.port_file = base + ".events", base + ".port"
        self._log = open(self.log_path, "w")  # noqa: SIM115 - closed in stop()
        extra = ["--events", self.events_path] if events else ["--port-file", self.port_file]
        self.proc = subprocess.Popen([sys.executable, "-m", "branchguard", *args, *extra],
                                     stdout=self._log, stderr=subprocess.STDOUT, env=env)
        try:
            if events:
                self.ready = self.wait_for("listening", timeout)
                self.port = int(self.ready["port"])
            else:
                self.ready = {}
                self.port = self._wait_port_file(timeout)
        except BranchguardError:
            self.stop(kill=True)
            raise

    def _wait_port_file(self, timeout: float) -> int:
        deadline = time.monotonic() + timeout
        while not os.path.exists(self.port_file):
            self._check_alive(deadline, "write its port file")
            time.sleep(0.05)
        with open(self.port_file) as f:
            return int(f.read())

    def _check_alive(self, deadline: float, what: str) -> None:
        if self.proc.poll() is not None:
            raise BranchguardError(f"{self.name} exited ({self.proc.returncode}) before it "
                                   f"could {what}: {self.log().strip()[-600:]}")
        if time.monotonic() > deadline:
            raise BranchguardError(f"{self.name} did not {what} in time; see {self.log_path}")

    def events(self, kind: str | None = None) -> list[dict]:
        """Every event reported so far (a line still being written is left for later)."""
        if not os.path.exists(self.events_path):
            return []
        with open(self.events_path) as f:
            lines = f.read().split("\n")[:-1]
        out = [json.loads(line) for line in lines if line]
        return [e for e in out if kind is None or e["event"] == kind]

    def wait_for(self, kind: str, timeout: float = 15.0, **match) -> dict:
        """The first event of ``kind`` whose fields equal ``match``; waits (bounded) for it."""
        deadline = time.monotonic() + timeout
        while True:
            for e in self.events(kind):
                if all(e.get(k) == v for k, v in match.items()):
                    return e
            self._check_alive(deadline, f"report {kind} {match or ''}".strip())
            time.sleep(0.02)

    def wait_count(self, kind: str, n: int, timeout: float = 15.0) -> list[dict]:
        """The events of ``kind`` once there are at least ``n``; waits (bounded)."""
        deadline = time.monotonic() + timeout
        while len(found := self.events(kind)) < n:
            self._check_alive(deadline, f"report {n} {kind} events (has {len(found)})")
            time.sleep(0.02)
        return found

    def log(self) -> str:
        if not self._log.closed:
            self._log.flush()
        with open(self.log_path) as f:
            return f.read()

    def stop(self, kill: bool = False, timeout: float = 15.0) -> int | None:
        """SIGTERM (a clean stop: sessions closed, ``stopped`` reported) or SIGKILL."""
        if self.proc.poll() is None:
            self.proc.kill() if kill else self.proc.terminate()
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        if not self._log.closed:
            self._log.close()
        return self.proc.returncode

    def __enter__(self) -> ServerProcess:
        return self

    def __exit__(self, *exc) -> None:
        self.stop()


def fog_process(model: str, workdir: str, *args: str, port: int = 0, name: str = "fog",
                env: dict | None = None, events: bool = True,
                timeout: float = 120.0) -> ServerProcess:
    """``branchguard fog serve --model MODEL --port PORT ARGS`` as a ServerProcess; ``timeout``
    bounds the wait for it to listen."""
    return ServerProcess(["fog", "serve", "--model", str(model), "--port", str(port), *args],
                         workdir, name, env=env, events=events, timeout=timeout)

"""Tests that can fail: break the code on purpose, one mutation at a time, and run the test
that names the behaviour; each must fail (docs/results/tests.md).

    python benchmarks/mutants.py                 # all (about 7 minutes here)
    python benchmarks/mutants.py proxy flight    # those whose name contains a word

Each mutation replaces one exact piece of source (it must occur once: a stale mutation
stops with an AssertionError), runs pytest on the test, and puts the file back (also on
Ctrl-C). Exit status 1 when a test passes against broken code.
"""
import pathlib
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
M = [
 ("proxy that alters nothing", "src/branchguard/attacks/transforms.py",
  "        return alter_branches(data, n, [k], cfg.magnitude, cfg.rng)\n", "        return data\n",
  "tests/attacks/test_attacks.py::test_every_mode_is_handled[plain proxy]"),
 ("edge that accepts every reply", "src/branchguard/runtime/edge.py",
  "match = all(ev.data[i * n:(i + 1) * n] == expected[i] for i in verified) if verified \\\n",
  "match = True if verified \\\n",
  "tests/attacks/test_attacks.py::test_every_mode_is_handled[malicious fog]"),
 ("C memory plan without reuse", "src/branchguard/firmware/export.py",
  "        t.offset = offset\n", "        t.offset = sum(o.size for o in placed)\n",
  "tests/firmware/test_export_c.py::test_memory_plan_reuses_dead_tensors"),
 ("parser that never settles after CLOSE", "src/branchguard/protocol/connection.py",
  "            return ConnectionClosed() if self._eof else NEED_DATA\n",
  "            return ConnectionClosed() if self._eof else Close(0)\n",
  "tests/protocol/test_fuzz.py"),
 ("fog top not registered", "src/branchguard/cli/main.py",
  'runtime_cli.fog_app.command("top")(top_cli.top_command)\n', "\n",
  "tests/cli/test_cli.py::test_version_and_help"),
 ("poses delivered 4 ms late", "src/branchguard/flightsim/flight.py",
  "        self.pending = (t + p.latency_s,", "        self.pending = (t + p.latency_s + 0.004,",
  "tests/flightsim/test_flight.py::test_a_short_flight_per_predictor[frontnet]"),
 ("Ray pool that never recovers from a lost replica", "src/branchguard/fleet/ray_pool.py",
  "        rid = next(self._ids)\n        response = self._data_handle()",
  "        if getattr(self, '_dead', False):\n            raise PoolError('dead')\n"
  "        self._dead = True if hasattr(self, '_seen') and self._seen > 60 else False\n"
  "        self._seen = getattr(self, '_seen', 0) + 1\n"
  "        rid = next(self._ids)\n        response = self._data_handle()",
  "tests/fleet/test_ray_pool.py::test_ray_pool_serves_edges_and_survives_a_killed_replica"),
]
only = sys.argv[1:]
survivors = 0
for name, f, old, new, test in M:
    if only and not any(o in name for o in only):
        continue
    p = ROOT / f
    src = p.read_text()
    assert src.count(old) == 1, (name, src.count(old))
    p.write_text(src.replace(old, new))
    try:
        t0 = time.time()
        r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider",
                            test], cwd=ROOT, capture_output=True, text=True, timeout=900)
        last = [line for line in r.stdout.splitlines() if line.strip()][-1]
        survivors += r.returncode == 0
        print(f"{'fails (good)' if r.returncode else 'PASSES (bad)'} | {name} | {test} | "
              f"{last} | {time.time() - t0:.0f} s", flush=True)
    finally:
        p.write_text(src)
sys.exit(1 if survivors else 0)

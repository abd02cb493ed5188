"""Coverage-guided fuzzing of every byte parser, in Python (atheris) and in C (libFuzzer).

    python benchmarks/fuzz.py --runs 1000000                 # every target, Python and C
    python benchmarks/fuzz.py --targets protocol,bgm --runs 20000 --json runs/fuzz.json

Python targets (branchguard/fuzzing.py, atheris from the `fuzz` extra, branchguard's modules
instrumented for coverage): protocol (the codec in every state, plain and authenticated),
cpx (the CPX reassembler), bgm (the model file reader), key (the key file reader). C targets
(firmware/c/fuzz/, `clang -fsanitize=fuzzer,address,undefined`): c-protocol (the C edge's
codec after its HELLO, with the conformance vectors' configuration), c-protocol-auth (the
same in authenticated mode, with the vectors' key: HACL*'s HKDF and ChaCha20-Poly1305
instrumented too) and c-cpx (its CPX reassembly). Not yet: the model-step interpreter (its
tables are compiled in, not read).
Each target runs in its own process from its seed corpus (the conformance vectors, real
streams, the golden models, key files) for --runs inputs; the report gives inputs run,
coverage (libFuzzer's `cov`, edges for C, instrumented Python branches for atheris), the
corpus size, inputs/s and the findings: every crash input is kept under WORK/<target>/crashes/
and should become a conformance vector or a regression test (tests/fuzz_regressions/). Exit
status 1 on any finding.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PY_TARGETS = ("protocol", "cpx", "bgm", "key")
C_TARGETS = ("c-protocol", "c-protocol-auth", "c-cpx")
CHILD = """
import sys, atheris
with atheris.instrument_imports(include=["branchguard"]):
    import branchguard.engine.fileformat  # noqa: F401  (the targets import them lazily)
    import branchguard.protocol.cpx  # noqa: F401
    import branchguard.protocol.crypto  # noqa: F401
    from branchguard import fuzzing
target = fuzzing.TARGETS[sys.argv[1]]
atheris.Setup([sys.argv[0], *sys.argv[2:]], target)
atheris.Fuzz()
"""


def _libfuzzer_stats(log: str) -> dict:
    """The last status line of a libFuzzer (or atheris) log: inputs, cov, corpus, exec/s."""
    last = None
    for line in log.splitlines():
        if re.match(r"#\d+\s", line) and "cov:" in line:
            last = line
    if last is None:
        return {}
    n = int(re.match(r"#(\d+)", last).group(1))
    cov = re.search(r"cov: (\d+)", last)
    corp = re.search(r"corp: (\d+)", last)
    eps = re.search(r"exec/s: (\d+)", last)
    return {"inputs": n, "coverage": int(cov.group(1)) if cov else None,
            "corpus": int(corp.group(1)) if corp else None,
            "exec_per_s": int(eps.group(1)) if eps else None}


def _seed_dir(name: str, work: str) -> str:
    from branchguard import fuzzing

    d = os.path.join(work, name, "corpus")
    os.makedirs(d, exist_ok=True)
    base = {"c-protocol": "protocol", "c-protocol-auth": "protocol", "c-cpx": "cpx"}.get(
        name, name)
    for i, s in enumerate(fuzzing.seeds(base)):
        if name in ("c-protocol", "c-protocol-auth"):  # fog -> edge bytes after the HELLO
            if s[0] != (6 if name.endswith("auth") else 2):  # edge awaiting ACCEPT
                continue
            s = s[2:]
        with open(os.path.join(d, f"seed-{i}"), "wb") as f:
            f.write(s)
    return d


def run_python(name: str, runs: int, seed: int, work: str, timeout: float) -> dict:
    corpus = _seed_dir(name, work)
    crashes = os.path.join(work, name, "crashes") + os.sep
    os.makedirs(crashes, exist_ok=True)
    t0 = time.time()
    max_len = 65536 if name == "bgm" else 8192  # the golden model files are up to ~16 KB
    p = subprocess.run([sys.executable, "-c", CHILD, name, f"-runs={runs}", f"-seed={seed}",
                        f"-artifact_prefix={crashes}", f"-max_len={max_len}",
                        "-rss_limit_mb=4096", corpus], capture_output=True, text=True,
                       timeout=timeout, cwd=work)
    return _result(name, "python (atheris)", p, crashes, time.time() - t0)


def build_c(work: str) -> str | None:
    """The libFuzzer binaries (clang), or None without clang."""
    cc = shutil.which("clang")
    if cc is None:
        return None
    out = os.path.join(work, "c-build")
    os.makedirs(out, exist_ok=True)
    c = os.path.join(ROOT, "src", "branchguard", "firmware", "c")
    flags = ["-g", "-O1", "-fsanitize=fuzzer,address,undefined", "-fno-sanitize-recover=all",
             "-D_DEFAULT_SOURCE", "-I", c, "-I", os.path.join(c, "hacl"), "-I",
             os.path.join(c, "hacl", "karamel", "include"), "-I",
             os.path.join(c, "hacl", "karamel", "krmllib", "dist", "minimal")]
    hacl = sorted(os.path.join(c, "hacl", f) for f in os.listdir(os.path.join(c, "hacl"))
                  if f.endswith(".c"))
    # the libraries are compiled once (instrumented, without libFuzzer's main) and linked into
    # each target: HACL* under ASan + UBSan is most of the build
    lib_flags = [f.replace("fuzzer,", "fuzzer-no-link,") for f in flags]

    def obj(src: str) -> str:
        o = os.path.join(out, os.path.basename(src)[:-2] + ".o")
        subprocess.run([cc, *lib_flags, "-c", "-o", o, src], check=True, capture_output=True,
                       text=True)
        return o

    from concurrent.futures import ThreadPoolExecutor

    sources = [os.path.join(c, "bg_protocol.c"), os.path.join(c, "bg_crypto.c"), *hacl,
               os.path.join(c, "bg_cpx.c")]
    with ThreadPoolExecutor(min(4, os.cpu_count() or 1)) as pool:
        objs = list(pool.map(obj, sources))
    crypto, cpx = objs[:-1], objs[-1:]
    for name, src, libs, extra in (
            ("c-protocol", "protocol.c", crypto, []),
            ("c-protocol-auth", "protocol.c", crypto, ["-DBG_FUZZ_AUTH"]),
            ("c-cpx", "cpx.c", cpx, [])):
        subprocess.run([cc, *flags, *extra, "-o", os.path.join(out, name),
                        os.path.join(c, "fuzz", src), *libs],
                       check=True, capture_output=True, text=True)
    return out


def run_c(name: str, build: str, runs: int, seed: int, work: str, timeout: float) -> dict:
    corpus = _seed_dir(name, work)
    crashes = os.path.join(work, name, "crashes") + os.sep
    os.makedirs(crashes, exist_ok=True)
    t0 = time.time()
    p = subprocess.run([os.path.join(build, name), f"-runs={runs}", f"-seed={seed}",
                        f"-artifact_prefix={crashes}", "-max_len=8192", corpus],
                       capture_output=True, text=True, timeout=timeout, cwd=work)
    return _result(name, "C (libFuzzer + ASan + UBSan)", p, crashes, time.time() - t0)


def _result(name, kind, p, crashes, seconds) -> dict:
    log = p.stdout + p.stderr
    found = sorted(f for f in os.listdir(crashes) if not f.startswith("."))
    r = {"target": name, "kind": kind, "exit": p.returncode, "seconds": round(seconds, 1),
         **_libfuzzer_stats(log), "findings": [os.path.join(crashes, f) for f in found]}
    if r.get("inputs"):  # libFuzzer's own figure is 0 on short runs
        r["exec_per_s"] = round(r["inputs"] / max(seconds, 1e-9))
    if p.returncode and not found:  # it stopped for another reason: say why
        r["findings"].append(log.strip().splitlines()[-1] if log.strip() else "no output")
    return r


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--targets", default=",".join(PY_TARGETS + C_TARGETS))
    ap.add_argument("--runs", type=int, default=1_000_000, help="inputs per target")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--work", default=None, help="corpora and crashes (default: a temp dir)")
    ap.add_argument("--timeout", type=float, default=3600, help="seconds per target")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    names = [t.strip() for t in args.targets.split(",") if t.strip()]
    bad = [n for n in names if n not in PY_TARGETS + C_TARGETS]
    if bad or args.runs < 1:
        sys.exit(f"error: unknown target {bad[0]!r} (one of {', '.join(PY_TARGETS + C_TARGETS)})"
                 if bad else "error: --runs must be at least 1")
    work = os.path.abspath(args.work or tempfile.mkdtemp(prefix="bg-fuzz-"))
    os.makedirs(work, exist_ok=True)
    results = []
    build = None
    if any(n in C_TARGETS for n in names):
        build = build_c(work)
    for n in names:
        if n in PY_TARGETS:
            try:
                import atheris  # noqa: F401
            except ImportError:
                results.append({"target": n, "skipped": "atheris is not installed "
                                                        "(pip install 'branchguard[fuzz]')"})
                continue
            r = run_python(n, args.runs, args.seed, work, args.timeout)
        elif build is None:
            results.append({"target": n, "skipped": "clang is not installed"})
            continue
        else:
            r = run_c(n, build, args.runs, args.seed, work, args.timeout)
        results.append(r)
        print(f"{n:11s} {r.get('inputs', '?'):>9} inputs in {r['seconds']:7.1f} s "
              f"({r.get('exec_per_s', '?')}/s), coverage {r.get('coverage', '?')}, corpus "
              f"{r.get('corpus', '?')}, findings {len(r['findings'])}", flush=True)
        for f in r["findings"]:
            print(f"    {f}")
    for r in results:
        if "skipped" in r:
            print(f"{r['target']:11s} skipped: {r['skipped']}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"runs": args.runs, "seed": args.seed, "work": work, "results": results},
                      f, indent=2)
    sys.exit(1 if any(r.get("findings") for r in results) else 0)


if __name__ == "__main__":
    main()

"""The security experiments, measured and recorded: docs/results/security.json (and .md).

    python benchmarks/security.py                   # all four, ~10 min on 2 cores
    python benchmarks/security.py --only timeline   # one of attacks, auth, detection, timeline

1. ``branchguard experiment attacks --frames 60``: every attack mode through the MITM proxy
   (plain and authenticated) and from a compromised fog, random-weight model N = 8, K = 1.
2. Authenticated mode over more than 1,000 frames: the byte-altering modes through the proxy,
   230 frames each (``experiments.attacks.attack_matrix`` with a key file).
3. ``branchguard experiment detection --branches 2,4,8 --trials 200``: frames and seconds to
   detect a one-branch attack against 1 - (1 - K/N)^n, with a KS test.
4. ``branchguard experiment security-timeline``: the paper's in-field demo on the shipped
   model.

Each section is replaced in docs/results/security.json with its own machine, commit and
command; sections this script does not make (the fuzzing table of benchmarks/fuzz.py) are
kept. Then ``python benchmarks/results.py`` writes the page.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "results" / "security.json"
PARTS = ("attacks", "auth", "detection", "timeline")
ORDER = ["Every attack mode", "Authenticated mode over more than 1,000 frames",
         "Fuzzing the parsers", "Detection against the theory", "The paper's in-field demo"]
AUTH_MODES = ["tamper-one", "tamper-all", "targeted", "replay", "stale", "garbage"]


def _meta(command: str) -> dict:
    from branchguard.cli.camera import run_meta

    return run_meta() | {"command": command}


def _cli(*args: str) -> None:
    subprocess.run([sys.executable, "-m", "branchguard", *args], check=True, cwd=ROOT)


def _delay(v) -> float | None:
    return None if v is None else round(v, 2)


def attacks(work: str, frames: int) -> dict:
    _cli("experiment", "attacks", "--frames", str(frames), "--out", f"{work}/attacks")
    rows = json.loads(pathlib.Path(f"{work}/attacks/attacks.json").read_text())
    who = {"proxy": "MITM", "fog": "compromised fog"}
    table = [[who[r["where"]], "on" if r["auth"] else "off", r["mode"], r["touched"],
              r["detected"], r["rejected"], r["link_lost"], r["fog_output"],
              r["first_reaction_frame"], _delay(r["first_reaction_s"])] for r in rows]
    return {"title": "Every attack mode",
            "meta": _meta(f"branchguard experiment attacks --frames {frames}"),
            "text": [f"{frames} frames per mode, K = 1 of N = 8 (a random-weight model: "
                     "verification compares bytes, so accuracy does not matter), deadline "
                     "250 ms, `delay` adds 400 ms. Columns as docs/security.md defines them."],
            "tables": [{"columns": ["attacker", "auth", "mode", "touched", "detected",
                                    "rejected", "link lost", "fog out", "first",
                                    "delay [s]"], "rows": table}],
            "notes": [f"Crashes of edge or fog: 0 (every one of the {len(rows)} runs "
                      "returned its counts)."]}


def auth(work: str, frames: int) -> dict:
    from branchguard.experiments.attacks import attack_matrix, random_model_file
    from branchguard.protocol.crypto import write_key

    os.makedirs(f"{work}/auth", exist_ok=True)
    model, key = random_model_file(8, f"{work}/auth"), f"{work}/auth/psk.key"
    write_key(key)
    rows = attack_matrix(model, f"{work}/auth", frames, key, AUTH_MODES, "proxy", lambda: None)
    table = [[r["mode"], r["frames"], r["touched"], r["rejected"], r["detected"],
              r["first_reaction_frame"]] for r in rows]
    total = [sum(r[k] for r in rows) for k in ("frames", "touched", "rejected", "detected")]
    table.append(["all", *total, None])
    caught = sum(r["rejected"] >= r["touched"] for r in rows)
    return {"title": "Authenticated mode over more than 1,000 frames",
            "meta": _meta(f"python benchmarks/security.py --only auth --auth-frames {frames}"),
            "text": [f"The proxy alters bytes in each mode for {frames} frames, "
                     "authenticated mode on (a pre-shared key), random-weight model N = 8."],
            "tables": [{"columns": ["mode", "frames", "touched", "rejected",
                                    "detected by verification", "first reaction (frame)"],
                        "rows": table}],
            "notes": [f"{total[2]:,} of the {total[1]:,} frames the MITM altered were rejected "
                      f"(every altered frame rejected in {caught} of {len(rows)} modes)."]}


def detection(work: str, trials: int) -> dict:
    _cli("experiment", "detection", "--branches", "2,4,8", "--trials", str(trials),
         "--out", f"{work}/detection")
    res = json.loads(pathlib.Path(f"{work}/detection/detection.json").read_text())["results"]
    shutil.copy(f"{work}/detection/detection.png", ROOT / "docs" / "img" / "detection.png")

    def cells(d: dict) -> str:
        return " / ".join(f"{d[k]:.2f}" for k in ("0.5", "1.0", "1.5", "2.0"))

    table = [[r["branches"], r["verify"], r["trials"], round(r["fps"], 1),
              f"{r['mean_frames']:.2f} ({r['theory_mean_frames']:.2f})", cells(r["p_within"]),
              cells(r["theory_within"]), r["ks_statistic"] and round(r["ks_statistic"], 3),
              round(r["ks_pvalue"], 3)] for r in res]
    return {"title": "Detection against the theory",
            "meta": _meta(f"branchguard experiment detection --branches 2,4,8 --trials {trials}"),
            "tables": [{"columns": ["N", "K", "trials", "measured fps",
                                    "mean frames (theory)", "P within 0.5 / 1 / 1.5 / 2 s",
                                    "theory at measured fps", "KS D", "KS p"], "rows": table}],
            "figures": [{"alt": "detection", "file": "detection.png"}],
            "notes": ["The KS test at the 1 % level: " + ", ".join(
                f"N = {r['branches']} " + ("rejects" if r["ks_pvalue"] < 0.01 else "does not "
                                           "reject") + " the theory" for r in res)]}


def timeline(work: str) -> dict:
    _cli("experiment", "security-timeline", "--out", f"{work}/timeline")
    r = json.loads(pathlib.Path(f"{work}/timeline/timeline.json").read_text())
    shutil.copy(f"{work}/timeline/timeline.png", ROOT / "docs" / "img" / "security-timeline.png")
    from branchguard.engine import load_model

    fp = load_model(str(ROOT / "models" / "mbv2-8.bgm")).fingerprint
    ph = r["phases"]
    rows = [["attack", f"frames {ph['attack_start']}-{ph['attack_end'] - 1}"],
            ["verification on from", f"frame {ph['verification_on']}"],
            ["x shift, unverified attack (m, mean against the honest fog)",
             _delay(r["x_shift_unverified_m"])],
            ["detected at", f"frame {r['detected_frame']}, {r['detection_delay_s']:.2f} s after "
             "verification came on" if r["detected_frame"] else "never"],
            ["fog output during the verified attack (frames)",
             r["fog_frames_while_verified_attack"]],
            ["trust restored", f"frame {r['trust_restored_frame']}, {r['recovery_s']:.2f} s "
             "after the attack" if r["trust_restored_frame"] else "never"]]
    return {"title": "The paper's in-field demo",
            "meta": _meta("branchguard experiment security-timeline"),
            "text": [f"The shipped model (fingerprint {fp[:16]}...), a rendered follow-me "
                     "sequence, a compromised fog running the targeted attack (x pulled below "
                     "1 m: the drone would back away)."],
            "tables": [{"columns": ["", "measured"], "rows": rows}],
            "figures": [{"alt": "timeline", "file": "security-timeline.png"}]}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", choices=PARTS, action="append")
    ap.add_argument("--frames", type=int, default=60)
    ap.add_argument("--auth-frames", type=int, default=230)
    ap.add_argument("--trials", type=int, default=200)
    args = ap.parse_args(argv)
    from threadpoolctl import threadpool_limits

    doc = json.loads(RESULTS.read_text()) if RESULTS.exists() else {
        "title": "Security", "about": "The threat model, the defences and how each "
        "experiment is run: docs/security.md.", "sections": []}
    with tempfile.TemporaryDirectory() as work, threadpool_limits(1):
        made = {"attacks": lambda: attacks(work, args.frames),
                "auth": lambda: auth(work, args.auth_frames),
                "detection": lambda: detection(work, args.trials),
                "timeline": lambda: timeline(work)}
        for part in args.only or PARTS:
            sec = made[part]()
            old = [i for i, s in enumerate(doc["sections"]) if s["title"] == sec["title"]]
            if old:
                doc["sections"][old[0]] = sec
            else:
                doc["sections"].append(sec)
            doc["sections"].sort(key=lambda s: ORDER.index(s["title"]) if s["title"] in ORDER
                                 else len(ORDER))
            RESULTS.write_text(json.dumps(doc, indent=1) + "\n")
            print(f"{part}: recorded in {RESULTS.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""How a run's records are read for an attack (detection.attack_outcome), in the demo's
report: the detection is the first mismatch inside the attack, recovery the first trusted
frame after it, a mismatch outside it a false alarm."""

from branchguard.detection import attack_outcome
from branchguard.sim.demo import DemoConfig, summarize


def _rec(seq, match, state, source="fog"):
    return {"seq": seq, "t": seq / 10, "ms": {"e2e": 50.0}, "match": match, "state": state,
            "source": source, "pose": [1.0, 0, 0, 0], "truth": [1.0, 0, 0, 0], "link": True}


def test_demo_report_reads_detection_recovery_and_false_alarms():
    states = {**{s: "TRUSTED" for s in range(1, 21)}, 12: "ALARM", 13: "ALARM",
              14: "RECOVERING", 15: "RECOVERING", 16: "RECOVERING", 17: "TRUSTED"}
    matches = {s: True for s in range(1, 21)}
    matches.update({4: False, 12: False, 13: False})    # 4: before the attack (false alarm)
    recs = [_rec(s, matches[s], states[s]) for s in range(1, 21)]
    r = summarize(recs, DemoConfig(attack_from=10, attack_to=15), wall_s=2.0)
    a = r["attack"]
    assert a["detected_frame"] == 12 and abs(a["detection_delay_s"] - 0.2) < 1e-9
    assert a["trust_restored_frame"] == 17
    assert r["false_alarms"] == 1 and r["mismatches"] == 3


def test_attack_outcome_bounds():
    recs = [{"t": t, "alarm": t in (1, 7), "ok": t >= 8} for t in range(10)]
    kw = {"at": lambda r: r["t"], "alarm": lambda r: r["alarm"], "trusted": lambda r: r["ok"]}
    det, back = attack_outcome(recs, 2, 5, **kw)
    assert det["t"] == 7 and back["t"] == 8            # an alarm after the end still counts
    det, _ = attack_outcome(recs, 2, 5, within=True, **kw)
    assert det is None                                  # ... unless only the window does
    assert attack_outcome(recs, 2, 9.5, **kw)[1] is None

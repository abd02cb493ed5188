"""The documented conformance vectors (docs/protocol.md section 9) hold for this
implementation, and the committed file is the one the generator writes."""

import json
import os

from branchguard.protocol import vectors

FILE = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "conformance",
                    "protocol-v1.json")


def load() -> dict:
    with open(FILE) as f:
        return json.load(f)


def test_committed_vectors_are_current():
    assert load() == json.loads(json.dumps(vectors.document()))


def test_every_vector_passes_whole_and_byte_by_byte():
    assert vectors.check(load()) == []


def test_the_runner_can_fail():
    """A vector with a wrong expectation is reported: the check is not vacuous."""
    doc = load()
    vec = next(v for v in doc["vectors"] if v["name"] == "hello_seq_1")
    doc["vectors"] = [dict(vec, expect=["error 6"])]
    assert len(vectors.check(doc)) == 2


def test_vectors_cover_every_code_and_message_type():
    outcomes = {e for v in load()["vectors"] for e in v["expect"]}
    for code in (1, 3, 6, 7, 8):
        assert f"error {code}" in outcomes
    for code in (1, 2, 4, 5):
        assert f"refuse {code}" in outcomes
    for kind in ("accept", "trunk 1", "branches 1", "decline 1 5 250", "close 0", "closed",
                 "peer-error 7"):
        assert kind in outcomes

"""models/manifest.json describes the shipped files as they are (re-shipping updates it)."""

import hashlib
import json
import pathlib

MODELS = pathlib.Path(__file__).parent.parent.parent / "models"


def test_manifest_matches_the_shipped_files():
    manifest = json.loads((MODELS / "manifest.json").read_text())
    shipped = {p.name for p in MODELS.iterdir() if p.suffix in (".pt", ".bgm")}
    assert set(manifest["files"]) == shipped
    for name, entry in manifest["files"].items():
        blob = (MODELS / name).read_bytes()
        assert hashlib.sha256(blob).hexdigest() == entry["sha256"], name
        assert len(blob) == entry["bytes"], name
        assert entry["made_by"], name
    from branchguard.engine import load_model

    assert load_model(str(MODELS / "mbv2-8.bgm")).fingerprint == \
        manifest["files"]["mbv2-8.bgm"]["fingerprint"]

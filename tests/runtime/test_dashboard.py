"""deploy/grafana: the dashboard asks only for metrics the fog exports, and shows each."""

import json
import re
from pathlib import Path

from prometheus_client.parser import text_string_to_metric_families

from branchguard.runtime.metrics import FogMetrics

ROOT = Path(__file__).resolve().parents[2]
DASHBOARD = ROOT / "deploy" / "grafana" / "dashboards" / "branchguard-fog.json"
NAME = re.compile(r"\bbranchguard_[a-z_]+\b")


def _exported() -> tuple[set[str], set[str]]:
    """Every series name the fog's /metrics text holds, and the metric families."""
    m = FogMetrics()
    # the per-replica series appear once a replica has answered a batch, as in a serving fog
    m.replica_compute.labels("0").observe(0.01)
    text = m.text()
    families = list(text_string_to_metric_families(text))
    series = {s.name for f in families for s in f.samples}
    return series, {f.name for f in families}


def _exprs() -> list[str]:
    d = json.loads(DASHBOARD.read_text())
    assert d["uid"] and d["panels"]
    exprs = []
    for p in d["panels"]:
        assert p["title"] and p["targets"], p
        for t in p["targets"]:
            assert t["expr"].strip(), (p["title"], t)
            exprs.append(t["expr"])
    return exprs


def test_every_dashboard_expression_names_an_exported_metric():
    series, _ = _exported()
    for expr in _exprs():
        names = NAME.findall(expr)
        assert names, f"no branchguard metric in {expr!r}"
        for n in names:
            assert n in series, f"{n} (in {expr!r}) is not exported by the fog"
        assert expr.count("(") == expr.count(")"), expr


def test_every_exported_metric_is_on_the_dashboard():
    _, families = _exported()
    shown = {re.sub(r"_(total|bucket|sum|count)$", "", n) for e in _exprs()
             for n in NAME.findall(e)}
    missing = {f for f in families if not f.endswith("_created")  # prometheus-client's own
               and f not in shown and f.removesuffix("_total") not in shown}
    assert not missing, f"exported but not on the dashboard: {sorted(missing)}"


def test_a_renamed_metric_would_fail():
    """The check above is not vacuous: a name the fog does not export is caught."""
    series, _ = _exported()
    assert "branchguard_frames_served_total" not in series
    assert "branchguard_frames_total" in series


def test_the_compose_example_refers_to_files_that_exist():
    import yaml

    deploy = ROOT / "deploy"
    compose = yaml.safe_load((deploy / "compose.yml").read_text())
    for svc in compose["services"].values():
        for vol in svc.get("volumes", []):
            src = vol.split(":")[0]
            assert (deploy / src).exists(), vol
    prom = yaml.safe_load((deploy / "prometheus" / "prometheus.yml").read_text())
    assert prom["scrape_configs"][0]["static_configs"][0]["targets"] == ["fog:9100"]
    for f in (deploy / "grafana" / "provisioning").rglob("*.yml"):
        assert yaml.safe_load(f.read_text())["apiVersion"] == 1

"""The fog on a Ray Serve pool: real edges, a replica killed mid-run, a wrong model refused.

Ray runs on this machine only (a local cluster with ray.cluster_utils.Cluster); every wait
is bounded. Skipped when the fleet extra (ray[serve]) is not installed.
"""

import contextlib
import time

import numpy as np
import pytest

ray = pytest.importorskip("ray")
pytest.importorskip("ray.serve")

# one worker runs the whole module (make test: --dist loadfile): split across two xdist
# workers, each built its own local cluster, and one module's Serve controller died under
# the other's tests (CI, 2026-12-17)

from branchguard.engine import load_model  # noqa: E402

# a gateway's first Serve deployment: ~20 s on a quiet 2-core machine, but beside two busy
# processes it ran past the launcher's default 120 s (CI, 2026-12-24); still bounded
RAY_START_S = 300.0
# Serve's replacement of a killed replica took 65 s beside two rendering processes on 2
# cores (CI, 2026-12-24), past the 60 s this test once allowed; the frames wait this long
REPLICA_BACK_S = 180.0
from branchguard.runtime.edge import EdgeConfig, EdgeRuntime  # noqa: E402


def gpus() -> int:
    try:
        import torch
    except ImportError:
        return 0
    return torch.cuda.device_count()


@pytest.fixture(scope="module")
def cluster():
    from ray.cluster_utils import Cluster

    c = Cluster(initialize_head=True, head_node_args={"num_cpus": 2, "num_gpus": gpus(),
                                                      "include_dashboard": False})
    ray.init(address=c.address, log_to_driver=False, configure_logging=False)
    yield c
    ray.shutdown()
    c.shutdown()


def _delete(app: str) -> None:
    """Remove a Serve application an earlier test left; none at all (no Serve controller on
    the cluster: the last gateway's pool stopped it) is as good."""
    from ray import serve
    from ray.serve.exceptions import RayServeException

    with contextlib.suppress(RayServeException):
        serve.delete(app)


def frames(edge, n, sleep=0.0):
    recs = []
    for _ in range(n):
        recs.append(edge.step(np.zeros((96, 160), np.uint8)))
        time.sleep(sleep)
    return recs


@pytest.mark.slow
def test_ray_pool_serves_edges_and_survives_a_killed_replica(cluster, tiny_model_file,
                                                             start_fog):
    model = load_model(str(tiny_model_file()))
    fog = start_fog(tiny_model_file(), "--pool", "ray", "--replicas", "1", "--ray-address",
                    cluster.address, "--backend", "native", "--metrics-port", "0",
                    timeout=RAY_START_S)
    assert fog.ready["pool"] == "RayPool" and fog.ready["replicas"] == 1
    edge = EdgeRuntime(model, EdgeConfig("127.0.0.1", fog.port, verify=2, deadline_ms=1000,
                                         backoff_s=(0.05, 0.2)))
    edge.connect()
    before = frames(edge, 60)
    assert all(r.source == "fog" and r.match for r in before), \
        [(i, r.source, r.error, r.ms.get("e2e")) for i, r in enumerate(before)
         if r.source != "fog" or not r.match]
    # kill the replica: Serve starts a new one; meanwhile the edge flies on its fallback
    from ray import serve

    from branchguard.fleet.ray_pool import APP_PREFIX

    [replica] = [a for a in ray.util.list_named_actors(all_namespaces=True)
                 if "SERVE_REPLICA" in a["name"]]
    killed = replica["name"]
    ray.kill(ray.get_actor(replica["name"], namespace=replica["namespace"]), no_restart=True)
    t_kill = time.monotonic()
    # the kill lands asynchronously (a frame sent just after it may still be answered by the
    # dying replica), so serving has resumed when 10 frames in a row are served again
    recs, t_back, run = [], None, 0
    while time.monotonic() - t_kill < REPLICA_BACK_S:  # bounded in time
        rec = frames(edge, 1, 0.1)[0]
        recs.append(rec)
        run = run + 1 if rec.source == "fog" else 0
        if run == 1:
            t_back = time.monotonic() - t_kill
        if run == 10:
            break
    assert run == 10, "the pool never came back"
    assert any(r.source != "fog" for r in recs), "the killed replica was never missed"
    after = frames(edge, 30)
    edge.close()
    every = before + recs + after
    assert not any(r.match is False for r in every)  # 0 mismatches, 0 false alarms
    assert all(r.pose is not None for r in every)  # a pose on every frame
    assert all(r.source == "fog" for r in after)
    lost = sum(r.source != "fog" for r in recs)
    assert t_back is not None and t_back < REPLICA_BACK_S, t_back
    print(f"replica killed: {lost} frames without the fog, served again after {t_back:.1f} s")
    # the frames after the kill were served by a new replica of the same application
    apps = serve.status().applications
    ours = APP_PREFIX + model.fingerprint[:16]
    assert ours in apps and str(apps[ours].status).endswith("RUNNING"), apps
    replicas = [a["name"] for a in ray.util.list_named_actors(all_namespaces=True)
                if "SERVE_REPLICA" in a["name"]]
    assert replicas and killed not in replicas, (killed, replicas)
    # the gateway's per-replica histogram: one series per replica rank, timed on the replica
    from branchguard.runtime.top import metrics_url, scrape

    m = scrape(metrics_url(f"127.0.0.1:{fog.ready['metrics_port']}"))
    name = "branchguard_replica_compute_seconds"
    ranks = m.label_values(f"{name}_count", "replica")
    assert ranks and all(r.isdigit() for r in ranks) and len(ranks) <= 2, ranks
    batches = sum(m.get(f"{name}_count", replica=r) for r in ranks)
    assert 0 < batches <= len(every)  # a late answer is computed but not "fog" at the edge
    assert m.get(f"{name}_sum", replica=ranks[0]) > 0


@pytest.mark.slow
def test_a_replica_of_another_model_is_never_used(cluster, tiny_model_file):
    from ray import serve

    from branchguard.errors import BranchguardError
    from branchguard.fleet.ray_pool import APP_PREFIX, RayPool

    ours = load_model(str(tiny_model_file(seed=0)))
    _delete(APP_PREFIX + ours.fingerprint[:16])  # no deployment of ours is running
    # a node whose file differs from the gateway's: its replica refuses to start
    with pytest.raises(BranchguardError, match="did not start|fingerprint"):
        RayPool(str(tiny_model_file(seed=1)), ours.fingerprint, 1, "fast",
                address=cluster.address)
    serve.delete(APP_PREFIX + ours.fingerprint[:16])


@pytest.mark.slow
def test_two_gateways_share_one_deployment(cluster, tiny_model_file, start_fog):
    model = load_model(str(tiny_model_file()))

    from branchguard.fleet.ray_pool import APP_PREFIX

    _delete(APP_PREFIX + model.fingerprint[:16])  # whatever an earlier test left
    args = ("--pool", "ray", "--ray-address", cluster.address, "--backend", "native")
    first = start_fog(tiny_model_file(), *args, timeout=RAY_START_S)
    second = start_fog(tiny_model_file(), *args, timeout=RAY_START_S)
    # the first gateway deploys the pool, the second finds it and shares it
    assert [first.ready["pool_shared"], second.ready["pool_shared"]] == [False, True]
    for fog in (first, second):
        edge = EdgeRuntime(model, EdgeConfig("127.0.0.1", fog.port, verify=2, deadline_ms=1000))
        edge.connect()
        assert all(r.source == "fog" and r.match for r in frames(edge, 20))
        edge.close()


def test_gpu_replicas_are_checked_before_anything_is_deployed(cluster, tiny_model_file):
    """--device cuda: one GPU per replica, reserved from Ray; a cluster without enough GPUs
    is refused at once (Serve would otherwise wait for them forever), and a device or
    backend a replica cannot use is refused before Ray is touched."""
    from ray import serve

    from branchguard.errors import BranchguardError
    from branchguard.fleet.ray_pool import APP_PREFIX, RayPool, _deployment

    assert _deployment(1).ray_actor_options["num_gpus"] == 1
    assert _deployment().ray_actor_options["num_gpus"] == 0
    path = str(tiny_model_file(seed=3))  # a model no other test deploys
    fp = load_model(path).fingerprint
    with pytest.raises(BranchguardError, match="only the torch backend|needs the torch"):
        RayPool(path, fp, 1, "native", address=cluster.address, device="cuda")
    with pytest.raises(BranchguardError, match="must be cpu or cuda"):
        RayPool(path, fp, 1, "torch", address=cluster.address, device="cuda:1")
    if gpus() == 0:
        with pytest.raises(BranchguardError, match="need a GPU each; the Ray cluster has 0"):
            RayPool(path, fp, 1, "torch", address=cluster.address, device="cuda")
        assert APP_PREFIX + fp[:16] not in serve.status().applications


@pytest.mark.slow
@pytest.mark.skipif(gpus() == 0, reason="needs a CUDA GPU (the device machine)")
def test_a_gpu_replica_serves_edges_bit_for_bit(cluster, tiny_model_file, start_fog):
    model = load_model(str(tiny_model_file(seed=4)))
    fog = start_fog(tiny_model_file(seed=4), "--pool", "ray", "--replicas", "1",
                    "--ray-address", cluster.address, "--device", "cuda",
                    timeout=RAY_START_S)
    edge = EdgeRuntime(model, EdgeConfig("127.0.0.1", fog.port, verify=2, deadline_ms=2000))
    edge.connect()
    assert all(r.source == "fog" and r.match for r in frames(edge, 30))
    edge.close()

"""The fog's compute pool on Ray Serve: replicas that each load the model file, check its
fingerprint, and micro-batch the frames of every gateway that sends them some.

A gateway (``fog serve --pool ray``) keeps the connections, the protocol, authentication,
ordering and shedding (runtime/fog.py); it sends each batch it forms to the deployment and
checks that every answer comes from a replica serving its own fingerprint and answers the
request it sent. Ray is imported only here (the ``fleet`` extra).
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import itertools
import logging
import time

import numpy as np

from branchguard.errors import BranchguardError

log = logging.getLogger("branchguard.fleet")
APP_PREFIX = "branchguard-"
# Replies of a 16-frame batch are ~0.8 MB. Frames travel over Serve's gRPC transport (see
# RayPool._data_handle); calls through a default handle (the start-up checks and timing) are
# Ray actor calls, whose replies this setting returns inline over the RPC instead of through
# the object store (the default limit is 100 kB). A cluster started elsewhere
# (--ray-address) may be started with the same setting:
#   ray start --head --system-config='{"max_direct_call_object_size": 2097152}'
RAY_SYSTEM_CONFIG = {"max_direct_call_object_size": 2 << 20}
DEPLOYMENT = "BranchReplica"


class PoolError(RuntimeError):
    """An answer the gateway cannot use (another model, another request)."""


def _deployment(gpus: float = 0):
    """The replica class; ``gpus``: GPUs each replica reserves (1 for the torch backend on
    CUDA: Ray then shows the replica only its own GPU, as device ``cuda``)."""
    from ray import serve

    # the replica runs its methods on its own event loop, one thread hop less per request;
    # no access-log line per request (errors and Serve's own messages are still logged)
    @serve.deployment(name=DEPLOYMENT,
                      ray_actor_options={"num_cpus": 1, "num_gpus": gpus, "runtime_env": {
                          "env_vars": {"RAY_SERVE_RUN_USER_CODE_IN_SEPARATE_THREAD": "0"}}},
                      logging_config={"enable_access_log": False},
                      max_ongoing_requests=32, max_constructor_retry_count=1,
                      health_check_period_s=1.0, health_check_timeout_s=10.0,
                      graceful_shutdown_timeout_s=1.0)
    class BranchReplica:
        """All N branches of the frames it is sent, batched across callers."""

        def __init__(self, model_path: str, fingerprint: str, backend: str, threads: int,
                     device: str = "cpu"):
            from branchguard.engine import Engine, load_model

            model = load_model(model_path)
            if model.fingerprint != fingerprint:  # the replica fails; Serve never routes to it
                raise BranchguardError(f"{model_path} on this node has fingerprint "
                                       f"{model.fingerprint[:16]}..., the gateway serves "
                                       f"{fingerprint[:16]}...")
            self.fingerprint = model.fingerprint
            self.name = _replica_name()
            self.engine = Engine(model, backend, device, threads)
            self.engine.warm_up()
            # compute off the replica's event loop, so it receives and sends other batches
            # meanwhile (the kernels release the GIL)
            self._thread = concurrent.futures.ThreadPoolExecutor(1)

        def check(self) -> str:
            return self.fingerprint

        @serve.batch(max_batch_size=4, batch_wait_timeout_s=0.0)  # batch what waits, no more
        async def _batch(self, requests: list) -> list:
            x = np.concatenate([t for _, t in requests])
            out, seconds = await asyncio.get_running_loop().run_in_executor(
                self._thread, _timed, self.engine.branches, x)
            answers, i = [], 0
            for rid, t in requests:  # each caller learns who computed it and how long it took
                answers.append((self.fingerprint, rid, out[i:i + len(t)], self.name, seconds))
                i += len(t)
            return answers

        async def compute(self, rid: int, tensors: np.ndarray):
            return await self._batch((rid, tensors))

    return BranchReplica


def _timed(fn, x):
    t0 = time.perf_counter()
    out = fn(x)
    return out, time.perf_counter() - t0


def _replica_name() -> str:
    """The replica's rank in its deployment (0 .. replicas-1; a replacement takes the rank of
    the one it replaces), so the gateway's per-replica metrics have one series per replica."""
    from ray import serve

    ctx = serve.get_replica_context()
    rank = getattr(getattr(ctx, "rank", None), "rank", None)
    return str(rank) if rank is not None else ctx.replica_tag


class RayPool:
    """``replicas`` Ray Serve replicas of the model at ``model_path``; joins the cluster at
    ``address`` (or starts a local Ray instance, stopped with the pool). Gateways of the same
    model share one deployment, named by its fingerprint."""

    def __init__(self, model_path: str, fingerprint: str, replicas: int = 1,
                 backend: str | None = None, threads: int = 1, address: str | None = None,
                 timeout_s: float = 2.0, device: str = "cpu"):
        try:
            import ray
            from ray import serve
        except ImportError:
            raise BranchguardError("--pool ray needs Ray Serve: pip install "
                                   "'branchguard[fleet]'") from None
        if replicas < 1:
            raise BranchguardError(f"--replicas must be at least 1, got {replicas}")
        if device not in ("cpu", "cuda"):
            raise BranchguardError(f"--pool ray: --device must be cpu or cuda (each replica "
                                   f"uses the GPU Ray gives it), got {device!r}")
        from branchguard.engine import backends, fastest_cpu_backend

        backend = backend or (backends.gpu_backend() if device == "cuda"
                              else fastest_cpu_backend())
        if not backends.runs_on(backend, device):
            raise BranchguardError(f"--device {device} needs the {backends.gpu_backend()} "
                                   f"backend, not {backend}")
        self.fingerprint, self.replicas, self.timeout_s = fingerprint, replicas, timeout_s
        self.concurrency = 2 * replicas  # per replica: one batch computing, one in transit
        self._own_ray = not ray.is_initialized() and address is None
        if not ray.is_initialized():
            try:
                ray.init(address=address, num_cpus=replicas if address is None else None,
                         include_dashboard=False, log_to_driver=False, configure_logging=False,
                         **({} if address else {"_system_config": RAY_SYSTEM_CONFIG}))
            except (ConnectionError, ValueError, RuntimeError) as exc:
                raise BranchguardError(f"--ray-address {address}: cannot join the Ray cluster "
                                       f"({exc})") from None
        serve.start(proxy_location="Disabled")  # the gateway is the only way in
        self.app = APP_PREFIX + fingerprint[:16]
        self._own_app = False
        running = serve.status().applications.get(self.app)
        try:
            if running is None or running.status != "RUNNING":  # none, or a failed one
                raise LookupError(self.app)
            self.handle = serve.get_app_handle(self.app)
        except Exception:  # noqa: BLE001 - Ray raises several types for "no such app"
            gpus = 1 if device == "cuda" else 0
            have = ray.cluster_resources().get("GPU", 0)
            if gpus and have < replicas:  # else Serve would wait for GPUs forever
                raise BranchguardError(f"--device cuda: {replicas} replica(s) need a GPU each; "
                                       f"the Ray cluster has {have:g}") from None
            replica = _deployment(gpus).options(num_replicas=replicas)
            try:
                self.handle = serve.run(replica.bind(model_path, fingerprint, backend, threads,
                                                     device),
                                        name=self.app, route_prefix=None)
            except RuntimeError as exc:  # a replica refused (another model file) or failed
                raise BranchguardError(f"the Ray Serve pool did not start: its replicas "
                                       f"failed ({exc}); see the replica logs for why, e.g. a "
                                       f"model file whose fingerprint is not "
                                       f"{fingerprint[:16]}...") from None
            self._own_app = True
        try:
            served = self.handle.check.remote().result(timeout_s=60)
        except Exception as exc:  # noqa: BLE001 - a replica that failed to start, and why
            raise BranchguardError(f"the Ray Serve pool did not start: {exc}") from None
        if served != fingerprint:
            raise BranchguardError(f"the Ray Serve app {self.app} serves {served[:16]}..., not "
                                   f"{fingerprint[:16]}...")
        self._ids = itertools.count(1)
        self.observe = None  # observe(replica, seconds) per answered batch: the fog's metrics
        self._fast = None  # the frames' handle, made on the gateway's loop: _data_handle
        log.info("Ray Serve pool %s: %d replica(s)%s", self.app, replicas,
                 "" if self._own_app else " (shared, already running)")

    def _check(self, answer, rid: int) -> np.ndarray:
        fingerprint, got, out, replica, seconds = answer
        if fingerprint != self.fingerprint:
            raise PoolError(f"a replica serves {fingerprint[:16]}..., not this fog's model")
        if got != rid:
            raise PoolError(f"answer to request {got} received for request {rid}")
        if self.observe is not None:
            self.observe(replica, seconds)
        return out

    def compute_blocking(self, x: np.ndarray) -> np.ndarray:
        rid = next(self._ids)
        return self._check(self.handle.compute.remote(rid, x).result(), rid)

    def _data_handle(self):
        """The handle the gateway's frames go through: its router runs on the gateway's own
        event loop (no hop to Serve's router thread and back), and it talks to the replicas
        over Serve's direct gRPC transport (``_by_reference=False``) instead of Ray actor
        calls. Measured here: about 2 ms less per one-frame call at 8 edges (docs/fleet.md)."""
        if self._fast is None:
            from ray.serve.handle import DeploymentHandle

            handle = DeploymentHandle(DEPLOYMENT, self.app)
            handle._init(_run_router_in_separate_loop=False)
            self._fast = handle.options(_by_reference=False)
        return self._fast

    async def warm(self, x: np.ndarray) -> None:
        """One batch through the frames' path before the fog says it listens: its router and
        gRPC channel are made on the first call (a second or more on a loaded machine), which
        would otherwise cost the first edge its first frames. Not counted in the metrics."""
        observe, self.observe = self.observe, None
        try:
            await self.compute(x)
        finally:
            self.observe = observe

    async def compute(self, x: np.ndarray) -> np.ndarray:
        """One batch's branches; raises (the gateway declines the batch) when a replica
        fails or does not answer within ``timeout_s`` (a killed replica or node)."""
        rid = next(self._ids)
        response = self._data_handle().compute.remote(rid, x)
        try:
            answer = await asyncio.wait_for(asyncio.ensure_future(response), self.timeout_s)
        except asyncio.TimeoutError:
            response.cancel()
            raise PoolError(f"no answer from the pool within {self.timeout_s:.1f} s") from None
        return self._check(answer, rid)

    @property
    def shared(self) -> bool:
        """The deployment was already running (another gateway of the same model)."""
        return not self._own_app

    def close(self, timeout: float = 15.0) -> None:
        """A local Ray instance this pool started is shut down, its processes with it. On a
        cluster it joined, the deployment stays for the other gateways that may share it
        (remove it with ``serve shutdown`` or ``serve.delete(name)``). Bounded: a cluster
        that is already gone (Ctrl-C reaches Ray's processes too) cannot hang the exit."""
        import threading

        import ray

        def stop() -> None:
            try:
                if self._own_ray:
                    ray.shutdown()
            except Exception as exc:  # noqa: BLE001 - stopping must not fail the fog's exit
                log.warning("stopping the Ray pool: %s", exc)
        worker = threading.Thread(target=stop, daemon=True)
        worker.start()
        worker.join(timeout)
        if worker.is_alive():
            log.warning("the Ray pool did not stop within %.0f s; leaving it", timeout)

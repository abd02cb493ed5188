/* The native backend's worker pool, included by bg_native.c where OpenMP (and with it
 * pthreads) is on: run_ops, the chunk counters and the ISA macros come from there. */

/* Two kinds of job: at batch < threads every op is shared (run_ops with par > 1); at
 * batch >= threads each thread takes whole samples (run_each, its own buffers). Between two
 * calls OpenMP's
 * threads sleep after GOMP_SPINCOUNT rounds, and a sleeping partner, on this kind of VM,
 * joins the next call late: two threads then cost what one does. ONNX Runtime's pool spins
 * between calls (~45 ms of CPU in a 100 ms pause, measured); spinning by a fixed count,
 * though, takes the core from another process that needs it, and a partner preempted while
 * it holds a chunk holds up the call (4.7x slower beside a CPU burner, GOMP_SPINCOUNT
 * 300,000). So these workers spin while the core is theirs:
 *   - after a call for at most spin_ns (BRANCHGUARD_NATIVE_SPIN_MS, default 50), then sleep
 *     on a condition variable;
 *   - only while the machine has a core to spare (core_free: no more runnable threads than
 *     CPUs, sampled every millisecond of spinning and on waking, and a "taken" confirmed by
 *     two more looks within a millisecond, so that another thread's moment on a core does
 *     not cost calls their second thread: one look left 6 of 30 short calls to the caller
 *     alone in a benchmark on an idle machine): a worker that finds the cores taken goes
 *     cold: it leaves every job to the others and is not woken for one (each wake-up beside
 *     a CPU burner made two threads 1.7-2x slower than one: the caller then shared its core
 *     with the burner), but looks again every millisecond for 20 ms, then every 10 ms
 *     (COLD_POLL_NS) while it is cold, for at most a second (COLD_POLL_FOR_NS; then it
 *     sleeps until a job wakes it), and is hot again once the cores are free (measuring
 *     its own CPU time against the wall clock instead missed a CPU burner: the scheduler
 *     gives each of the two a whole slice in turn, so half the windows look free);
 *   - a worker takes part in a job only by joining it (a CAS on the job's slot) while the job
 *     is open; the caller closes the job when its own share is done and waits only for the
 *     workers that joined, so a sleeping or preempted worker never holds up a call.
 * One caller at a time (busy); a concurrent caller gets an OpenMP team as before. */
#define POOL_MAX 64
#define SLOT_CLOSED (1L << 19)  /* slot: (job number << 20) | closed | workers joined */
#define SLOT_GEN(v) ((v) >> 20)
#define SLOT_JOINED(v) ((int)((v) & (SLOT_CLOSED - 1)))
static struct {
    pthread_mutex_t busy, m;
    pthread_cond_t wake;
    atomic_long slot;
    atomic_int finished, sleepers;  /* joined workers done with the job; hot workers asleep
                                     * (a job wakes these only) */
    /* since the process started: jobs posted; workers that joined one, that left one to the
     * others because the cores were taken, that came when it was already closed */
    atomic_long jobs, joined, cold, late;
    int started;                    /* workers running (ids 1..started), never stopped */
    long gen0;                      /* the job number when the last workers were started */
    long ncpu;                      /* CPUs online */
    long spin_ns;
    struct { const bg_op *ops; int n_ops, batch, threads; uint8_t **buf; int32_t *out32;
             atomic_long *counts;
             /* sample jobs (each = 1): buf holds nbuf buffers per thread */
             int each, out_buf, nbuf; const uint8_t *xin; uint8_t *yout;
             long in_elems, out_elems, n32; atomic_long *next; } job;
} pool = {.busy = PTHREAD_MUTEX_INITIALIZER, .m = PTHREAD_MUTEX_INITIALIZER,
          .wake = PTHREAD_COND_INITIALIZER, .slot = SLOT_CLOSED, .spin_ns = 50000000L};

static long clock_ns(clockid_t id) {
    struct timespec t;
    clock_gettime(id, &t);
    return t.tv_sec * 1000000000L + t.tv_nsec;
}

static inline void cpu_relax(void) {
#if defined(BG_X86)
    _mm_pause();
#elif defined(BG_ARM)
    __asm__ __volatile__("yield");
#endif
}

/* 1 unless more threads are runnable on this machine than it has CPUs (Linux's
 * /proc/stat "procs_running", which counts this thread): then another process needs the core
 * this worker would spin or compute on. Without /proc/stat, 1. ~30 us. */
static int free_core(void) {
    long ncpu = pool.ncpu;
    int fd = open("/proc/stat", O_RDONLY);
    if (fd < 0) return 1;
    char buf[16384];
    const char *key = "procs_running ";
    long running = -1;
    size_t keep = 0;
    for (;;) {  /* in chunks, each after the last 63 bytes of the one before */
        ssize_t n = read(fd, buf + keep, sizeof buf - 1 - keep);
        if (n <= 0) break;
        size_t len = keep + (size_t)n;
        buf[len] = 0;
        const char *p = strstr(buf, key);
        if (p != NULL && strchr(p, '\n') != NULL) {
            running = atol(p + strlen(key));
            break;
        }
        keep = len < 63 ? len : 63;
        memmove(buf, buf + len - keep, keep);
    }
    close(fd);
    return running < 0 || ncpu <= 0 || running <= ncpu;
}

/* free_core(), and where it says the cores are taken, twice more 0.5 ms apart (asleep in
 * between): 0 only if all three looks saw them taken, as a CPU-bound process keeps them */
static int core_free(void) {
    for (int look = 0; look < 3; look++) {
        if (look) nanosleep(&(struct timespec){0, 500000L}, NULL);
        if (free_core()) return 1;
    }
    return 0;
}

typedef struct { int hot; long last; } bg_worker;  /* core_free() when last sampled */

#define COLD_POLL_NS 10000000L       /* a cold worker looks at the cores this often ... */
#define COLD_POLL_FOR_NS 1000000000L  /* ... for at most this long without a job; */
#define COLD_FAST_NS 20000000L        /* for its first 20 ms every millisecond (most colds */
#define COLD_FAST_POLL_NS 1000000L    /* on an idle machine end within a few) */

/* the number of the next job after ``seen``: spinning while the core is free (sampled each
 * millisecond), for at most spin_ns; then asleep: a hot worker until a job wakes it
 * (sampling once more on waking), a cold one looking at the cores every COLD_POLL_NS */
static long pool_wait(bg_worker *me, long seen) {
    long w0 = clock_ns(CLOCK_MONOTONIC);
    for (long i = 1; me->hot; i++) {
        long v = atomic_load(&pool.slot);
        if (SLOT_GEN(v) != seen) return SLOT_GEN(v);
        cpu_relax();
        if (i % 256) continue;
        long w = clock_ns(CLOCK_MONOTONIC);
        if (w - w0 >= pool.spin_ns) break;
        if (w - me->last >= 1000000L) {
            me->hot = core_free();
            me->last = clock_ns(CLOCK_MONOTONIC);
        }
    }
    long cold_since = me->hot ? 0 : clock_ns(CLOCK_MONOTONIC);
    pthread_mutex_lock(&pool.m);
    while (SLOT_GEN(atomic_load(&pool.slot)) == seen) {
        if (me->hot || clock_ns(CLOCK_MONOTONIC) - cold_since >= COLD_POLL_FOR_NS) {
            /* hot, or cold without a job for a while: until a job wakes it */
            atomic_fetch_add(&pool.sleepers, 1);
            pthread_cond_wait(&pool.wake, &pool.m);
            atomic_fetch_sub(&pool.sleepers, 1);
            break;  /* woken: sampled below */
        }
        pthread_mutex_unlock(&pool.m);  /* cold: not woken by a job, looking again soon */
        int fast = clock_ns(CLOCK_MONOTONIC) - cold_since < COLD_FAST_NS;
        struct timespec d = {0, fast ? COLD_FAST_POLL_NS : COLD_POLL_NS};
        nanosleep(&d, NULL);
        me->hot = core_free();
        pthread_mutex_lock(&pool.m);
    }
    pthread_mutex_unlock(&pool.m);
    me->hot = core_free();
    me->last = clock_ns(CLOCK_MONOTONIC);
    return SLOT_GEN(atomic_load(&pool.slot));
}

/* join job ``gen`` if it is still open */
static int pool_join(long gen) {
    long v = atomic_load(&pool.slot);
    while (SLOT_GEN(v) == gen && !(v & SLOT_CLOSED))
        if (atomic_compare_exchange_weak(&pool.slot, &v, v + 1)) return 1;
    return 0;
}

/* thread ``id``'s part of the job (the caller is 0) */
static void pool_share(int id) {
    if (pool.job.each) {  /* the next sample not yet taken, until none is left */
        for (long j; (j = atomic_fetch_add(pool.job.next, 1)) < pool.job.batch;)
            run_each(pool.job.ops, pool.job.n_ops, j, j + 1, pool.job.xin, pool.job.in_elems,
                     pool.job.yout, pool.job.out_elems, pool.job.out_buf,
                     pool.job.buf + (long)id * pool.job.nbuf, pool.job.out32, pool.job.n32);
    } else {
        run_ops(pool.job.ops, pool.job.n_ops, pool.job.batch, pool.job.buf, pool.job.out32,
                pool.job.threads, pool.job.counts, pool.job.counts + pool.job.n_ops);
    }
}

static void *pool_worker(void *arg) {
    int id = (int)(intptr_t)arg;
    bg_worker me = {core_free(), clock_ns(CLOCK_MONOTONIC)};
    long seen = pool.gen0;  /* not the slot: this thread may first run after a job is posted */
    for (;;) {
        seen = pool_wait(&me, seen);
        if (!me.hot) {  /* a busy core: leave the job to others */
            atomic_fetch_add_explicit(&pool.cold, 1, memory_order_relaxed);
            continue;
        }
        if (!pool_join(seen)) {
            atomic_fetch_add_explicit(&pool.late, 1, memory_order_relaxed);
            continue;
        }
        atomic_fetch_add_explicit(&pool.joined, 1, memory_order_relaxed);
        if (id < pool.job.threads) pool_share(id);  /* the job's fields hold until it ends */
        atomic_fetch_add(&pool.finished, 1);
    }
    return NULL;
}

static void pool_after_fork(void) {  /* the child has none of the workers */
    pthread_mutex_init(&pool.busy, NULL);
    pthread_mutex_init(&pool.m, NULL);
    pthread_cond_init(&pool.wake, NULL);
    atomic_store(&pool.sleepers, 0);
    atomic_store(&pool.slot, SLOT_CLOSED);
    pool.started = 0;
}

/* The pool for a call of ``threads`` threads, its workers started: 1, and the pool is this
 * caller's until pool_go; 0: busy (another caller) or no threads, the caller runs it another
 * way */
static int pool_begin(int threads) {
    if (threads - 1 > POOL_MAX || pthread_mutex_trylock(&pool.busy) != 0) return 0;
    if (pool.started == 0) {
        static int registered = 0;
        if (!registered) registered = pthread_atfork(NULL, NULL, pool_after_fork) == 0;
        const char *e = getenv("BRANCHGUARD_NATIVE_SPIN_MS");
        if (e != NULL && *e) pool.spin_ns = (long)(atof(e) * 1e6);
        pool.ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    }
    pool.gen0 = SLOT_GEN(atomic_load(&pool.slot));
    while (pool.started < threads - 1) {
        pthread_t t;
        pthread_attr_t a;
        pthread_attr_init(&a);
        pthread_attr_setdetachstate(&a, PTHREAD_CREATE_DETACHED);
        int r = pthread_create(&t, &a, pool_worker, (void *)(intptr_t)(pool.started + 1));
        pthread_attr_destroy(&a);
        if (r != 0) break;
        pool.started++;
    }
    if (pool.started < threads - 1) {
        pthread_mutex_unlock(&pool.busy);
        return 0;
    }
    pool.job.threads = threads;
    return 1;
}

/* Run the job whose fields pool_begin's caller has set: open it, do the caller's share,
 * close it, wait for the workers that joined, give the pool back. */
static void pool_go(void) {
    atomic_store(&pool.finished, 0);
    atomic_fetch_add_explicit(&pool.jobs, 1, memory_order_relaxed);
    /* open the next job, none joined (after its fields: a worker that joins sees them) */
    atomic_store(&pool.slot, (SLOT_GEN(atomic_load(&pool.slot)) + 1) << 20);
    if (atomic_load(&pool.sleepers) > 0) {
        pthread_mutex_lock(&pool.m);
        pthread_cond_broadcast(&pool.wake);
        pthread_mutex_unlock(&pool.m);
    }
    pool_share(0);
    int joined = SLOT_JOINED(atomic_fetch_or(&pool.slot, SLOT_CLOSED));
    for (int s = 0; atomic_load(&pool.finished) < joined; s++)
        if (s > 200) sched_yield();
    pthread_mutex_unlock(&pool.busy);
}

/* bg_native_run's shared ops on the pool: 1 if it ran there */
static int pool_run(const bg_op *ops, int n_ops, int batch, uint8_t **buf, int32_t *out32,
                    atomic_long *counts, int threads) {
    if (!pool_begin(threads)) return 0;
    pool.job.each = 0;
    pool.job.ops = ops;
    pool.job.n_ops = n_ops;
    pool.job.batch = batch;
    pool.job.buf = buf;
    pool.job.out32 = out32;
    pool.job.counts = counts;
    pool_go();
    return 1;
}

/* bg_native_run_each's samples on the pool: 1 if it ran there */
static int pool_run_each(const bg_op *ops, int n_ops, int batch, const uint8_t *xin,
                         long in_elems, uint8_t *yout, long out_elems, int out_buf,
                         uint8_t **bufs, int nbuf, int32_t *out32, long n32, atomic_long *next,
                         int threads) {
    if (!pool_begin(threads)) return 0;
    pool.job.each = 1;
    pool.job.ops = ops;
    pool.job.n_ops = n_ops;
    pool.job.batch = batch;
    pool.job.buf = bufs;
    pool.job.nbuf = nbuf;
    pool.job.out32 = out32;
    pool.job.xin = xin;
    pool.job.in_elems = in_elems;
    pool.job.yout = yout;
    pool.job.out_elems = out_elems;
    pool.job.out_buf = out_buf;
    pool.job.n32 = n32;
    pool.job.next = next;
    pool_go();
    return 1;
}

/* The pool's counters since the process started (jobs, joined, cold, late: see pool) */
void bg_native_pool_stats(long *out) {
    out[0] = atomic_load(&pool.jobs);
    out[1] = atomic_load(&pool.joined);
    out[2] = atomic_load(&pool.cold);
    out[3] = atomic_load(&pool.late);
}

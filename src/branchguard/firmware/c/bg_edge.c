/* The edge loop in C on POSIX sockets (docs/firmware.md): frames from a file -> trunk ->
 * TRUNK to the fog -> K branches chosen by the platform's random source recomputed while
 * the link is busy -> BRANCHES -> bit-for-bit comparison -> trust state (docs/runtime.md)
 * -> head(fog branches) or the fallback (or hover); a JSON report like `edge run --json`.
 *
 *   bg_edge --fog HOST:PORT --frames FILE [--count N] [--verify K] [--deadline-ms D]
 *           [--recovery-frames R] [--on-alarm fallback|hover|watch] [--json OUT]
 *           [--transport tcp|cpx] [--key-file KEY]
 *
 * --key-file: authenticated mode (docs/protocol.md section 6) with the pre-shared key in
 * KEY, as `fog serve --key-file` reads it; every message after the handshake sealed. */
#define _POSIX_C_SOURCE 200809L
#include <arpa/inet.h>
#include <errno.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "bg_cpx.h"
#include "bg_crypto.h"
#include "bg_model_data.h"
#include "bg_protocol.h"

/* ---- platform hooks: the Crazyflie's STM32 has a hardware TRNG; here getrandom() ---- */
static void bg_random(uint8_t *buf, size_t n) {
    while (n) {
        ssize_t r = getrandom(buf, n, 0);
        if (r < 0) { if (errno == EINTR) continue; perror("getrandom"); exit(1); }
        buf += r;
        n -= (size_t)r;
    }
}

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* a uniform integer in [0, n) by rejection (no modulo bias) */
static int random_below(int n) {
    uint32_t limit = UINT32_MAX - UINT32_MAX % (uint32_t)n, v;
    do { bg_random((uint8_t *)&v, sizeof v); } while (v >= limit);
    return (int)(v % (uint32_t)n);
}

/* ---- trust state machine: runtime/trust.py ---- */
enum { TRUSTED, ALARM, RECOVERING, LINK_LOST };
static const char *STATE[] = {"TRUSTED", "ALARM", "RECOVERING", "LINK_LOST"};
typedef struct { int state, alarm_pending, streak, recovery; } trust;

static int trust_update(trust *t, int link_ok, int match /* -1: nothing checked */) {
    if (!link_ok) t->state = LINK_LOST;
    else if (match == 0) { t->state = ALARM; t->alarm_pending = 1; t->streak = 0; }
    else if (!t->alarm_pending) t->state = TRUSTED;
    else if (match < 0) t->state = RECOVERING;
    else if (++t->streak >= t->recovery) { t->state = TRUSTED; t->alarm_pending = 0; }
    else t->state = RECOVERING;
    return t->state;
}

/* ---- link ---- */
static uint8_t rx[BGP_RX_BYTES(BGP_DEFAULT_MAX_PAYLOAD)], tx[BGP_HEADER + BG_T_BYTES + 64];
static uint8_t fingerprint[32];
static uint8_t psk[BGC_KEY];
static int auth;                             /* --key-file */

static int cpx;                              /* --transport cpx */
static bg_cpx_rx cpx_rx = {BG_CPX_GAP8, {0}, 0};
static uint8_t cpx_tx[BGP_HEADER + BG_T_BYTES + 64 + 4 * (BG_T_BYTES / BG_CPX_MAX_DATA + 2)];

static int send_raw(int fd, const uint8_t *p, size_t n) {
    while (n) {
        ssize_t w = send(fd, p, n, MSG_NOSIGNAL);
        if (w < 0) { if (errno == EINTR) continue; return -1; }
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

/* one protocol message: as is, or as CPX packets from GAP8 to the Wi-Fi host */
static int send_all(int fd, const uint8_t *p, size_t n) {
    if (!cpx) return send_raw(fd, p, n);
    size_t w = bg_cpx_pack(cpx_tx, sizeof cpx_tx, p, n, BG_CPX_WIFI_HOST, BG_CPX_GAP8);
    return w ? send_raw(fd, cpx_tx, w) : -1;
}

/* bytes read from the socket and not yet taken by the decoder (it takes one message at a
 * time), kept for the next call */
static uint8_t pend[8192];
static size_t pend_n, pend_at;

/* the next event, reading from fd until the deadline; BGP_NEED_DATA = timed out */
static int next_event(int fd, bgp_edge *e, bgp_event *ev, double deadline) {
    for (;;) {
        while (pend_at < pend_n) {
            size_t took = bgp_receive(e, pend + pend_at, pend_n - pend_at);
            pend_at += took;
            if (!took) break;                    /* a whole message is buffered */
        }
        int k = bgp_next_event(e, ev);
        if (k != BGP_NEED_DATA || e->finished) return k;
        if (pend_at < pend_n) continue;
        int ms = (int)((deadline - now_s()) * 1000);
        if (ms <= 0) return BGP_NEED_DATA;
        struct pollfd p = {fd, POLLIN, 0};
        if (poll(&p, 1, ms) <= 0) return BGP_NEED_DATA;
        pend_at = 0;
        pend_n = 0;
        if (!cpx) {
            ssize_t r = recv(fd, pend, sizeof pend, 0);
            pend_n = r > 0 ? (size_t)r : 0;
            if (r <= 0) bgp_end_of_stream(e);
            continue;
        }
        static uint8_t raw[4096];
        ssize_t r = recv(fd, raw, sizeof raw, 0);
        if (r <= 0) { bgp_end_of_stream(e); continue; }
        for (size_t at = 0; at < (size_t)r;) {     /* pend has room for 4 packets' data */
            long took = bg_cpx_feed(&cpx_rx, raw + at, (size_t)r - at, pend, sizeof pend,
                                    &pend_n);
            if (took < 0) {
                ev->kind = BGP_VIOLATION;
                ev->code = 6;
                ev->reason = "bad CPX packet";
                return BGP_VIOLATION;
            }
            at += (size_t)took;
            if (at < (size_t)r) {                   /* pend is full: let the decoder drain */
                while (pend_at < pend_n) {
                    size_t t = bgp_receive(e, pend + pend_at, pend_n - pend_at);
                    pend_at += t;
                    if (!t) break;
                }
                if (pend_at < pend_n) break;         /* (not reached: a packet is < pend) */
                pend_at = pend_n = 0;
            }
        }
    }
}

static int connect_fog(const char *host, const char *port, bgp_edge *e, double timeout,
                       char *why, size_t why_n) {
    struct addrinfo hints = {0}, *ai;
    hints.ai_socktype = SOCK_STREAM;
    if (getaddrinfo(host, port, &hints, &ai) != 0) { snprintf(why, why_n, "bad address"); return -1; }
    int fd = socket(ai->ai_family, SOCK_STREAM, 0);
    if (fd < 0 || connect(fd, ai->ai_addr, ai->ai_addrlen) != 0) {
        snprintf(why, why_n, "connect: %s", strerror(errno));
        freeaddrinfo(ai);
        if (fd >= 0) close(fd);
        return -1;
    }
    freeaddrinfo(ai);
    int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    pend_n = pend_at = 0;
    cpx_rx.len = 0;
    uint16_t ts[3], bs[3];
    const int tshape[3] = BG_T_SHAPE, bshape[3] = BG_B_SHAPE;
    for (int i = 0; i < 3; i++) { ts[i] = (uint16_t)tshape[i]; bs[i] = (uint16_t)bshape[i]; }
    bgp_edge_init(e, fingerprint, BG_N_BRANCHES, ts, bs, BGP_DEFAULT_MAX_PAYLOAD, rx, sizeof rx);
    if (auth) bgp_edge_set_key(e, psk);
    uint8_t nonce[16];
    bg_random(nonce, sizeof nonce);
    size_t n = bgp_hello(e, tx, sizeof tx, nonce, "c-edge");
    bgp_event ev;
    if (send_all(fd, tx, n) == 0) {
        int k = next_event(fd, e, &ev, now_s() + timeout);
        if (k == BGP_ACCEPT) return fd;
        if (k == BGP_REFUSE) snprintf(why, why_n, "refused (%u): %.*s", ev.code, ev.reason_len, ev.reason);
        else snprintf(why, why_n, "handshake failed (event %d)", k);
    } else {
        snprintf(why, why_n, "send: %s", strerror(errno));
    }
    close(fd);
    return -1;
}

static int8_t t_buf[BG_T_BYTES], fog_b[BG_N_BRANCHES * BG_B_BYTES], mine[BG_B_BYTES];
static int32_t acc[BG_POSE_N];

/* a whole decimal number in [lo, hi], or exit 2 naming the option */
static long int_arg(const char *opt, const char *v, long lo, long hi) {
    char *end;
    errno = 0;
    long n = strtol(v, &end, 10);
    if (errno || end == v || *end || n < lo || n > hi) {
        fprintf(stderr, "error: %s must be a whole number in %ld..%ld, got '%s'\n", opt, lo, hi, v);
        exit(2);
    }
    return n;
}

/* the pre-shared key file (docs/protocol.md section 6), or exit 2 naming the problem */
static void load_key(const char *path) {
    static uint8_t text[4096];
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "error: %s: cannot read key file (%s)\n", path, strerror(errno));
        exit(2);
    }
    size_t n = fread(text, 1, sizeof text, f);
    fclose(f);
    long digits = bgc_parse_key(text, n, psk);
    bgc_wipe(text, sizeof text);
    if (digits < 0) {
        fprintf(stderr, "error: %s: a key file holds 64 hexadecimal digits (0-9, a-f), found "
                        "other bytes\n", path);
        exit(2);
    }
    if (digits != 2 * BGC_KEY) {
        fprintf(stderr, "error: %s: key file has %ld hexadecimal digits, expected 64 (32 bytes)"
                        "\n", path, digits);
        exit(2);
    }
    auth = 1;
}

static double ms_arg(const char *opt, const char *v) {
    char *end;
    errno = 0;
    double ms = strtod(v, &end);
    if (errno || end == v || *end || !(ms > 0 && ms <= 60000)) {
        fprintf(stderr, "error: %s must be a number of milliseconds in (0, 60000], got '%s'\n",
                opt, v);
        exit(2);
    }
    return ms;
}

int main(int argc, char **argv) {
    const char *fog = "127.0.0.1:5005", *frames_path = NULL, *json_path = NULL;
    long count = -1;
    int verify = 1, recovery = 30, hover = 0, watch = 1;   /* runtime/options.py's defaults */
    double deadline_s = 0.25;
    if (argc % 2 == 0) { fprintf(stderr, "error: option %s has no value\n", argv[argc - 1]); return 2; }
    for (int i = 1; i + 1 < argc; i += 2) {
        const char *k = argv[i], *v = argv[i + 1];
        if (!strcmp(k, "--fog")) fog = v;
        else if (!strcmp(k, "--frames")) frames_path = v;
        else if (!strcmp(k, "--count")) count = int_arg(k, v, 1, 1L << 30);
        else if (!strcmp(k, "--verify")) verify = (int)int_arg(k, v, 0, BG_N_BRANCHES);
        else if (!strcmp(k, "--deadline-ms")) deadline_s = ms_arg(k, v) / 1000;
        else if (!strcmp(k, "--recovery-frames")) recovery = (int)int_arg(k, v, 1, 1 << 20);
        else if (!strcmp(k, "--on-alarm")) {
            if (strcmp(v, "hover") && strcmp(v, "fallback") && strcmp(v, "watch")) {
                fprintf(stderr, "error: --on-alarm must be fallback, hover or watch, got '%s'\n", v);
                return 2;
            }
            hover = !strcmp(v, "hover");
            watch = !strcmp(v, "watch");   /* the fallback's pose, labelled for a drone that
                                              holds position and turns to the subject */
        }
        else if (!strcmp(k, "--json")) json_path = v;
        else if (!strcmp(k, "--key-file")) load_key(v);
        else if (!strcmp(k, "--transport")) {
            if (strcmp(v, "tcp") && strcmp(v, "cpx")) { fprintf(stderr, "error: --transport tcp or cpx\n"); return 2; }
            cpx = !strcmp(v, "cpx");
        }
        else { fprintf(stderr, "error: unknown option %s\n", k); return 2; }
    }
    if (!frames_path) { fprintf(stderr, "error: need --frames FILE\n"); return 2; }
    if (!hover && !BG_HAS_FALLBACK) {
        fprintf(stderr, "error: this model has no fallback network: use --on-alarm hover\n");
        return 2;
    }
    int bad = bg_model_check();
    if (bad) {
        fprintf(stderr, "error: the exported model tables are not runnable (stage %d): export "
                        "them again with this branchguard (branchguard export c)\n", bad - 1);
        return 2;
    }
    char host[256];
    const char *colon = strrchr(fog, ':');
    if (!colon || (size_t)(colon - fog) >= sizeof host) { fprintf(stderr, "error: --fog HOST:PORT\n"); return 2; }
    memcpy(host, fog, (size_t)(colon - fog));
    host[colon - fog] = 0;
    for (int i = 0; i < 32; i++) { unsigned v; sscanf(&BG_FINGERPRINT[2 * i], "%2x", &v); fingerprint[i] = (uint8_t)v; }
    FILE *f = fopen(frames_path, "rb");
    if (!f) { fprintf(stderr, "error: %s: cannot open\n", frames_path); return 2; }
    FILE *out = json_path ? fopen(json_path, "w") : stdout;
    if (!out) { fprintf(stderr, "error: %s: cannot write\n", json_path); return 2; }

    static uint8_t image[BG_IMAGE_H * BG_IMAGE_W];
    bgp_edge e;
    trust tr = {LINK_LOST, 0, 0, recovery};
    int fd = -1, handshakes = 0;
    double backoff = 0.1, next_try = 0, quiet_until = 0;
    long frames = 0, fog_frames = 0, fb_frames = 0, hover_frames = 0, verified_frames = 0,
         mismatches = 0, late = 0, declined = 0, refusals = 0, auth_failures = 0;
    char why[1200] = "";
    fprintf(out, "{\"records\": [");
    while ((count < 0 || frames < count) && fread(image, 1, sizeof image, f) == sizeof image) {
        frames++;
        bg_trunk_run(image, t_buf);
        if (fd < 0 && now_s() >= next_try) {
            fd = connect_fog(host, colon + 1, &e, deadline_s, why, sizeof why);
            if (fd >= 0) handshakes++;
            else {
                if (!strncmp(why, "refused", 7)) refusals++;
                next_try = now_s() + backoff * (0.5 + random_below(1000) / 2000.0);
                backoff = backoff * 2 > 2.0 ? 2.0 : backoff * 2;
            }
        }
        int link = 0, match = -1, idx[BG_N_BRANCHES], k_used = 0;
        if (fd >= 0 && now_s() >= quiet_until) {
            size_t n = bgp_trunk(&e, tx, sizeof tx, t_buf);
            double deadline = now_s() + deadline_s;
            int keep = n && send_all(fd, tx, n) == 0;
            /* K distinct branches, drawn while the link is busy */
            int pool[BG_N_BRANCHES];
            for (int i = 0; i < BG_N_BRANCHES; i++) pool[i] = i;
            for (int i = 0; i < verify; i++) {
                int j = i + random_below(BG_N_BRANCHES - i), tmp = pool[i];
                pool[i] = pool[j];
                pool[j] = tmp;
                idx[k_used++] = pool[i];
            }
            bgp_event ev;
            int kind = keep ? next_event(fd, &e, &ev, deadline) : BGP_NEED_DATA;
            if (kind == BGP_BRANCHES) {
                link = 1;
                memcpy(fog_b, ev.data, sizeof fog_b);
                backoff = 0.1;
                if (k_used) {
                    match = 1;
                    for (int i = 0; i < k_used; i++) {
                        bg_branch_run(idx[i], t_buf, mine);
                        if (memcmp(mine, fog_b + idx[i] * BG_B_BYTES, BG_B_BYTES)) match = 0;
                    }
                    verified_frames++;
                    if (!match) mismatches++;
                }
            } else if (kind == BGP_DECLINE) {
                declined++;
                quiet_until = now_s() + (ev.retry_ms > 2000 ? 2000 : ev.retry_ms) / 1000.0;
            } else {
                if (kind == BGP_NEED_DATA) late++;
                /* a reply that does not open here (VIOLATION 7), or a TRUNK that did not
                   open on the fog (its ERROR 7): the link is lost, not the drone */
                if ((kind == BGP_VIOLATION || kind == BGP_PEER_ERROR) && ev.code == 7)
                    auth_failures++;
                if (kind == BGP_VIOLATION) {
                    size_t n2 = bgp_error(&e, tx, sizeof tx, ev.code, ev.reason);
                    if (n2) send_all(fd, tx, n2);
                }
                close(fd);
                fd = -1;
                next_try = now_s() + backoff * (0.5 + random_below(1000) / 2000.0);
                backoff = backoff * 2 > 2.0 ? 2.0 : backoff * 2;
            }
        }
        int state = trust_update(&tr, link, match);
        const char *source = hover ? "hover" : watch ? "watch" : "fallback";
        const double *scale = NULL;
        if (state == TRUSTED) {
            bg_head_run(fog_b, acc);
            source = "fog";
            scale = bg_head_scale;
            fog_frames++;
        } else if (!hover) {
#if BG_HAS_FALLBACK
            bg_fallback_run(image, acc);
#endif
            scale = bg_fallback_scale;
            fb_frames++;
        } else {
            hover_frames++;
        }
        fprintf(out, "%s\n {\"seq\": %ld, \"state\": \"%s\", \"source\": \"%s\", \"link\": %s, "
                     "\"match\": %s, \"verified\": [", frames > 1 ? "," : "", frames,
                STATE[state], source, link ? "true" : "false",
                match < 0 ? "null" : (match ? "true" : "false"));
        for (int i = 0; i < k_used && link; i++) fprintf(out, "%s%d", i ? ", " : "", idx[i]);
        fprintf(out, "], \"acc\": ");
        if (scale) {
            /* a 5-output model (.bgm version 2): acc[4] > 0 says the subject is in view; where
               it is not there is no pose (docs/integer-spec.md section 9) */
            int subject = BG_POSE_N < 5 || acc[BG_POSE_N - 1] > 0;
            fprintf(out, "[");
            for (int i = 0; i < BG_POSE_N; i++) fprintf(out, "%s%d", i ? ", " : "", (int)acc[i]);
            fprintf(out, "], \"subject\": %s, \"pose\": ", subject ? "true" : "false");
            if (subject) {
                fprintf(out, "[");
                for (int i = 0; i < 4; i++) fprintf(out, "%s%.17g", i ? ", " : "", acc[i] * scale[i]);
                fprintf(out, "]}");
            } else {
                fprintf(out, "null}");
            }
        } else {
            fprintf(out, "null, \"subject\": null, \"pose\": null}");
        }
    }
    if (fd >= 0) {
        size_t n = bgp_close(&e, tx, sizeof tx, 0);
        if (n) send_all(fd, tx, n);
        close(fd);
    }
    if (handshakes) bgp_edge_wipe(&e);
    bgc_wipe(psk, sizeof psk);
    fprintf(out, "],\n \"frames\": %ld, \"fog_frames\": %ld, \"fallback_frames\": %ld, "
                 "\"hover_frames\": %ld, \"verified_frames\": %ld, \"mismatches\": %ld, "
                 "\"late\": %ld, \"declined\": %ld, \"reconnects\": %d, \"refusals\": %ld, "
                 "\"auth\": %s, \"auth_failures\": %ld, \"fingerprint\": \"%s\", "
                 "\"verify\": %d}\n",
            frames, fog_frames, fb_frames, hover_frames, verified_frames, mismatches, late,
            declined, handshakes > 1 ? handshakes - 1 : 0, refusals, auth ? "true" : "false",
            auth_failures, BG_FINGERPRINT, verify);
    if (out != stdout) fclose(out);
    fclose(f);
    if (handshakes == 0) { fprintf(stderr, "error: the fog at %s was never usable: %s\n", fog, why); return 3; }
    return 0;
}

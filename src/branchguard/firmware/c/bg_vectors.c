/* Conformance runner for the C edge codec (docs/protocol.md section 9):
 *   bg_vectors FINGERPRINT_HEX N TC TH TW BC BH BW MAX_PAYLOAD TRUNKS BYTEWISE
 *              [PSK_HEX EDGE_NONCE_HEX] < input
 * prints one outcome per line, as the vectors' "expect" lists them (with PSK and the edge
 * nonce: an authenticated HELLO, as the vectors' edge_hello). And the worked derivation:
 *   bg_vectors derive PSK EDGE_NONCE FOG_NONCE HELLO ACCEPT TRUNK_1_PLAINTEXT
 * prints the HKDF session key, the TRUNK 1 nonce and TRUNK 1 sealed, in hex, one a line. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bg_crypto.h"
#include "bg_protocol.h"

static uint8_t rx[BGP_RX_BYTES(65536)], tx[BGP_HEADER + 65536 + BGP_TAG], input[1 << 16];

/* hex -> bytes; the byte count, or -1 */
static long unhex(const char *s, uint8_t *out, size_t cap) {
    size_t n = strlen(s);
    if (n % 2 || n / 2 > cap) return -1;
    for (size_t i = 0; i < n / 2; i++) {
        unsigned v;
        if (sscanf(s + 2 * i, "%2x", &v) != 1) return -1;
        out[i] = (uint8_t)v;
    }
    return (long)(n / 2);
}

static void puthex(const uint8_t *p, size_t n) {
    for (size_t i = 0; i < n; i++) printf("%02x", p[i]);
    putchar('\n');
}

static uint32_t le16(const uint8_t *p) { return (uint32_t)p[0] | (uint32_t)p[1] << 8; }

/* through the codec: HELLO rebuilt from the given payload (and checked equal to it), the
 * ACCEPT received, TRUNK 1 encoded */
static int derive(char **argv) {
    static uint8_t psk[32], en[16], fn[16], hello[128], accept[64], pt[4096];
    long hl, al, tl;
    if (unhex(argv[2], psk, 32) != 32 || unhex(argv[3], en, 16) != 16 ||
        unhex(argv[4], fn, 16) != 16 || (hl = unhex(argv[5], hello, sizeof hello)) < 64 ||
        (al = unhex(argv[6], accept, sizeof accept)) != 50 ||
        (tl = unhex(argv[7], pt, sizeof pt)) < 0)
        return 2;
    uint16_t ts[3], bs[3];
    for (int i = 0; i < 3; i++) ts[i] = (uint16_t)le16(hello + 34 + 2 * i);
    for (int i = 0; i < 3; i++) bs[i] = (uint16_t)le16(hello + 40 + 2 * i);
    char name[65] = {0};
    memcpy(name, hello + 64, (size_t)hl - 64 < 64 ? (size_t)hl - 64 : 64);
    bgp_edge e;
    bgp_edge_init(&e, hello, (uint16_t)le16(hello + 32), ts, bs, 4096, rx, sizeof rx);
    bgp_edge_set_key(&e, psk);
    size_t n = bgp_hello(&e, tx, sizeof tx, en, name);
    if (n != BGP_HEADER + (size_t)hl || memcmp(tx + BGP_HEADER, hello, (size_t)hl)) return 3;
    uint8_t msg[BGP_HEADER + 50] = {'B', 'G', 1, 2, 0, 0, 0, 0, 0, 0, 0, 0, 50, 0, 0, 0};
    memcpy(msg + BGP_HEADER, accept, 50);
    bgp_event ev;
    for (size_t at = 0; at < sizeof msg;) {      /* the header first, then the payload */
        at += bgp_receive(&e, msg + at, sizeof msg - at);
        if (at < sizeof msg && bgp_next_event(&e, &ev) != BGP_NEED_DATA) return 4;
    }
    if (bgp_next_event(&e, &ev) != BGP_ACCEPT || (uint32_t)tl != bgp_trunk_bytes(&e)) return 4;
    puthex(e.key, 32);
    uint8_t nonce[12];
    bgc_nonce(nonce, BGC_EDGE_TO_FOG, e.next_seq);
    puthex(nonce, 12);
    n = bgp_trunk(&e, tx, sizeof tx, (const int8_t *)pt);
    if (!n) return 5;
    puthex(tx, n);
    (void)fn;              /* the fog nonce travels in the ACCEPT payload */
    bgp_edge_wipe(&e);
    return 0;
}

int main(int argc, char **argv) {
    if (argc == 8 && !strcmp(argv[1], "derive")) return derive(argv);
    if (argc != 12 && argc != 14) return 2;
    uint8_t fp[32];
    if (unhex(argv[1], fp, 32) != 32) return 2;
    uint16_t ts[3], bs[3];
    for (int i = 0; i < 3; i++) ts[i] = (uint16_t)atoi(argv[3 + i]);
    for (int i = 0; i < 3; i++) bs[i] = (uint16_t)atoi(argv[6 + i]);
    int trunks = atoi(argv[10]), bytewise = atoi(argv[11]);
    bgp_edge e;
    bgp_edge_init(&e, fp, (uint16_t)atoi(argv[2]), ts, bs, (uint32_t)atol(argv[9]), rx,
                  sizeof rx);
    uint8_t nonce[16] = {0};
    if (argc == 14) {
        uint8_t psk[32];
        if (unhex(argv[12], psk, 32) != 32 || unhex(argv[13], nonce, 16) != 16) return 2;
        bgp_edge_set_key(&e, psk);
    }
    if (!bgp_hello(&e, tx, sizeof tx, nonce, "drone-1")) return 3;
    size_t n = fread(input, 1, sizeof input, stdin), at = 0;
    static int8_t zeros[65536];
    for (;;) {
        bgp_event ev;
        int k = bgp_next_event(&e, &ev);
        if (k == BGP_NEED_DATA) {
            if (e.finished) break;
            if (at == n) { bgp_end_of_stream(&e); continue; }
            size_t step = bytewise ? 1 : n - at;
            at += bgp_receive(&e, input + at, step);
            continue;
        }
        switch (k) {
        case BGP_ACCEPT:
            puts("accept");
            for (int i = 0; i < trunks; i++)
                if (!bgp_trunk(&e, tx, sizeof tx, zeros)) return 4;
            break;
        case BGP_REFUSE: printf("refuse %u\n", ev.code); break;
        case BGP_BRANCHES: printf("branches %u\n", ev.seq); break;
        case BGP_DECLINE: printf("decline %u %u %u\n", ev.seq, ev.code, ev.retry_ms); break;
        case BGP_CLOSE: printf("close %u\n", ev.code); break;
        case BGP_PEER_ERROR: printf("peer-error %u\n", ev.code); break;
        case BGP_END: puts("closed"); break;
        case BGP_VIOLATION: printf("error %u\n", ev.code); break;
        default: return 5;
        }
    }
    bgp_edge_wipe(&e);
    return 0;
}

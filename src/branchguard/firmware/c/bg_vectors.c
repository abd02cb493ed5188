/* Conformance runner for the C edge codec (docs/protocol.md section 9), plain vectors:
 *   bg_vectors FINGERPRINT_HEX N TC TH TW BC BH BW MAX_PAYLOAD TRUNKS BYTEWISE < input
 * prints one outcome per line, as the vectors' "expect" lists them. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bg_protocol.h"

static uint8_t rx[BGP_HEADER + 65536], tx[BGP_HEADER + 65536], input[1 << 16];

int main(int argc, char **argv) {
    if (argc != 12) return 2;
    uint8_t fp[32];
    for (int i = 0; i < 32; i++) {
        unsigned v;
        if (sscanf(argv[1] + 2 * i, "%2x", &v) != 1) return 2;
        fp[i] = (uint8_t)v;
    }
    uint16_t ts[3], bs[3];
    for (int i = 0; i < 3; i++) ts[i] = (uint16_t)atoi(argv[3 + i]);
    for (int i = 0; i < 3; i++) bs[i] = (uint16_t)atoi(argv[6 + i]);
    int trunks = atoi(argv[10]), bytewise = atoi(argv[11]);
    bgp_edge e;
    bgp_edge_init(&e, fp, (uint16_t)atoi(argv[2]), ts, bs, (uint32_t)atol(argv[9]), rx,
                  sizeof rx);
    uint8_t nonce[16] = {0};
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
    return 0;
}

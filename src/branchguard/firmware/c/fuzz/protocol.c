/* libFuzzer target (benchmarks/fuzz.py, c-protocol): the C edge's codec (bg_protocol.c) on
 * whatever a fog sends after the edge's HELLO, with the configuration of the conformance
 * vectors' edge_hello (docs/conformance/protocol-v1.json), so their inputs seed it. After
 * ACCEPT it sends three TRUNKs, so replies are in flight. Fed in pieces of the sizes the
 * decoder takes; every event drained; a decoder that stops making progress is a finding.
 * Built with -DBG_FUZZ_AUTH (c-protocol-auth): the same in authenticated mode, with the
 * vectors' psk and edge nonce, so their authenticated inputs open and reach every check. */
#include <stdlib.h>
#include <string.h>

#include "bg_protocol.h"

static uint8_t rx[BGP_RX_BYTES(4096)];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    uint8_t fp[32], tx[256], nonce[16];
    int8_t t[24] = {0};
    for (int i = 0; i < 32; i++) fp[i] = (uint8_t)i;
    const uint16_t ts[3] = {4, 2, 3}, bs[3] = {2, 1, 2};
    bgp_edge e;
    bgp_edge_init(&e, fp, 3, ts, bs, 4096, rx, sizeof rx);
    for (int i = 0; i < 16; i++) nonce[i] = (uint8_t)(0xA0 + i);
#ifdef BG_FUZZ_AUTH
    uint8_t psk[32];
    for (int i = 0; i < 32; i++) psk[i] = (uint8_t)(0x40 + i);
    bgp_edge_set_key(&e, psk);
#endif
    if (!bgp_hello(&e, tx, sizeof tx, nonce, "drone-1")) abort();
    size_t at = 0;
    for (long guard = 0;; guard++) {
        if (guard > 4 * (long)size + 64) abort();  /* no progress: a hang */
        bgp_event ev;
        int k = bgp_next_event(&e, &ev);
        if (k == BGP_NEED_DATA) {
            if (e.finished) break;
            if (at == size) {
                bgp_end_of_stream(&e);
                continue;
            }
            at += bgp_receive(&e, data + at, size - at);
            continue;
        }
        if (k == BGP_ACCEPT)
            for (int i = 0; i < 3; i++) bgp_trunk(&e, tx, sizeof tx, t);
        if (k == BGP_BRANCHES) {  /* touch every byte the event says it holds */
            volatile uint8_t sum = 0;
            for (uint32_t i = 0; i < ev.len; i++) sum ^= ev.data[i];
        }
        if ((k == BGP_REFUSE || k == BGP_PEER_ERROR) && ev.reason_len)
            if (memchr(ev.reason, 0, ev.reason_len) == (void *)-1) abort();
        if (k == BGP_VIOLATION || k == BGP_END) break;
    }
    return 0;
}

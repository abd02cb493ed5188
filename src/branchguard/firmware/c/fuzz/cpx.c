/* libFuzzer target (benchmarks/fuzz.py, c-cpx): CPX reassembly (bg_cpx.c). Byte 0 picks the
 * receiver's address; the rest is fed 97 bytes at a time into a 4 KiB output that is emptied
 * when full. A feed that takes nothing while it has room is a finding (a hang). */
#include <stdlib.h>

#include "bg_cpx.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    if (!size) return 0;
    bg_cpx_rx rx = {.me = data[0] & 7, .len = 0};
    static uint8_t out[4096];
    size_t out_n = 0, at = 1;
    while (at < size) {
        size_t step = size - at < 97 ? size - at : 97;
        long took = bg_cpx_feed(&rx, data + at, step, out, sizeof out, &out_n);
        if (took < 0) break;                     /* a bad packet: the link is closed */
        if (out_n > sizeof out) abort();
        if (took == 0) {
            if (out_n < sizeof out) abort();     /* room, yet nothing taken */
            out_n = 0;
        }
        at += (size_t)took;
        if (out_n == sizeof out) out_n = 0;
    }
    return 0;
}

#include "bg_cpx.h"

#include <string.h>

size_t bg_cpx_pack(uint8_t *out, size_t cap, const uint8_t *msg, size_t n, int dst, int src) {
    size_t w = 0, at = 0;
    do {
        size_t chunk = n - at > BG_CPX_MAX_DATA ? BG_CPX_MAX_DATA : n - at;
        if (w + 4 + chunk > cap) return 0;
        int last = at + chunk == n;
        out[w] = (uint8_t)(2 + chunk);
        out[w + 1] = (uint8_t)((2 + chunk) >> 8);
        out[w + 2] = (uint8_t)((dst & 7) | (src & 7) << 3 | (last ? 0x40 : 0));
        out[w + 3] = BG_CPX_APP;                       /* version 0 */
        memcpy(out + w + 4, msg + at, chunk);
        w += 4 + chunk;
        at += chunk;
    } while (at < n);
    return w;
}

long bg_cpx_feed(bg_cpx_rx *rx, const uint8_t *in, size_t n, uint8_t *out, size_t cap,
                 size_t *out_n) {
    size_t taken = 0;
    while (taken < n) {
        size_t want = 2;
        if (rx->len >= 2) {
            size_t plen = (size_t)rx->buf[0] | (size_t)rx->buf[1] << 8;
            if (plen < 2 || plen > BG_CPX_MTU) return -1;
            want = 2 + plen;
        }
        size_t k = want - rx->len;
        if (k > n - taken) k = n - taken;
        memcpy(rx->buf + rx->len, in + taken, k);
        rx->len += k;
        taken += k;
        if (rx->len == want && want > 2) {               /* a whole packet */
            uint8_t b0 = rx->buf[2], b1 = rx->buf[3];
            if ((b0 & 0x80) || (b0 & 7) != rx->me || (b1 & 0x3F) != BG_CPX_APP || (b1 >> 6))
                return -1;
            size_t d = want - 4;
            if (*out_n + d > cap) { rx->len -= k; return (long)(taken - k); } /* later */
            memcpy(out + *out_n, rx->buf + 4, d);
            *out_n += d;
            rx->len = 0;
        }
    }
    return (long)taken;
}

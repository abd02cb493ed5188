/* CPX transport (docs/protocol.md section 11), sans-IO: a protocol message as CPX packets
 * (u16 LE length, 2-byte header, at most 1,020 data bytes), and the protocol byte stream out
 * of the packets received. */
#ifndef BG_CPX_H
#define BG_CPX_H

#include <stddef.h>
#include <stdint.h>

#define BG_CPX_MTU 1022
#define BG_CPX_MAX_DATA (BG_CPX_MTU - 2)
enum { BG_CPX_STM32 = 1, BG_CPX_ESP32 = 2, BG_CPX_WIFI_HOST = 3, BG_CPX_GAP8 = 4 };
#define BG_CPX_APP 5

/* bytes written to out (0: cap too small) */
size_t bg_cpx_pack(uint8_t *out, size_t cap, const uint8_t *msg, size_t n, int dst, int src);

typedef struct {
    int me;
    uint8_t buf[2 + BG_CPX_MTU];
    size_t len;
} bg_cpx_rx;

/* Feed n bytes; the data of complete packets is appended to out (up to cap, *out_n grows);
 * returns bytes taken from in, or -1 on a bad packet (length, destination, function,
 * version, bit 7). */
long bg_cpx_feed(bg_cpx_rx *rx, const uint8_t *in, size_t n, uint8_t *out, size_t cap,
                 size_t *out_n);

#endif

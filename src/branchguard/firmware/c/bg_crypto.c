#include "bg_crypto.h"

#include <string.h>

#include "Hacl_AEAD_Chacha20Poly1305.h"
#include "Hacl_HKDF.h"
#include "Hacl_Hash_SHA2.h"
#include "lib_memzero0.h"

#define BGP_HEADER 16

static const uint8_t LABEL[14] = {'b', 'r', 'a', 'n', 'c', 'h', 'g', 'u', 'a', 'r', 'd', ' ',
                                  'v', '1'};

void bgc_session_key(uint8_t key[BGC_KEY], const uint8_t psk[BGC_KEY],
                     const uint8_t edge_nonce[16], const uint8_t fog_nonce[16],
                     const uint8_t *hello, size_t hello_len,
                     const uint8_t *accept, size_t accept_len) {
    uint8_t both[128 + 64], salt[32], info[14 + 32], prk[32], ikm[BGC_KEY];
    /* handshake payloads: HELLO <= 128 bytes (64 + a 64-byte name), ACCEPT 50 */
    if (hello_len > 128 || accept_len > 64) { memset(key, 0, BGC_KEY); return; }
    memcpy(both, hello, hello_len);
    memcpy(both + hello_len, accept, accept_len);
    memcpy(info, LABEL, sizeof LABEL);
    Hacl_Hash_SHA2_hash_256(info + sizeof LABEL, both, (uint32_t)(hello_len + accept_len));
    memcpy(salt, edge_nonce, 16);
    memcpy(salt + 16, fog_nonce, 16);
    memcpy(ikm, psk, BGC_KEY);
    Hacl_HKDF_extract_sha2_256(prk, salt, sizeof salt, ikm, BGC_KEY);
    Hacl_HKDF_expand_sha2_256(key, prk, sizeof prk, info, sizeof info, BGC_KEY);
    bgc_wipe(prk, sizeof prk);
    bgc_wipe(ikm, sizeof ikm);
}

void bgc_nonce(uint8_t nonce[12], int direction, uint32_t seq) {
    memset(nonce, 0, 12);
    nonce[0] = (uint8_t)direction;
    for (int i = 0; i < 4; i++) nonce[4 + i] = (uint8_t)(seq >> (8 * i));
}

void bgc_seal(const uint8_t key[BGC_KEY], int direction, uint32_t seq, uint8_t *msg, size_t n) {
    uint8_t nonce[12], k[BGC_KEY], aad[BGP_HEADER];
    bgc_nonce(nonce, direction, seq);
    memcpy(k, key, BGC_KEY);
    memcpy(aad, msg, BGP_HEADER);
    uint8_t *p = msg + BGP_HEADER;
    Hacl_AEAD_Chacha20Poly1305_encrypt(p, p + n, p, (uint32_t)n, aad, BGP_HEADER, k, nonce);
    bgc_wipe(k, sizeof k);
}

int bgc_open(const uint8_t key[BGC_KEY], int direction, uint32_t seq, uint8_t *msg, size_t n) {
    if (n < BGC_TAG) return 0;
    uint8_t nonce[12], k[BGC_KEY], aad[BGP_HEADER];
    bgc_nonce(nonce, direction, seq);
    memcpy(k, key, BGC_KEY);
    memcpy(aad, msg, BGP_HEADER);
    uint8_t *p = msg + BGP_HEADER;
    uint32_t len = (uint32_t)(n - BGC_TAG);
    int ok = Hacl_AEAD_Chacha20Poly1305_decrypt(p, p, len, aad, BGP_HEADER, k, nonce,
                                                p + len) == 0;
    bgc_wipe(k, sizeof k);
    return ok;
}

static int hex(uint8_t c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

long bgc_parse_key(const uint8_t *text, size_t n, uint8_t key[BGC_KEY]) {
    long digits = 0;
    uint8_t out[BGC_KEY] = {0};
    for (size_t i = 0; i < n; i++) {
        uint8_t c = text[i];
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') continue;
        int v = hex(c);
        if (v < 0) { digits = -1; break; }
        if (digits < 2 * BGC_KEY) out[digits / 2] = (uint8_t)(out[digits / 2] << 4 | v);
        digits++;
    }
    if (digits == 2 * BGC_KEY) memcpy(key, out, BGC_KEY);
    bgc_wipe(out, sizeof out);
    return digits;
}

void bgc_wipe(void *p, size_t n) { Lib_Memzero0_memzero0(p, n); }

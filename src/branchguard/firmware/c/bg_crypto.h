/* docs/protocol.md section 6 in C: the session key (HKDF-SHA256), sealing and opening
 * (ChaCha20-Poly1305, RFC 8439) and the key file, on HACL* (hacl/README.md: formally
 * verified portable C, the same code on a host and on GAP8). No malloc. */
#ifndef BG_CRYPTO_H
#define BG_CRYPTO_H

#include <stddef.h>
#include <stdint.h>

#define BGC_KEY 32
#define BGC_TAG 16
enum { BGC_EDGE_TO_FOG = 0, BGC_FOG_TO_EDGE = 1 };

/* HKDF-SHA256(ikm = psk, salt = edge_nonce || fog_nonce,
 *             info = "branchguard v1" || SHA-256(hello || accept), 32 bytes) */
void bgc_session_key(uint8_t key[BGC_KEY], const uint8_t psk[BGC_KEY],
                     const uint8_t edge_nonce[16], const uint8_t fog_nonce[16],
                     const uint8_t *hello, size_t hello_len,
                     const uint8_t *accept, size_t accept_len);
/* nonce = direction || 0 0 0 || seq (u64 LE) */
void bgc_nonce(uint8_t nonce[12], int direction, uint32_t seq);
/* msg: a 16-byte header (flags bit 0 set, length = n + 16) then n plaintext bytes and room
 * for the tag; seals the plaintext in place with the header as associated data */
void bgc_seal(const uint8_t key[BGC_KEY], int direction, uint32_t seq, uint8_t *msg, size_t n);
/* msg: header then n bytes (ciphertext || tag); opens in place: 1 and the plaintext in
 * msg[16 .. 16 + n - 16), or 0 (n < 16 or the tag does not verify; msg unchanged) */
int bgc_open(const uint8_t key[BGC_KEY], int direction, uint32_t seq, uint8_t *msg, size_t n);
/* a key file's bytes: 64 hex digits, ASCII whitespace anywhere ignored. Returns the number
 * of hex digits (64: the key is written), or -1 when a byte is neither */
long bgc_parse_key(const uint8_t *text, size_t n, uint8_t key[BGC_KEY]);
void bgc_wipe(void *p, size_t n);

#endif

/* docs/protocol.md, the edge's side, sans-IO in C99: encoders for HELLO, TRUNK, CLOSE and
 * ERROR; a decoder that takes bytes and returns events, with every check of section 1 in
 * its order. Plain or authenticated (section 6, bg_crypto.h: call bgp_edge_set_key before
 * bgp_hello). No malloc: the caller gives the receive buffer. */
#ifndef BG_PROTOCOL_H
#define BG_PROTOCOL_H

#include <stddef.h>
#include <stdint.h>

#define BGP_HEADER 16
#define BGP_DEFAULT_MAX_PAYLOAD 1048576u
#define BGP_TAG 16                   /* a sealed message's length counts the tag */
/* the receive buffer's size for a payload limit: header, payload, tag */
#define BGP_RX_BYTES(max_payload) (BGP_HEADER + (size_t)(max_payload) + BGP_TAG)

enum { BGP_HELLO = 1, BGP_ACCEPT_T = 2, BGP_REFUSE_T = 3, BGP_TRUNK = 4, BGP_BRANCHES_T = 5,
       BGP_ERROR_T = 6, BGP_CLOSE_T = 7, BGP_DECLINE_T = 8 };
enum { BGP_START, BGP_AWAIT_ACCEPT, BGP_READY, BGP_CLOSED };
/* events of bgp_next_event() */
enum { BGP_NEED_DATA = 0, BGP_ACCEPT, BGP_REFUSE, BGP_BRANCHES, BGP_DECLINE, BGP_CLOSE,
       BGP_PEER_ERROR, BGP_VIOLATION, BGP_END };

typedef struct {
    uint8_t fingerprint[32];
    uint16_t n, trunk_shape[3], branch_shape[3];
    uint32_t max_payload;
    int state, finished, eof;
    uint32_t next_seq;          /* the seq of the next TRUNK */
    uint32_t unanswered;        /* TRUNKs sent and not yet answered */
    uint8_t *buf;               /* receive buffer, BGP_RX_BYTES(max_payload) bytes */
    size_t cap, len, consumed;  /* consumed: bytes of the last event's message */
    int auth;                   /* HELLO asks for authenticated mode (bgp_edge_set_key) */
    int sealed;                 /* the authenticated session exists (after ACCEPT) */
    uint8_t psk[32], key[32];   /* the pre-shared key; the session key */
    uint8_t hello[128];         /* the HELLO payload as sent (the key schedule hashes it) */
    size_t hello_len;
} bgp_edge;

typedef struct {
    int kind;
    uint32_t seq;
    uint16_t code, retry_ms;    /* REFUSE, ERROR, VIOLATION, CLOSE; DECLINE */
    uint32_t fog_us;            /* BRANCHES */
    const uint8_t *data;        /* BRANCHES: N tensors; valid until the next call */
    uint32_t len;
    const char *reason;         /* REFUSE, ERROR (not terminated), VIOLATION (terminated) */
    uint16_t reason_len;
} bgp_event;

void bgp_edge_init(bgp_edge *e, const uint8_t fingerprint[32], uint16_t n,
                   const uint16_t trunk_shape[3], const uint16_t branch_shape[3],
                   uint32_t max_payload, uint8_t *buf, size_t cap);
/* authenticated mode: the pre-shared key (section 6); before bgp_hello */
void bgp_edge_set_key(bgp_edge *e, const uint8_t psk[32]);
/* forget both keys (after the session, or before freeing the struct) */
void bgp_edge_wipe(bgp_edge *e);
uint32_t bgp_trunk_bytes(const bgp_edge *e);
uint32_t bgp_branches_bytes(const bgp_edge *e);   /* 4 + N*C*H*W */
/* encoders: bytes written to out (0: not allowed in this state, or cap too small); in an
 * authenticated session sealed (16 bytes more), except ERROR 7 */
size_t bgp_hello(bgp_edge *e, uint8_t *out, size_t cap, const uint8_t nonce[16],
                 const char *name);
size_t bgp_trunk(bgp_edge *e, uint8_t *out, size_t cap, const int8_t *t);
size_t bgp_close(bgp_edge *e, uint8_t *out, size_t cap, uint16_t code);
size_t bgp_error(bgp_edge *e, uint8_t *out, size_t cap, uint16_t code, const char *reason);
/* decoder: feed bytes (returns how many were taken: call bgp_next_event until NEED_DATA,
 * then feed the rest), say the stream ended, take events */
size_t bgp_receive(bgp_edge *e, const uint8_t *data, size_t n);
void bgp_end_of_stream(bgp_edge *e);
int bgp_next_event(bgp_edge *e, bgp_event *ev);

#endif

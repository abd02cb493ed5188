#include "bg_protocol.h"

#include <string.h>

#include "bg_crypto.h"

static void put16(uint8_t *p, uint32_t v) { p[0] = (uint8_t)v; p[1] = (uint8_t)(v >> 8); }
static void put32(uint8_t *p, uint32_t v) { put16(p, v); put16(p + 2, v >> 16); }
static uint32_t get16(const uint8_t *p) { return (uint32_t)p[0] | (uint32_t)p[1] << 8; }
static uint32_t get32(const uint8_t *p) { return get16(p) | get16(p + 2) << 16; }

static size_t header(uint8_t *out, int type, uint32_t seq, uint32_t len) {
    out[0] = 'B'; out[1] = 'G'; out[2] = 1; out[3] = (uint8_t)type;
    out[4] = out[5] = out[6] = out[7] = 0;
    put32(out + 8, seq);
    put32(out + 12, len);
    return BGP_HEADER;
}

void bgp_edge_init(bgp_edge *e, const uint8_t fingerprint[32], uint16_t n,
                   const uint16_t trunk_shape[3], const uint16_t branch_shape[3],
                   uint32_t max_payload, uint8_t *buf, size_t cap) {
    memset(e, 0, sizeof *e);
    memcpy(e->fingerprint, fingerprint, 32);
    e->n = n;
    memcpy(e->trunk_shape, trunk_shape, sizeof e->trunk_shape);
    memcpy(e->branch_shape, branch_shape, sizeof e->branch_shape);
    e->max_payload = max_payload;
    e->buf = buf;
    e->cap = cap;
    e->next_seq = 1;
    e->state = BGP_START;
}

void bgp_edge_set_key(bgp_edge *e, const uint8_t psk[32]) {
    memcpy(e->psk, psk, 32);
    e->auth = 1;
}

void bgp_edge_wipe(bgp_edge *e) {
    bgc_wipe(e->psk, sizeof e->psk);
    bgc_wipe(e->key, sizeof e->key);
}

/* a message whose header and plaintext are in out: sealed in place when the session is
 * authenticated (flags bit 0, length + 16, the tag after the ciphertext); its size */
static size_t finish(bgp_edge *e, uint8_t *out, uint32_t n, int seal) {
    if (!seal || !e->sealed) return BGP_HEADER + n;
    out[4] = 1;
    put32(out + 12, n + BGP_TAG);
    bgc_seal(e->key, BGC_EDGE_TO_FOG, get32(out + 8), out, n);
    return BGP_HEADER + n + BGP_TAG;
}

/* room for a message of n plaintext bytes */
static int fits(const bgp_edge *e, size_t cap, size_t n) {
    return cap >= BGP_HEADER + n + (e->sealed ? BGP_TAG : 0);
}

uint32_t bgp_trunk_bytes(const bgp_edge *e) {
    return (uint32_t)e->trunk_shape[0] * e->trunk_shape[1] * e->trunk_shape[2];
}

uint32_t bgp_branches_bytes(const bgp_edge *e) {
    return 4 + (uint32_t)e->n * e->branch_shape[0] * e->branch_shape[1] * e->branch_shape[2];
}

size_t bgp_hello(bgp_edge *e, uint8_t *out, size_t cap, const uint8_t nonce[16],
                 const char *name) {
    size_t nl = strlen(name);
    if (e->state != BGP_START || nl > 64 || cap < BGP_HEADER + 64 + nl) return 0;
    uint8_t *p = out + header(out, BGP_HELLO, 0, (uint32_t)(64 + nl));
    memcpy(p, e->fingerprint, 32);
    put16(p + 32, e->n);
    for (int i = 0; i < 3; i++) put16(p + 34 + 2 * i, e->trunk_shape[i]);
    for (int i = 0; i < 3; i++) put16(p + 40 + 2 * i, e->branch_shape[i]);
    p[46] = (uint8_t)(e->auth != 0);                     /* 0 plain, 1 authenticated */
    memcpy(p + 47, nonce, 16);
    p[63] = (uint8_t)nl;
    memcpy(p + 64, name, nl);
    memcpy(e->hello, p, 64 + nl);
    e->hello_len = 64 + nl;
    e->state = BGP_AWAIT_ACCEPT;
    return BGP_HEADER + 64 + nl;
}

size_t bgp_trunk(bgp_edge *e, uint8_t *out, size_t cap, const int8_t *t) {
    uint32_t n = bgp_trunk_bytes(e);
    if (e->state != BGP_READY || !fits(e, cap, n)) return 0;
    header(out, BGP_TRUNK, e->next_seq++, n);
    memcpy(out + BGP_HEADER, t, n);
    e->unanswered++;
    return finish(e, out, n, 1);
}

size_t bgp_close(bgp_edge *e, uint8_t *out, size_t cap, uint16_t code) {
    if (e->state != BGP_READY || !fits(e, cap, 2)) return 0;
    header(out, BGP_CLOSE_T, e->next_seq, 2);
    put16(out + BGP_HEADER, code);
    e->state = BGP_CLOSED;
    return finish(e, out, 2, 1);
}

size_t bgp_error(bgp_edge *e, uint8_t *out, size_t cap, uint16_t code, const char *reason) {
    size_t rl = strlen(reason);
    if (rl > 1024) rl = 1024;                 /* callers pass ASCII reasons */
    if (e->state == BGP_CLOSED || !fits(e, cap, 4 + rl)) return 0;
    header(out, BGP_ERROR_T, e->next_seq, (uint32_t)(4 + rl));
    put16(out + BGP_HEADER, code);
    put16(out + BGP_HEADER + 2, (uint32_t)rl);
    memcpy(out + BGP_HEADER + 4, reason, rl);
    e->state = BGP_CLOSED;
    /* ERROR 7 goes unsealed: its sender could not authenticate the peer (section 6) */
    return finish(e, out, (uint32_t)(4 + rl), code != 7);
}

/* drop the message the previous event came from */
static void consume(bgp_edge *e) {
    if (e->consumed) {
        memmove(e->buf, e->buf + e->consumed, e->len - e->consumed);
        e->len -= e->consumed;
        e->consumed = 0;
    }
}

size_t bgp_receive(bgp_edge *e, const uint8_t *data, size_t n) {
    consume(e);
    if (e->state == BGP_CLOSED) {             /* section 7: read nothing more, keep nothing */
        e->len = 0;
        return n;
    }
    size_t room = e->cap - e->len;
    if (e->len >= BGP_HEADER) {               /* never buffer past the current message */
        size_t want = BGP_HEADER + get32(e->buf + 12);
        room = want > e->len ? want - e->len : 0;
        if (room > e->cap - e->len) room = e->cap - e->len;
    } else if (room > BGP_HEADER - e->len) {
        room = BGP_HEADER - e->len;           /* the header first, checked before payload */
    }
    if (n > room) n = room;
    memcpy(e->buf + e->len, data, n);
    e->len += n;
    return n;
}

void bgp_end_of_stream(bgp_edge *e) { e->eof = 1; }

static int violation(bgp_edge *e, bgp_event *ev, uint16_t code, const char *why) {
    ev->kind = BGP_VIOLATION;
    ev->code = code;
    ev->reason = why;
    ev->reason_len = (uint16_t)strlen(why);
    e->finished = 1;
    e->state = BGP_CLOSED;
    return ev->kind;
}

static int utf8_ok(const uint8_t *s, size_t n) {
    size_t i = 0;
    while (i < n) {
        uint8_t c = s[i];
        size_t k;
        uint32_t cp, min;
        if (c < 0x80) { i++; continue; }
        if ((c & 0xE0) == 0xC0) { k = 1; cp = c & 0x1F; min = 0x80; }
        else if ((c & 0xF0) == 0xE0) { k = 2; cp = c & 0x0F; min = 0x800; }
        else if ((c & 0xF8) == 0xF0) { k = 3; cp = c & 0x07; min = 0x10000; }
        else return 0;
        if (i + k >= n) return 0;                 /* the sequence runs past the end */
        for (size_t j = 1; j <= k; j++) {
            if ((s[i + j] & 0xC0) != 0x80) return 0;
            cp = cp << 6 | (s[i + j] & 0x3F);
        }
        if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
        i += k + 1;
    }
    return 1;
}

/* REFUSE and ERROR: code u16, reason length u16, reason (UTF-8, <= 1024 bytes) */
static int coded_text(const uint8_t *p, uint32_t len) {
    if (len < 4) return 0;
    uint32_t rl = get16(p + 2);
    return rl <= 1024 && len == 4 + rl && utf8_ok(p + 4, rl);
}

int bgp_next_event(bgp_edge *e, bgp_event *ev) {
    memset(ev, 0, sizeof *ev);
    consume(e);
    if (e->finished) return ev->kind = BGP_NEED_DATA;
    if (e->state == BGP_CLOSED) {  /* after CLOSE, REFUSE or ERROR: discard until the end */
        e->len = 0;
        if (!e->eof) return ev->kind = BGP_NEED_DATA;
        e->finished = 1;
        return ev->kind = BGP_END;
    }
    if (e->len < BGP_HEADER) {
        if (!e->eof) return ev->kind = BGP_NEED_DATA;
        e->finished = 1;
        if (e->len == 0) { e->state = BGP_CLOSED; return ev->kind = BGP_END; }
        return violation(e, ev, 6, "truncated message");
    }
    const uint8_t *h = e->buf;
    if (h[0] != 'B' || h[1] != 'G') return violation(e, ev, 6, "bad magic");
    if (h[2] != 1) return violation(e, ev, 3, "unsupported protocol version");
    int type = h[3];
    if (type < BGP_HELLO || type > BGP_DECLINE_T) return violation(e, ev, 6, "unknown type");
    if ((h[4] & 0xFE) || h[5] || h[6] || h[7])
        return violation(e, ev, 6, "reserved bits set");
    int sealed = h[4] & 1;
    uint32_t seq = get32(h + 8), len = get32(h + 12);
    if (len > e->max_payload + (sealed ? 16u : 0u) || BGP_HEADER + (size_t)len > e->cap)
        return violation(e, ev, 6, "payload over the limit");
    if (e->len < BGP_HEADER + (size_t)len) {
        if (!e->eof) return ev->kind = BGP_NEED_DATA;
        return violation(e, ev, 6, "truncated message");
    }
    const uint8_t *p = h + BGP_HEADER;
    e->consumed = BGP_HEADER + len;
    if (sealed && !e->sealed)
        return violation(e, ev, 7, e->auth ? "sealed message before the session exists"
                                           : "sealed message in a plain session");
    if (!sealed && e->sealed && type != BGP_ERROR_T && type != BGP_CLOSE_T)
        return violation(e, ev, 7, "unsealed message in an authenticated session");
    if (sealed) {
        if (!bgc_open(e->key, BGC_FOG_TO_EDGE, seq, e->buf, len))
            return violation(e, ev, 7, "sealed message fails to open");
        len -= BGP_TAG;
    }
    int ok = type == BGP_ERROR_T ||
             (e->state == BGP_AWAIT_ACCEPT && (type == BGP_ACCEPT_T || type == BGP_REFUSE_T)) ||
             (e->state == BGP_READY && (type == BGP_BRANCHES_T || type == BGP_DECLINE_T ||
                                        type == BGP_CLOSE_T));
    if (!ok) return violation(e, ev, 6, "message not allowed in this state");
    ev->seq = seq;
    switch (type) {
    case BGP_ACCEPT_T:
        if (seq != 0) return violation(e, ev, 8, "ACCEPT seq is not 0");
        if (len != 50) return violation(e, ev, 6, "ACCEPT payload is not 50 bytes");
        if (memcmp(p, e->fingerprint, 32) || get16(p + 32) != e->n)
            return violation(e, ev, 1, "ACCEPT names another model");
        if (e->auth) {
            bgc_session_key(e->key, e->psk, e->hello + 47, p + 34, e->hello, e->hello_len, p, 50);
            e->sealed = 1;
        }
        e->state = BGP_READY;
        return ev->kind = BGP_ACCEPT;
    case BGP_REFUSE_T:
    case BGP_ERROR_T:
        if (type == BGP_REFUSE_T && seq != 0) return violation(e, ev, 8, "REFUSE seq is not 0");
        if (!coded_text(p, len)) return violation(e, ev, 6, "malformed reason");
        ev->code = (uint16_t)get16(p);
        ev->reason = (const char *)(p + 4);
        ev->reason_len = (uint16_t)get16(p + 2);
        e->state = BGP_CLOSED;          /* then the stream's end (BGP_END), bytes discarded */
        return ev->kind = type == BGP_REFUSE_T ? BGP_REFUSE : BGP_PEER_ERROR;
    case BGP_BRANCHES_T:
    case BGP_DECLINE_T:
        if (e->unanswered == 0 || seq != e->next_seq - e->unanswered)
            return violation(e, ev, 8, "reply seq is not the oldest unanswered TRUNK's");
        if (type == BGP_BRANCHES_T) {
            if (len != bgp_branches_bytes(e))
                return violation(e, ev, 6, "BRANCHES payload length");
            ev->fog_us = get32(p);
            ev->data = p + 4;
            ev->len = len - 4;
            ev->kind = BGP_BRANCHES;
        } else {
            if (len != 4) return violation(e, ev, 6, "DECLINE payload is not 4 bytes");
            ev->code = (uint16_t)get16(p);
            ev->retry_ms = (uint16_t)get16(p + 2);
            ev->kind = BGP_DECLINE;
        }
        e->unanswered--;
        return ev->kind;
    default: /* BGP_CLOSE_T */
        if (len != 2) return violation(e, ev, 6, "CLOSE payload is not 2 bytes");
        ev->code = (uint16_t)get16(p);
        e->state = BGP_CLOSED;          /* then the stream's end (BGP_END), bytes discarded */
        return ev->kind = BGP_CLOSE;
    }
}

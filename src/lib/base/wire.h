/*
 * wire.h - bounded byte cursors for binary blobs (prefix rgw_).
 *
 * Values go in native byte order as their exact bits (doubles are never
 * printed and re-read), so a saved state restores bit for bit. A writer with
 * buf == NULL only counts, so one function gives both the size and the
 * bytes. A reader never reads past its end: a short blob sets `bad` and
 * yields zeros from then on, so a parser can run to its end and refuse once.
 */
#ifndef RG_WIRE_H
#define RG_WIRE_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include "rgdecl.h"

RG_BEGIN_DECLS

typedef struct {
    unsigned char *buf; /* destination, or NULL to count only */
    size_t pos;         /* bytes written (or counted) so far */
} rgw_out;

typedef struct {
    const unsigned char *buf; /* source */
    size_t len;               /* its size */
    size_t pos;               /* bytes consumed */
    int bad;                  /* 1 once a read ran past the end */
} rgw_in;

static inline void rgw_put(rgw_out *w, const void *src, size_t n)
{
    if (w->buf && n) memcpy(w->buf + w->pos, src, n);
    w->pos += n;
}
static inline void rgw_u64(rgw_out *w, uint64_t x) { rgw_put(w, &x, sizeof x); }
static inline void rgw_i64(rgw_out *w, int64_t x) { rgw_put(w, &x, sizeof x); }
static inline void rgw_f64(rgw_out *w, double x) { rgw_put(w, &x, sizeof x); }

/* n bytes of the source, or NULL (and bad set) when fewer are left */
static inline const void *rgw_take(rgw_in *r, size_t n)
{
    if (r->bad || n > r->len - r->pos) {
        r->bad = 1;
        return NULL;
    }
    const void *p = r->buf + r->pos;
    r->pos += n;
    return p;
}
static inline uint64_t rgw_get_u64(rgw_in *r)
{
    uint64_t x = 0;
    const void *p = rgw_take(r, sizeof x);
    if (p) memcpy(&x, p, sizeof x);
    return x;
}
static inline int64_t rgw_get_i64(rgw_in *r)
{
    int64_t x = 0;
    const void *p = rgw_take(r, sizeof x);
    if (p) memcpy(&x, p, sizeof x);
    return x;
}
static inline double rgw_get_f64(rgw_in *r)
{
    double x = 0.0;
    const void *p = rgw_take(r, sizeof x);
    if (p) memcpy(&x, p, sizeof x);
    return x;
}

RG_END_DECLS

#endif

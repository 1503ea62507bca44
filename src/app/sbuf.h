/*
 * sbuf.h - a growing string (prefix sb_).
 *
 * Invariant: an sbuf's text is always NUL-terminated once anything was
 * added, and oom is sticky (after a failed allocation the text is
 * incomplete and nothing more is added).
 */
#ifndef RG_SBUF_H
#define RG_SBUF_H

#include <stddef.h>

typedef struct {
    char *s;    /* NUL-terminated text; NULL until something is added */
    size_t n;   /* bytes used, the NUL not counted */
    size_t cap; /* bytes allocated */
    int oom;    /* 1: an allocation failed, the text is incomplete */
} sbuf;

void sb_add(sbuf *b, const char *s, size_t n);
void sb_puts(sbuf *b, const char *s);
void sb_putc(sbuf *b, char c);
void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void sb_free(sbuf *b); /* back to empty; the sbuf can be used again */

#endif

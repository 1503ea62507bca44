/*
 * cli_text.h - text helpers of the command line: a growing string (sb_)
 * and a reader of flat JSON objects (jv_), such as a run's summary.json.
 *
 * Invariant: an sbuf's text is always NUL-terminated once anything was
 * added, and oom is sticky (after a failed allocation the text is
 * incomplete and nothing more is added). A jv_object holds every member of
 * the object in the order of the file; a parse that fails leaves it empty.
 */
#ifndef RG_CLI_TEXT_H
#define RG_CLI_TEXT_H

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

/* Flat JSON objects: string keys to numbers, strings, booleans, null. */
typedef enum { JV_NUMBER, JV_STRING, JV_TRUE, JV_FALSE, JV_NULL } jv_kind;

typedef struct {
    char *key;    /* decoded */
    char *text;   /* the number as written, or the decoded string */
    jv_kind kind;
} jv_pair;

typedef struct {
    jv_pair *pair; /* in the order of the file */
    size_t n, cap;
} jv_object;

/* Parse text as one flat object into *o (empty on failure); 0, or -1 with
 * the problem (and its line) in err. */
int jv_parse(const char *text, size_t len, jv_object *o, char *err,
             size_t errlen);
/* The member named key, or NULL. */
const jv_pair *jv_get(const jv_object *o, const char *key);
void jv_free(jv_object *o);

#endif

/*
 * json.c - a reader of JSON objects, nested ones flattened (see json.h).
 */
#include "json.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sbuf.h"

typedef struct {
    const char *s, *end; /* the text */
    const char *p;       /* the next byte */
    char err[200];       /* why the parse failed */
} jv_parser;

void jv_free(jv_object *o)
{
    for (size_t k = 0; k < o->n; k++) {
        free(o->pair[k].key);
        free(o->pair[k].text);
    }
    free(o->pair);
    o->pair = NULL;
    o->n = o->cap = 0;
}

const jv_pair *jv_get(const jv_object *o, const char *key)
{
    for (size_t k = 0; k < o->n; k++)
        if (strcmp(o->pair[k].key, key) == 0) return &o->pair[k];
    return NULL;
}

static int jv_fail(jv_parser *jp, const char *what)
{
    int line = 1;
    for (const char *q = jp->s; q < jp->p && q < jp->end; q++)
        line += *q == '\n';
    snprintf(jp->err, sizeof jp->err, "line %d: %.170s", line, what);
    return -1;
}

static void jv_ws(jv_parser *jp)
{
    while (jp->p < jp->end && (*jp->p == ' ' || *jp->p == '\t' ||
                               *jp->p == '\n' || *jp->p == '\r'))
        jp->p++;
}

static int hex4(const char *p, const char *end, unsigned *out)
{
    if (end - p < 4) return -1;
    unsigned v = 0;
    for (int k = 0; k < 4; k++) {
        int c = (unsigned char)p[k], d;
        if (c >= '0' && c <= '9')
            d = c - '0';
        else if (c >= 'a' && c <= 'f')
            d = c - 'a' + 10;
        else if (c >= 'A' && c <= 'F')
            d = c - 'A' + 10;
        else
            return -1;
        v = 16 * v + (unsigned)d;
    }
    *out = v;
    return 0;
}

static void put_utf8(sbuf *b, unsigned long cp)
{
    char u[4];
    if (cp < 0x80) {
        u[0] = (char)cp;
        sb_add(b, u, 1);
    } else if (cp < 0x800) {
        u[0] = (char)(0xC0 | (cp >> 6));
        u[1] = (char)(0x80 | (cp & 0x3F));
        sb_add(b, u, 2);
    } else if (cp < 0x10000) {
        u[0] = (char)(0xE0 | (cp >> 12));
        u[1] = (char)(0x80 | ((cp >> 6) & 0x3F));
        u[2] = (char)(0x80 | (cp & 0x3F));
        sb_add(b, u, 3);
    } else {
        u[0] = (char)(0xF0 | (cp >> 18));
        u[1] = (char)(0x80 | ((cp >> 12) & 0x3F));
        u[2] = (char)(0x80 | ((cp >> 6) & 0x3F));
        u[3] = (char)(0x80 | (cp & 0x3F));
        sb_add(b, u, 4);
    }
}

/* A string (jp->p at its opening quote), decoded into out. */
static int jv_string(jv_parser *jp, sbuf *out)
{
    jp->p++;
    sb_add(out, "", 0);
    for (;;) {
        if (jp->p >= jp->end) return jv_fail(jp, "an unterminated string");
        unsigned char c = (unsigned char)*jp->p;
        if (c == '"') {
            jp->p++;
            break;
        }
        if (c < 0x20) return jv_fail(jp, "a control character in a string");
        if (c != '\\') {
            sb_putc(out, (char)c);
            jp->p++;
            continue;
        }
        if (++jp->p >= jp->end) return jv_fail(jp, "an unterminated string");
        char e = *jp->p++;
        switch (e) {
        case '"':
        case '\\':
        case '/': sb_putc(out, e); break;
        case 'b': sb_putc(out, '\b'); break;
        case 'f': sb_putc(out, '\f'); break;
        case 'n': sb_putc(out, '\n'); break;
        case 'r': sb_putc(out, '\r'); break;
        case 't': sb_putc(out, '\t'); break;
        case 'u': {
            unsigned u, lo;
            if (hex4(jp->p, jp->end, &u) != 0)
                return jv_fail(jp, "a malformed \\u escape");
            jp->p += 4;
            unsigned long cp = u;
            if (u >= 0xD800 && u <= 0xDBFF) {
                if (jp->end - jp->p < 6 || jp->p[0] != '\\' ||
                    jp->p[1] != 'u' || hex4(jp->p + 2, jp->end, &lo) != 0 ||
                    lo < 0xDC00 || lo > 0xDFFF)
                    return jv_fail(jp, "an unpaired surrogate in a \\u escape");
                cp = 0x10000 + ((unsigned long)(u - 0xD800) << 10) +
                     (lo - 0xDC00);
                jp->p += 6;
            } else if (u >= 0xDC00 && u <= 0xDFFF) {
                return jv_fail(jp, "an unpaired surrogate in a \\u escape");
            }
            if (cp == 0) return jv_fail(jp, "\\u0000 in a string");
            put_utf8(out, cp);
            break;
        }
        default: return jv_fail(jp, "an unknown escape in a string");
        }
    }
    return out->oom ? jv_fail(jp, "out of memory") : 0;
}

static int digit_at(const jv_parser *jp, const char *p)
{
    return p < jp->end && *p >= '0' && *p <= '9';
}

/* A number in JSON's grammar; its text is [*start, jp->p). */
static int jv_number(jv_parser *jp, const char **start)
{
    const char *p = jp->p;
    *start = p;
    if (p < jp->end && *p == '-') p++;
    if (!digit_at(jp, p)) return jv_fail(jp, "a malformed value");
    if (*p == '0')
        p++;
    else
        while (digit_at(jp, p)) p++;
    if (p < jp->end && *p == '.') {
        if (!digit_at(jp, ++p)) return jv_fail(jp, "a malformed number");
        while (digit_at(jp, p)) p++;
    }
    if (p < jp->end && (*p == 'e' || *p == 'E')) {
        p++;
        if (p < jp->end && (*p == '+' || *p == '-')) p++;
        if (!digit_at(jp, p)) return jv_fail(jp, "a malformed number");
        while (digit_at(jp, p)) p++;
    }
    jp->p = p;
    return 0;
}

static int jv_literal(jv_parser *jp, const char *word)
{
    size_t n = strlen(word);
    if ((size_t)(jp->end - jp->p) < n || memcmp(jp->p, word, n) != 0)
        return 0;
    const char *after = jp->p + n;
    if (after < jp->end && isalnum((unsigned char)*after)) return 0;
    jp->p = after;
    return 1;
}

/* One value into *pr (its key already set). */
static int jv_value(jv_parser *jp, jv_pair *pr)
{
    if (jp->p >= jp->end) return jv_fail(jp, "a missing value");
    char c = *jp->p;
    if (c == '"') {
        sbuf s = {NULL, 0, 0, 0};
        if (jv_string(jp, &s) != 0) {
            sb_free(&s);
            return -1;
        }
        pr->kind = JV_STRING;
        pr->text = s.s;
        return 0;
    }
    if (c == '{' || c == '[')
        return jv_fail(jp, "an array (an object of numbers, strings, "
                           "booleans, null and objects of them is expected)");
    if (jv_literal(jp, "true")) {
        pr->kind = JV_TRUE;
        return 0;
    }
    if (jv_literal(jp, "false")) {
        pr->kind = JV_FALSE;
        return 0;
    }
    if (jv_literal(jp, "null")) {
        pr->kind = JV_NULL;
        return 0;
    }
    const char *start;
    if (jv_number(jp, &start) != 0) return -1;
    size_t n = (size_t)(jp->p - start);
    pr->text = malloc(n + 1);
    if (!pr->text) return jv_fail(jp, "out of memory");
    memcpy(pr->text, start, n);
    pr->text[n] = '\0';
    pr->kind = JV_NUMBER;
    return 0;
}

/* One object from its '{' to its '}'; its members' keys get the prefix
 * "outer.", a nested object's members "outer.inner." (depth: how deep). */
static int jv_body(jv_parser *jp, jv_object *o, const char *prefix, int depth)
{
    if (jp->p >= jp->end || *jp->p != '{')
        return jv_fail(jp, "no JSON object (expected '{')");
    jp->p++;
    jv_ws(jp);
    if (jp->p < jp->end && *jp->p == '}') {
        jp->p++;
        return 0;
    }
    for (;;) {
        jv_ws(jp);
        if (jp->p >= jp->end || *jp->p != '"')
            return jv_fail(jp, "expected a key (a string)");
        if (o->n == o->cap) {
            size_t cap = o->cap ? 2 * o->cap : 64;
            jv_pair *t = realloc(o->pair, cap * sizeof *t);
            if (!t) return jv_fail(jp, "out of memory");
            o->pair = t;
            o->cap = cap;
        }
        jv_pair *pr = &o->pair[o->n];
        memset(pr, 0, sizeof *pr);
        sbuf key = {NULL, 0, 0, 0};
        if (prefix) {
            sb_puts(&key, prefix);
            sb_putc(&key, '.');
        }
        if (jv_string(jp, &key) != 0) {
            sb_free(&key);
            return -1;
        }
        if (jv_get(o, key.s)) {
            char msg[160];
            snprintf(msg, sizeof msg, "the key \"%.60s\" twice", key.s);
            sb_free(&key);
            return jv_fail(jp, msg);
        }
        jv_ws(jp);
        if (jp->p >= jp->end || *jp->p != ':') {
            sb_free(&key);
            return jv_fail(jp, "expected ':' after a key");
        }
        jp->p++;
        jv_ws(jp);
        if (jp->p < jp->end && *jp->p == '{') {
            /* a nested object: its members flattened as "key.member" */
            int rc = depth < 4 ? jv_body(jp, o, key.s, depth + 1)
                               : jv_fail(jp, "objects nested more than 4 deep");
            sb_free(&key);
            if (rc != 0) return -1;
        } else {
            pr->key = key.s;
            o->n++; /* owned by o from here on */
            if (jv_value(jp, pr) != 0) return -1;
        }
        jv_ws(jp);
        if (jp->p < jp->end && *jp->p == ',') {
            jp->p++;
            continue;
        }
        if (jp->p < jp->end && *jp->p == '}') {
            jp->p++;
            return 0;
        }
        return jv_fail(jp, "expected ',' or '}'");
    }
}

static int jv_members(jv_parser *jp, jv_object *o)
{
    if (memchr(jp->s, '\0', (size_t)(jp->end - jp->s)))
        return jv_fail(jp, "a NUL byte (not a text file)");
    jv_ws(jp);
    if (jv_body(jp, o, NULL, 0) != 0) return -1;
    jv_ws(jp);
    if (jp->p != jp->end) return jv_fail(jp, "text after the object's '}'");
    return 0;
}

rg_status jv_parse(const char *text, size_t len, jv_object *o, char *err,
                   size_t errlen)
{
    jv_parser jp;
    jp.s = jp.p = text;
    jp.end = text + len;
    jp.err[0] = '\0';
    memset(o, 0, sizeof *o);
    if (jv_members(&jp, o) != 0) {
        snprintf(err, errlen, "%s", jp.err);
        jv_free(o);
        return RG_ERR_FORMAT;
    }
    return RG_OK;
}

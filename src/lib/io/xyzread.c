/*
 * xyzread.c - extended XYZ configurations (see xyzread.h).
 *
 * The text is copied once into a NUL-terminated buffer and cut into lines
 * in place; every number is parsed with strtod over a whole token, so a
 * malformed file can never be read past its end.
 */
#include "xyzread.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MAX_COLS 256

typedef enum {
    COL_SKIP,
    COL_POS,
    COL_VELO,
    COL_OMEGA,
    COL_RADIUS,
    COL_MASS,
    COL_SPECIES,
    COL_KINDS /* how many */
} col_kind;

typedef struct {
    col_kind kind; /* what the column feeds */
    int comp;      /* component 0..2 */
    char type;     /* S, R, I or L */
} column;

static int is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/* whole token as a finite double */
static int parse_real(const char *s, double *x)
{
    char *end;
    errno = 0;
    double y = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(y)) return -1;
    *x = y;
    return 0;
}

static int parse_int(const char *s, long long *x)
{
    char *end;
    errno = 0;
    long long y = strtoll(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE) return -1;
    *x = y;
    return 0;
}

/* Split s in place at blanks into at most max tokens; returns the count,
 * or max + 1 when there are more. */
static int tokens(char *s, char **tok, int max)
{
    int n = 0;
    for (;;) {
        while (*s && is_space(*s)) s++;
        if (!*s) return n;
        if (n == max) return max + 1;
        tok[n++] = s;
        while (*s && !is_space(*s)) s++;
        if (!*s) return n;
        *s++ = '\0';
    }
}

/* The value of key in the comment line (case-insensitive), copied into
 * val; quotes removed. 1 found, 0 absent, -1 malformed line. */
static int comment_value(const char *line, const char *key, char *val,
                         size_t vlen)
{
    const char *p = line;
    while (*p) {
        while (*p && is_space(*p)) p++;
        if (!*p) break;
        const char *k0 = p;
        while (*p && *p != '=' && !is_space(*p)) p++;
        size_t klen = (size_t)(p - k0);
        const char *v0, *v1;
        if (*p != '=') { /* a bare word: a flag key, no value */
            v0 = v1 = p;
        } else {
            p++;
            if (*p == '"') {
                v0 = ++p;
                while (*p && *p != '"') p++;
                if (*p != '"') return -1; /* unterminated quote */
                v1 = p++;
            } else {
                v0 = p;
                while (*p && !is_space(*p)) p++;
                v1 = p;
            }
        }
        if (klen == strlen(key) && strncasecmp(k0, key, klen) == 0) {
            size_t n = (size_t)(v1 - v0);
            if (n >= vlen) return -1;
            memcpy(val, v0, n);
            val[n] = '\0';
            return 1;
        }
    }
    return 0;
}

/* Optional number key of the comment line: NaN when absent. */
static int comment_number(const char *line, const char *key, double *x,
                          char *err, size_t errlen)
{
    char val[256];
    int k = comment_value(line, key, val, sizeof val);
    *x = NAN;
    if (k == 0) return 0;
    if (k < 0 || parse_real(val, x) != 0) {
        snprintf(err, errlen, "line 2: %s is not a finite number", key);
        return -1;
    }
    return 0;
}

static int properties(const char *spec, column *col, int *ncol, int *has,
                      char *err, size_t errlen)
{
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", spec);
    char *f[3 * MAX_COLS + 1];
    int nf = 0;
    for (char *s = buf;;) {
        if (nf == 3 * MAX_COLS + 1) break;
        f[nf++] = s;
        char *c = strchr(s, ':');
        if (!c) break;
        *c = '\0';
        s = c + 1;
    }
    if (nf % 3 != 0 || nf > 3 * MAX_COLS) {
        snprintf(err, errlen,
                 "line 2: Properties must be name:type:count triples");
        return -1;
    }
    int n = 0;
    for (int k = 0; k < nf; k += 3) {
        const char *name = f[k], *type = f[k + 1];
        long long cnt;
        if (strlen(type) != 1 || !strchr("SRIL", type[0]) ||
            parse_int(f[k + 2], &cnt) != 0 || cnt < 1 || cnt > MAX_COLS ||
            n + cnt > MAX_COLS || name[0] == '\0') {
            snprintf(err, errlen, "line 2: Properties entry %d (%.40s) is "
                     "malformed: need name:S|R|I|L:count",
                     k / 3 + 1, name);
            return -1;
        }
        col_kind kind = COL_SKIP;
        int want = 0;
        if (strcasecmp(name, "pos") == 0) kind = COL_POS, want = 3;
        else if (strcasecmp(name, "velo") == 0) kind = COL_VELO, want = 3;
        else if (strcasecmp(name, "omega") == 0) kind = COL_OMEGA, want = 3;
        else if (strcasecmp(name, "radius") == 0) kind = COL_RADIUS, want = 1;
        else if (strcasecmp(name, "mass") == 0 ||
                 strcasecmp(name, "masses") == 0)
            kind = COL_MASS, want = 1;
        else if ((strcasecmp(name, "species") == 0 ||
                  strcasecmp(name, "type") == 0) &&
                 type[0] == 'S')
            kind = COL_SPECIES, want = 1;
        if (kind != COL_SKIP) {
            char wt = kind == COL_SPECIES ? 'S' : 'R';
            if (type[0] != wt || cnt != want) {
                snprintf(err, errlen, "line 2: Properties %s must be %s:%c:%d",
                         name, name, wt, want);
                return -1;
            }
            if (has[kind]) {
                snprintf(err, errlen, "line 2: Properties names %s twice",
                         name);
                return -1;
            }
            has[kind] = 1;
        }
        for (int j = 0; j < cnt; j++) {
            col[n].kind = kind;
            col[n].comp = j;
            col[n].type = type[0];
            n++;
        }
    }
    if (!has[COL_POS]) {
        snprintf(err, errlen, "line 2: Properties has no pos:R:3 column");
        return -1;
    }
    *ncol = n;
    return 0;
}

static void set_comp(rg_vec3 *a, int k, double x)
{
    if (k == 0) a->x = x;
    else if (k == 1) a->y = x;
    else a->z = x;
}

/* A polydisperse file's kinds: the species names alone, in the order they
 * first appear, with the means of their particles' radii and masses. */
static int poly_kinds(rgx_config *c, const char *const *pnames, char *err,
                      size_t errlen)
{
    double rsum[RGX_KINDS] = {0}, msum[RGX_KINDS] = {0};
    int cnt[RGX_KINDS] = {0};
    c->nkind = 0;
    for (int i = 0; i < c->N; i++) {
        int kk = 0;
        while (kk < c->nkind && strcmp(c->kind_name[kk], pnames[i]) != 0) kk++;
        if (kk == c->nkind) {
            if (c->nkind == RGX_KINDS) {
                snprintf(err, errlen,
                         "line %d: more than %d kinds of radius and mass, and "
                         "more than %d species names: roughgas takes at most "
                         "%d species",
                         i + 3, RGX_KINDS, RGX_KINDS, RGX_KINDS);
                return -1;
            }
            snprintf(c->kind_name[kk], sizeof c->kind_name[kk], "%s",
                     pnames[i]);
            c->nkind++;
        }
        c->kind[i] = kk;
        rsum[kk] += c->radius[i];
        msum[kk] += c->mass[i]; /* NaN without a mass column */
        cnt[kk]++;
    }
    for (int k = 0; k < c->nkind; k++) {
        c->kind_radius[k] = rsum[k] / cnt[k];
        c->kind_mass[k] = msum[k] / cnt[k];
    }
    return 0;
}

/* A parse under way: the text cut into lines, what line 2 declares. */
typedef struct {
    char *buf;               /* a NUL-terminated copy of the text */
    char **line;             /* [nl] the lines, cut in place in buf */
    size_t nl;               /* lines, without an empty one after the last
                              * newline */
    long long N;             /* line 1 */
    double box[3], org[3];   /* Lattice's sides, Origin */
    column col[MAX_COLS];    /* Properties' columns */
    int ncol, has[COL_KINDS];
    const char **pnames;     /* [N] each particle's species name (in buf) */
    char *tok[MAX_COLS + 1]; /* the tokens of the line at hand */
    char *err;
    size_t errlen;
} xyz_parse;

/* p->buf and p->line from len bytes of text; -1 out of memory */
static int split_lines(xyz_parse *p, const char *text, size_t len)
{
    p->buf = malloc(len + 1);
    if (!p->buf) return -1;
    memcpy(p->buf, text, len);
    p->buf[len] = '\0';
    size_t nline = 1;
    for (size_t k = 0; k < len; k++) nline += p->buf[k] == '\n';
    p->line = malloc(nline * sizeof *p->line);
    if (!p->line) return -1;
    p->nl = 0;
    for (char *s = p->buf;;) {
        p->line[p->nl++] = s;
        char *e = strchr(s, '\n');
        if (!e) break;
        *e = '\0';
        s = e + 1;
    }
    if (p->nl > 1 && p->line[p->nl - 1][0] == '\0') p->nl--; /* the final newline */
    return 0;
}

/* Lattice (diagonal: a rectangular box) and Origin of comment line cm into
 * p->box, p->org */
static int read_box(xyz_parse *p, const char *cm)
{
    char val[4096], **tok = p->tok;
    int k = comment_value(cm, "Lattice", val, sizeof val);
    double lat[9];
    if (k <= 0 || tokens(val, tok, 9) != 9) {
        snprintf(p->err, p->errlen,
                 "line 2: no Lattice=\"LX 0 0 0 LY 0 0 0 LZ\"");
        return -1;
    }
    for (int j = 0; j < 9; j++)
        if (parse_real(tok[j], &lat[j]) != 0) {
            snprintf(p->err, p->errlen, "line 2: Lattice value %d is not a "
                     "finite number", j + 1);
            return -1;
        }
    if (lat[1] != 0 || lat[2] != 0 || lat[3] != 0 || lat[5] != 0 ||
        lat[6] != 0 || lat[7] != 0) {
        snprintf(p->err, p->errlen, "line 2: Lattice is not diagonal: "
                 "roughgas needs a rectangular box, Lattice=\"LX 0 0 0 LY 0 "
                 "0 0 LZ\"");
        return -1;
    }
    for (int a = 0; a < 3; a++) {
        p->box[a] = lat[4 * a];
        if (!(p->box[a] > 0.0)) {
            snprintf(p->err, p->errlen, "line 2: Lattice side %c is %g: need "
                     "LX, LY, LZ > 0", "XYZ"[a], p->box[a]);
            return -1;
        }
    }
    k = comment_value(cm, "Origin", val, sizeof val);
    if (k < 0 || (k > 0 && tokens(val, tok, 3) != 3)) {
        snprintf(p->err, p->errlen, "line 2: Origin must be three numbers");
        return -1;
    }
    if (k > 0)
        for (int j = 0; j < 3; j++)
            if (parse_real(tok[j], &p->org[j]) != 0) {
                snprintf(p->err, p->errlen, "line 2: Origin value %d is not a "
                         "finite number", j + 1);
                return -1;
            }
    return 0;
}

/* Lines 1 and 2: the count, the box, the comment line's numbers into c,
 * the columns */
static int read_header(xyz_parse *p, rgx_config *c)
{
    char *err = p->err;
    size_t errlen = p->errlen;
    if (p->nl < 2 || tokens(p->line[0], p->tok, 1) != 1 ||
        parse_int(p->tok[0], &p->N) != 0) {
        snprintf(err, errlen, "line 1 is not a particle count");
        return -1;
    }
    long long N = p->N;
    if (N < 2 || N > 100000000) {
        snprintf(err, errlen,
                 "line 1: %lld particles: need 2 <= N <= 100000000", N);
        return -1;
    }
    if ((size_t)N > p->nl - 2) {
        snprintf(err, errlen, "truncated: %zu particle lines, line 1 says %lld",
                 p->nl - 2, N);
        return -1;
    }
    const char *cm = p->line[1];
    if (read_box(p, cm) != 0) return -1;
    if (comment_number(cm, "Time", &c->time, err, errlen) ||
        comment_number(cm, "shear", &c->shear, err, errlen) ||
        comment_number(cm, "shear_offset", &c->shear_offset, err, errlen) ||
        comment_number(cm, "e", &c->e, err, errlen) ||
        comment_number(cm, "beta", &c->beta, err, errlen) ||
        comment_number(cm, "kappa", &c->kappa, err, errlen) ||
        comment_number(cm, "mu", &c->mu, err, errlen) ||
        comment_number(cm, "walls", &c->walls, err, errlen) ||
        comment_number(cm, "wall_T", &c->wall_T, err, errlen) ||
        comment_number(cm, "wall_T_top", &c->wall_T_top, err, errlen) ||
        comment_number(cm, "wall_speed", &c->wall_speed, err, errlen) ||
        comment_number(cm, "gravity", &c->gravity, err, errlen) ||
        comment_number(cm, "gravity_axis", &c->gravity_axis, err, errlen) ||
        comment_number(cm, "vibrate_A", &c->vibrate_A, err, errlen) ||
        comment_number(cm, "vibrate_F", &c->vibrate_F, err, errlen) ||
        comment_number(cm, "vibrate_kind", &c->vibrate_kind, err, errlen) ||
        comment_number(cm, "drive_white", &c->drive_white, err, errlen) ||
        comment_number(cm, "wall_bump_d", &c->wall_bump_d, err, errlen) ||
        comment_number(cm, "wall_bump_lattice", &c->wall_bump_lattice, err,
                       errlen) ||
        comment_number(cm, "wall_bump_shift", &c->wall_bump_shift, err,
                       errlen))
        return -1;
    double nkey;
    if (comment_number(cm, "N", &nkey, err, errlen)) return -1;
    if (!isnan(nkey) && nkey != (double)N) {
        snprintf(err, errlen, "line 2: N=%g, but line 1 says %lld", nkey, N);
        return -1;
    }
    char val[4096];
    if (comment_value(cm, "Properties", val, sizeof val) <= 0) {
        snprintf(err, errlen, "line 2: no Properties=... naming the columns");
        return -1;
    }
    return properties(val, p->col, &p->ncol, p->has, err, errlen);
}

/* Particle i's line into c (r, v, w) and its radius, mass and species name
 * into *prad, *pmass, *pname (0.5, NaN and "S" without those columns). */
static int read_particle(xyz_parse *p, rgx_config *c, size_t i, double *prad,
                         double *pmass, const char **pname)
{
    size_t ln = i + 2;
    char **tok = p->tok;
    int ncol = p->ncol;
    int nt = tokens(p->line[ln], tok, ncol);
    if (nt != ncol) {
        snprintf(p->err, p->errlen, "line %zu: %s%d columns, Properties "
                 "declares %d", ln + 1, nt > ncol ? "more than " : "",
                 nt > ncol ? ncol : nt, ncol);
        return -1;
    }
    for (int j = 0; j < ncol; j++) {
        const column *cl = &p->col[j];
        double x = 0.0;
        long long iv;
        if ((cl->type == 'R' && parse_real(tok[j], &x) != 0) ||
            (cl->type == 'I' && parse_int(tok[j], &iv) != 0)) {
            snprintf(p->err, p->errlen, "line %zu: column %d ('%.32s') is not "
                     "a finite number", ln + 1, j + 1, tok[j]);
            return -1;
        }
        switch (cl->kind) {
        case COL_POS:
            /* one subtraction: exact for rgout_xyz's Origin = -box/2 */
            set_comp(&c->r[i], cl->comp,
                     x - (p->org[cl->comp] + 0.5 * p->box[cl->comp]));
            break;
        case COL_VELO: set_comp(&c->v[i], cl->comp, x); break;
        case COL_OMEGA: set_comp(&c->w[i], cl->comp, x); break;
        case COL_RADIUS:
        case COL_MASS:
            if (!(x > 0.0)) {
                snprintf(p->err, p->errlen, "line %zu: %s %g: need > 0",
                         ln + 1, cl->kind == COL_RADIUS ? "radius" : "mass", x);
                return -1;
            }
            if (cl->kind == COL_RADIUS) *prad = x;
            else *pmass = x;
            break;
        case COL_SPECIES:
            if (strlen(tok[j]) >= sizeof c->kind_name[0]) {
                snprintf(p->err, p->errlen, "line %zu: species name '%.40s...' "
                         "longer than %zu characters", ln + 1, tok[j],
                         sizeof c->kind_name[0] - 1);
                return -1;
            }
            *pname = tok[j];
            break;
        case COL_SKIP:
        case COL_KINDS: break;
        }
    }
    return 0;
}

/* Particle i of radius prad and mass pmass into the kind of that radius
 * and mass (a new one, named pname, at its first particle); past
 * RGX_KINDS kinds the file is polydisperse (poly 1, kinds by name later). */
static void assign_kind(rgx_config *c, size_t i, double prad, double pmass,
                        const char *pname)
{
    int kk = 0;
    while (kk < c->nkind &&
           !(c->kind_radius[kk] == prad &&
             (c->kind_mass[kk] == pmass ||
              (isnan(pmass) && isnan(c->kind_mass[kk])))))
        kk++;
    if (kk == c->nkind) {
        if (c->nkind == RGX_KINDS) { /* polydisperse */
            c->poly = 1;
            return;
        }
        c->kind_radius[kk] = prad;
        c->kind_mass[kk] = pmass;
        snprintf(c->kind_name[kk], sizeof c->kind_name[kk], "%s", pname);
        c->nkind++;
    }
    c->kind[i] = kk;
}

/* c's arrays for p->N particles (v, w only when the file has those
 * columns); -1 out of memory */
static int alloc_config(xyz_parse *p, rgx_config *c)
{
    size_t n = (size_t)p->N;
    c->r = malloc(n * sizeof *c->r);
    if (p->has[COL_VELO]) c->v = malloc(n * sizeof *c->v);
    if (p->has[COL_OMEGA]) c->w = malloc(n * sizeof *c->w);
    c->kind = malloc(n * sizeof *c->kind);
    c->radius = malloc(n * sizeof *c->radius);
    c->mass = malloc(n * sizeof *c->mass);
    p->pnames = malloc(n * sizeof *p->pnames);
    if (!c->r || (p->has[COL_VELO] && !c->v) || (p->has[COL_OMEGA] && !c->w) ||
        !c->kind || !c->radius || !c->mass || !p->pnames)
        return -1;
    return 0;
}

/* The particle lines, the kinds, and nothing but blank lines after */
static int read_particles(xyz_parse *p, rgx_config *c)
{
    size_t n = (size_t)p->N;
    for (size_t i = 0; i < n; i++) {
        const char *pname = "S";
        double prad = 0.5, pmass = (double)NAN;
        if (read_particle(p, c, i, &prad, &pmass, &pname) != 0) return -1;
        /* a radius within round-off of 0.5 is the unit sphere exactly */
        if (fabs(prad - 0.5) <= 1e-9) prad = 0.5;
        c->radius[i] = prad;
        c->mass[i] = pmass;
        p->pnames[i] = pname;
        if (!c->poly) assign_kind(c, i, prad, pmass, pname);
    }
    if (c->poly && poly_kinds(c, p->pnames, p->err, p->errlen) != 0) return -1;
    for (size_t ln = n + 2; ln < p->nl; ln++)
        if (tokens(p->line[ln], p->tok, 0) != 0) {
            snprintf(p->err, p->errlen, "line %zu: text after the %lld "
                     "particles (one frame only)", ln + 1, p->N);
            return -1;
        }
    return 0;
}

rg_status rgx_parse(const char *text, size_t len, rgx_config *c, char *err,
                    size_t errlen)
{
    memset(c, 0, sizeof *c);
    if (memchr(text, '\0', len)) {
        snprintf(err, errlen, "not a text file (it contains a NUL byte)");
        return RG_ERR_FORMAT;
    }
    xyz_parse p;
    memset(&p, 0, sizeof p);
    p.err = err;
    p.errlen = errlen;
    rg_status st = RG_OK;
    if (split_lines(&p, text, len) != 0) {
        st = RG_ERR_NOMEM;
    } else if (read_header(&p, c) != 0) {
        st = RG_ERR_FORMAT;
    } else {
        c->N = (int)p.N;
        for (int a = 0; a < 3; a++) c->box[a] = p.box[a];
        if (alloc_config(&p, c) != 0) st = RG_ERR_NOMEM;
        else if (read_particles(&p, c) != 0) st = RG_ERR_FORMAT;
    }
    if (st == RG_ERR_NOMEM) snprintf(err, errlen, "out of memory");
    free(p.pnames);
    free(p.line);
    free(p.buf);
    if (st != RG_OK) rgx_free(c);
    return st;
}

void rgx_free(rgx_config *c)
{
    if (!c) return;
    free(c->r);
    free(c->v);
    free(c->w);
    free(c->kind);
    free(c->radius);
    free(c->mass);
    c->r = c->v = c->w = NULL;
    c->kind = NULL;
    c->radius = c->mass = NULL;
}

static double fold_periodic(double x, double L, double tol)
{
    double h = 0.5 * L;
    if (x >= h && x < h + tol) x -= L;
    else if (x < -h && x >= -h - tol) x += L;
    if (x >= h && x < h + tol) x = nextafter(h, -h);
    if (x < -h && x >= -h - tol) x = -h;
    return x;
}

static double fold_clamp(double y, double L, double tol)
{
    double h = 0.5 * L;
    if (y >= h && y < h + tol) y = nextafter(h, -h);
    else if (y < -h && y >= -h - tol) y = -h;
    return y;
}

void rgx_fold(rgx_config *c, const double box[3])
{
    double tx = 1e-9 * box[0] + 1e-12, ty = 1e-9 * box[1] + 1e-12;
    double tz = 1e-9 * box[2] + 1e-12;
    for (int i = 0; i < c->N; i++) {
        c->r[i].x = fold_periodic(c->r[i].x, box[0], tx);
        c->r[i].y = fold_clamp(c->r[i].y, box[1], ty);
        c->r[i].z = fold_periodic(c->r[i].z, box[2], tz);
    }
}

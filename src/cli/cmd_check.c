/*
 * cmd_check.c - `roughgas check DIR`: verify a run directory.
 *
 * One line per check, "ok", "FAIL" or "skip" and what was compared; exit
 * status 0 when nothing failed, 1 otherwise, 2 for bad usage. The checks:
 * the checkpoint reads (magic, version, checksum, a consistent run and
 * engine state); summary.json parses and agrees with the checkpoint and
 * with timeseries.tsv (sample count, T and theta the means of the measured
 * columns, the measured time, collisions); final.xyz parses, is the
 * checkpoint's final state, and holds no overlapping spheres.
 */
#include <ctype.h>
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "checkpoint.h"
#include "durable.h"
#include "cli.h"
#include "json.h"
#include "xyzread.h"

static int nfail, nok;

static void result(int ok, const char *name, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void result(int ok, const char *name, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    printf("%s %-16s ", ok > 0 ? "ok  " : ok == 0 ? "FAIL" : "skip", name);
    vprintf(fmt, ap);
    putchar('\n');
    va_end(ap);
    if (ok == 0) nfail++;
    if (ok > 0) nok++;
}

/* ------------------------------------------------------------------ */
/* summary.json: a flat object of numbers, strings, booleans, null      */

static const char *skip_ws(const char *p)
{
    while (*p && isspace((unsigned char)*p)) p++;
    return p;
}

/* a number (true 1, false 0) of the summary; NaN when absent or other */
static double json_num(const jv_object *j, const char *key)
{
    const jv_pair *pr = jv_get(j, key);
    if (!pr) return (double)NAN;
    if (pr->kind == JV_TRUE) return 1;
    if (pr->kind == JV_FALSE) return 0;
    return pr->kind == JV_NUMBER ? strtod(pr->text, NULL) : (double)NAN;
}

/* an unsigned integer key exactly; 0 found, -1 absent or not one */
static int json_u64(const jv_object *j, const char *key, uint64_t *out)
{
    const jv_pair *pr = jv_get(j, key);
    if (!pr || pr->kind != JV_NUMBER) return -1;
    char *end;
    errno = 0;
    unsigned long long u = strtoull(pr->text, &end, 10);
    if (*end || errno || pr->text[0] == '-') return -1;
    *out = (uint64_t)u;
    return 0;
}

/* ------------------------------------------------------------------ */
/* timeseries.tsv                                                      */

typedef struct {
    size_t rows, measured;
    double T_sum, theta_sum;       /* over the measured rows */
    size_t T_n, theta_n;           /* finite values among them */
    double t_first, t_last;        /* t of the first and last measured */
    double cpp_last;               /* cpp of the last row */
    int bad_line;                  /* first malformed line, 0 if none */
} series;

static int read_series(const char *path, series *s, char *err, size_t len)
{
    memset(s, 0, sizeof *s);
    char *text = NULL;
    size_t n;
    if (rgd_read(path, (size_t)1 << 34, &text, &n, err, len) != RG_OK)
        return -1;
    int line = 0, names = 0;
    for (char *p = text; *p;) {
        char *e = strchr(p, '\n');
        if (e) *e = '\0';
        line++;
        /* the line of column names after the '#' lines: "t\tcpp\t..." */
        int is_names = !names && s->rows == 0 && !s->bad_line &&
                       strncmp(p, "t\tcpp\t", 6) == 0;
        names |= is_names;
        if (*p != '#' && *p && !is_names) {
            double x[12];
            int k = 0;
            char *q = p;
            for (; k < 12; k++) {
                char *end;
                x[k] = strtod(q, &end);
                if (end == q) break;
                q = end;
            }
            if (k != 12 || *skip_ws(q)) {
                if (!s->bad_line) s->bad_line = line;
            } else {
                s->rows++;
                s->cpp_last = x[1];
                if (x[2] == 1) {
                    if (s->measured == 0) s->t_first = x[0];
                    s->t_last = x[0];
                    s->measured++;
                    if (isfinite(x[3])) s->T_sum += x[3], s->T_n++;
                    if (isfinite(x[4])) s->theta_sum += x[4], s->theta_n++;
                }
            }
        }
        if (!e) break;
        p = e + 1;
    }
    free(text);
    return 0;
}

/* ------------------------------------------------------------------ */
/* overlaps under Lees-Edwards, from positions alone                   */

/* Squared distance of i and the nearest image of j under Lees-Edwards:
 * the image k rows up sits at (x + k delta, y + k L). */
/* the squared distance of a and b through the nearest image of each side
 * of the box L, the images across y shifted by delta along x */
static double le_dist2(rg_vec3 a, rg_vec3 b, const double L[3], double delta)
{
    double dy = b.y - a.y, k = -floor(dy / L[1] + 0.5);
    dy += k * L[1];
    double dx = b.x - a.x + k * delta;
    dx -= L[0] * floor(dx / L[0] + 0.5);
    double dz = b.z - a.z;
    dz -= L[2] * floor(dz / L[2] + 0.5);
    return dx * dx + dy * dy + dz * dz;
}

static int cell_1d(double u, double h, double w, int nc)
{
    int c = (int)floor((u + h) / w);
    return ((c % nc) + nc) % nc;
}

/* Contact distance of i and j: d = 1, or the mean of their diameters. */
static double contact(const double *diam, int i, int j)
{
    return diam ? 0.5 * (diam[i] + diam[j]) : 1.0;
}

/* Pairs closer than their contact distance sigma (1, or with diam [N], a
 * mixture's, (d_i + d_j) / 2) by the tolerance of rgs_check,
 * sigma^2 (1 - 1e-8). Cells of width >= the largest diameter; rows across
 * the y boundary are searched around x -+ delta. Returns the number of
 * overlapping pairs (the first in *oi, *oj, its distance in *dist), or -1
 * when out of memory. */
static long overlaps(int N, const rg_vec3 *r, const double *diam,
                     const double L[3], double delta, int *oi, int *oj,
                     double *dist)
{
    long count = 0;
    double dmax = 1.0;
    for (int i = 0; diam && i < N; i++)
        if (diam[i] > dmax) dmax = diam[i];
    int nca[3];
    for (int a = 0; a < 3; a++) {
        nca[a] = (int)floor(L[a] / dmax);
        if (nca[a] > 256) nca[a] = 256;
    }
    int nc = nca[0] < nca[1] ? nca[0] : nca[1];
    if (nca[2] < nc) nc = nca[2];
    if (nc < 5) { /* a tiny box: every pair */
        for (int i = 0; i < N; i++)
            for (int j = i + 1; j < N; j++) {
                double d2 = le_dist2(r[i], r[j], L, delta),
                       sg = contact(diam, i, j);
                if (d2 < sg * sg * (1.0 - 1e-8)) {
                    if (count++ == 0) *oi = i, *oj = j, *dist = sqrt(d2);
                }
            }
        return count;
    }
    int nx = nca[0], ny = nca[1], nz = nca[2];
    double wx = L[0] / nx, wy = L[1] / ny, wz = L[2] / nz;
    double hx = 0.5 * L[0], hy = 0.5 * L[1], hz = 0.5 * L[2];
    size_t ncell = (size_t)nx * (size_t)ny * (size_t)nz;
    int *head = malloc(ncell * sizeof *head);
    int *next = malloc((size_t)N * sizeof *next);
    if (!head || !next) {
        free(head);
        free(next);
        return -1;
    }
    for (size_t c = 0; c < ncell; c++) head[c] = -1;
    for (int i = 0; i < N; i++) {
        size_t c = ((size_t)cell_1d(r[i].z, hz, wz, nz) * (size_t)ny +
                    (size_t)cell_1d(r[i].y, hy, wy, ny)) * (size_t)nx +
                   (size_t)cell_1d(r[i].x, hx, wx, nx);
        next[i] = head[c];
        head[c] = i;
    }
    for (int i = 0; i < N; i++) {
        int cy = cell_1d(r[i].y, hy, wy, ny), cz = cell_1d(r[i].z, hz, wz, nz);
        for (int dy = -1; dy <= 1; dy++) {
            int y = cy + dy;
            double xs = r[i].x; /* where the partners' x lie */
            if (y < 0) y += ny, xs += delta;
            else if (y >= ny) y -= ny, xs -= delta;
            int cx = cell_1d(xs, hx, wx, nx);
            for (int dz = -1; dz <= 1; dz++) {
                int z = ((cz + dz) % nz + nz) % nz;
                for (int dx = -2; dx <= 2; dx++) {
                    int x = ((cx + dx) % nx + nx) % nx;
                    size_t c = ((size_t)z * (size_t)ny + (size_t)y) * (size_t)nx +
                               (size_t)x;
                    for (int j = head[c]; j >= 0; j = next[j]) {
                        if (j <= i) continue;
                        double d2 = le_dist2(r[i], r[j], L, delta),
                               sg = contact(diam, i, j);
                        if (d2 < sg * sg * (1.0 - 1e-8)) {
                            if (count++ == 0) *oi = i, *oj = j, *dist = sqrt(d2);
                        }
                    }
                }
            }
        }
    }
    free(head);
    free(next);
    return count;
}

/* ------------------------------------------------------------------ */

static void check_help(FILE *f)
{
    fprintf(f,
            "usage: roughgas check DIR\n\n"
            "Verifies a run directory: the checkpoint (magic, format version, "
            "checksum,\na consistent run and engine state), summary.json "
            "against the checkpoint and\ntimeseries.tsv (samples, T, theta, "
            "time, collisions), and final.xyz (the\ncheckpoint's final state, "
            "inside the box, no overlapping spheres). Prints one\nline per "
            "check; exit status 0 when every check passed, 1 otherwise.\n");
}

/* What the checks of one directory share. */
typedef struct {
    const char *dir;
    char path[4200], err[800];
    rg_run *run;                /* the checkpoint's run, or NULL */
    const rg_run_config *c;     /* its configuration */
    int done;                   /* 1: the checkpoint is the run's end */
    jv_object *js;              /* summary.json (have_js 1: parsed) */
    int have_js;
} check_ctx;

static void check_checkpoint(check_ctx *k)
{
    rgck_meta meta;
    snprintf(k->path, sizeof k->path, "%s/%s", k->dir, RGCK_FILE);
    rg_status cs = rgck_read(k->path, &k->run, &meta, k->err, sizeof k->err);
    if (cs == RG_OK) {
        k->c = rgrun_config(k->run);
        k->done = rgrun_done(k->run);
        result(1, "checkpoint", "format %u, checksum ok, N %d, %.6g of %g "
               "collisions per particle%s, written by roughgas %s",
               meta.format, k->c->p.N, rgrun_cpp(k->run),
               rgrun_cpp_total(k->run),
               k->done ? " (complete)" : " (not complete)", meta.version);
    } else {
        result(0, "checkpoint", "%s", k->err);
    }
}

static void check_summary(check_ctx *k)
{
    k->js = calloc(1, sizeof *k->js);
    snprintf(k->path, sizeof k->path, "%s/summary.json", k->dir);
    char *text = NULL;
    size_t len;
    if (!k->js) {
        result(0, "summary.json", "out of memory");
    } else if (rgd_read(k->path, 1 << 24, &text, &len, k->err,
                        sizeof k->err) != RG_OK) {
        if (k->run && !k->done)
            result(-1, "summary.json", "absent: the run is not complete "
                   "(roughgas run --resume %s)", k->dir);
        else
            result(0, "summary.json", "%s", k->err);
    } else if (jv_parse(text, len, k->js, k->err, sizeof k->err) != 0) {
        result(0, "summary.json", "not a JSON object of plain values: %s",
               k->err);
    } else {
        k->have_js = 1;
        result(1, "summary.json", "%zu keys", k->js->n);
    }
    free(text);
}

/* The parameters where summary.json js differs from the checkpoint's c,
 * appended to bad as "key a vs b; " items. */
static void summary_differences(const jv_object *js, const rg_run_config *c,
                                char *bad, size_t blen)
{
    static const char *const keys[] = {"N", "phi", "e", "beta", "kappa",
                                       "shear", "T0", "warmup",
                                       "collisions_per_particle",
                                       "sample_every"};
    const double want[] = {c->p.N, c->p.phi, c->p.e, c->p.beta,
                           c->p.kappa, c->p.shear, c->p.T0, c->warmup,
                           c->collisions, c->sample_every};
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
        double x = json_num(js, keys[k]);
        if (x != want[k])
            snprintf(bad + strlen(bad), blen - strlen(bad),
                     "%s %.17g vs %.17g; ", keys[k], x, want[k]);
    }
    uint64_t seed;
    if (json_u64(js, "seed", &seed) != 0 || seed != c->p.seed)
        snprintf(bad + strlen(bad), blen - strlen(bad), "seed; ");
    /* mu: a number, or "inf" (constant beta); a summary without the key
     * is of a constant-beta run */
    const jv_pair *mp = jv_get(js, "mu");
    double mu = mp && mp->kind == JV_STRING && strcmp(mp->text, "inf") == 0
                    ? HUGE_VAL
                    : json_num(js, "mu");
    if (mp ? mu != c->p.mu : c->p.mu < HUGE_VAL)
        snprintf(bad + strlen(bad), blen - strlen(bad), "mu; ");
    /* a mixture's table: species.NAME.* and pairs.A-B.* */
    for (int a = 0; a < c->nspecies; a++) {
        const rg_species *sp = &c->mix.sp[a];
        static const char *const sk[] = {"diameter", "mass", "kappa"};
        const double sv[] = {sp->diameter, sp->mass, sp->kappa};
        for (int k = 0; k < 3; k++) {
            char key[96];
            snprintf(key, sizeof key, "species.%s.%s", c->species_name[a],
                     sk[k]);
            if (json_num(js, key) != sv[k])
                snprintf(bad + strlen(bad), blen - strlen(bad), "%s; ", key);
        }
        for (int b = a; b < c->nspecies; b++) {
            char key[120];
            const rg_contact *ct = &c->mix.pair[a][b];
            snprintf(key, sizeof key, "pairs.%s-%s.", c->species_name[a],
                     c->species_name[b]);
            size_t kl = strlen(key);
            snprintf(key + kl, sizeof key - kl, "e");
            double e = json_num(js, key);
            snprintf(key + kl, sizeof key - kl, "beta");
            double be = json_num(js, key);
            if (e != ct->e || be != ct->beta)
                snprintf(bad + strlen(bad), blen - strlen(bad),
                         "pair %s-%s; ", c->species_name[a],
                         c->species_name[b]);
        }
    }
}

/* summary.json's parameters and counts against the checkpoint */
static void check_parameters(const check_ctx *k)
{
    char bad[400] = "";
    summary_differences(k->js, k->c, bad, sizeof bad);
    if (bad[0])
        result(0, "parameters", "summary.json differs from the "
               "checkpoint: %s", bad);
    else
        result(1, "parameters", "summary.json equals the checkpoint's");
    uint64_t nc = 0, ne = 0;
    const rg_sim *sim = rgrun_sim(k->run);
    if (!k->done) {
        result(-1, "counts", "the checkpoint is not the run's end");
    } else if (json_u64(k->js, "collisions", &nc) != 0 ||
               json_u64(k->js, "events", &ne) != 0) {
        result(0, "counts", "summary.json has no integer collisions and "
               "events");
    } else if (nc != rgs_collisions(sim) || ne != rgs_events(sim)) {
        result(0, "counts", "summary.json: %" PRIu64 " collisions, %" PRIu64
               " events; checkpoint: %" PRIu64 ", %" PRIu64,
               nc, ne, rgs_collisions(sim), rgs_events(sim));
    } else {
        result(1, "counts", "%" PRIu64 " collisions, %" PRIu64 " events, as "
               "in the checkpoint", nc, ne);
    }
}

/* timeseries.tsv, and against summary.json */
static void check_series(check_ctx *k)
{
    series ts;
    snprintf(k->path, sizeof k->path, "%s/timeseries.tsv", k->dir);
    if (read_series(k->path, &ts, k->err, sizeof k->err) != 0) {
        if (k->run && !k->done)
            result(-1, "timeseries.tsv", "absent: the run is not complete");
        else
            result(0, "timeseries.tsv", "%s", k->err);
        return;
    }
    if (ts.bad_line || ts.rows == 0) {
        result(0, "timeseries.tsv", ts.rows ? "line %d is not 12 numbers"
                                            : "no data rows%.0d",
               ts.bad_line);
        return;
    }
    result(1, "timeseries.tsv", "%zu rows, %zu measured", ts.rows,
           ts.measured);
    if (!k->have_js) return;
    const jv_object *js = k->js;
    uint64_t ns = 0;
    if (json_u64(js, "samples", &ns) != 0 || ns != ts.measured)
        result(0, "samples", "summary.json says %" PRIu64 ", timeseries.tsv "
               "has %zu measured rows", ns, ts.measured);
    else
        result(1, "samples", "%zu measured samples in both", ts.measured);
    /* the columns hold 10 significant digits: their means agree with
       the summary's full-precision values to about 1e-10 */
    struct {
        const char *name;
        double sum;
        size_t n;
    } col[2] = {{"T", ts.T_sum, ts.T_n}, {"theta", ts.theta_sum, ts.theta_n}};
    for (int j = 0; j < 2; j++) {
        double s = json_num(js, col[j].name);
        double m = col[j].n ? col[j].sum / (double)col[j].n : (double)NAN;
        int ok = (isnan(s) && isnan(m)) ||
                 fabs(s - m) <= 1e-8 * fabs(s) + 1e-300;
        result(ok, col[j].name, "summary %.12g, mean of %zu measured rows "
               "%.12g", s, col[j].n, m);
    }
    double t = json_num(js, "time"), dt = ts.t_last - ts.t_first;
    result(fabs(t - dt) <= 1e-8 * fabs(ts.t_last) + 1e-12, "time",
           "summary %.12g, measured rows span %.12g", t, dt);
    if (k->run) {
        double cpp = 2.0 * (double)rgs_collisions(rgrun_sim(k->run)) /
                     k->c->p.N;
        if (k->done)
            result(fabs(ts.cpp_last - cpp) <= 1e-7 * cpp, "last sample",
                   "at %.8g collisions per particle, the checkpoint at "
                   "%.8g",
                   ts.cpp_last, cpp);
    }
}

static void check_in_box(const rgx_config *x)
{
    int outside = -1, axis = 0;
    for (int i = 0; i < x->N && outside < 0; i++) {
        double q[3] = {x->r[i].x, x->r[i].y, x->r[i].z};
        for (int k = 0; k < 3; k++) {
            double h = 0.5 * x->box[k], tol = 1e-9 * x->box[k] + 1e-12;
            if (q[k] < -h - tol || q[k] >= h + tol) outside = i, axis = k;
        }
    }
    if (outside >= 0)
        result(0, "in the box", "particle %d lies outside [-%.6g, %.6g) in %c",
               outside, 0.5 * x->box[axis], 0.5 * x->box[axis], "xyz"[axis]);
    else
        result(1, "in the box", "every particle within [-L/2, L/2)");
}

/* no two spheres of final.xyz x closer than contact, at shear offset
 * delta */
static void check_overlaps(const check_ctx *k, const rgx_config *x,
                           double delta)
{
    int oi = -1, oj = -1;
    double od = 0;
    /* a mixture's diameters: the run's species of each id */
    double *diam = NULL;
    int mixed = k->run ? rgs_mixture(rgrun_sim(k->run)) != NULL
                       : x->nkind > 1 || x->kind_radius[0] != 0.5;
    if (k->run && mixed && x->N == k->c->p.N) {
        diam = malloc((size_t)x->N * sizeof *diam);
        for (int i = 0; diam && i < x->N; i++)
            diam[i] = rgs_diameter(rgrun_sim(k->run), i);
    } else if (!k->run && mixed) { /* no checkpoint: the file's radii */
        diam = malloc((size_t)x->N * sizeof *diam);
        for (int i = 0; diam && i < x->N; i++)
            diam[i] = 2.0 * x->kind_radius[x->kind[i]];
    }
    long nov = overlaps(x->N, x->r, diam, x->box, delta, &oi, &oj, &od);
    free(diam);
    if (nov < 0)
        result(0, "no overlaps", "out of memory");
    else if (nov > 0)
        result(0, "no overlaps", "%ld overlapping pairs, e.g. %d and %d at "
               "distance %.12g", nov, oi, oj, od);
    else
        result(1, "no overlaps", "no two spheres closer than %s - 1e-8 "
               "(shear offset %.6g)",
               mixed ? "(d_i + d_j) / 2" : "1",
               delta);
}

/* the engine's own validation, at the file's shear offset (x folded into
 * the run's box) */
static void check_engine_accepts(check_ctx *k, rgx_config *x, double delta)
{
    rg_params p = k->c->p;
    /* moving bumps where the file has them (as --from takes them) */
    if (!isnan(x->wall_bump_shift)) p.wall_bump_shift = x->wall_bump_shift;
    rg_sim *s = NULL;
    double L[3];
    rgs_box_cells(rgrun_sim(k->run), L);
    rgx_fold(x, L);
    rg_vec3 *zero = calloc((size_t)x->N, sizeof *zero);
    double d0 = p.shear > 0.0 && delta < x->box[0] ? delta : 0.0;
    rg_status st = x->N == p.N && zero
                       ? rgs_create_state_at(&p, d0, x->r, x->v ? x->v : zero,
                                             x->w ? x->w : zero, &s, k->err,
                                             sizeof k->err)
                       : RG_ERR_PARAM;
    if (x->N != p.N)
        snprintf(k->err, sizeof k->err, "N %d, the run's %d", x->N, p.N);
    result(st == RG_OK, "engine accepts", "%s",
           st == RG_OK ? "rgs_create_state_at takes the configuration"
                       : k->err);
    rgs_destroy(s);
    free(zero);
}

/* final.xyz x is the complete run's end state */
static void check_final_state(const check_ctx *k, const rgx_config *x)
{
    size_t n = (size_t)x->N;
    double L = x->box[0];
    rg_vec3 *r = malloc(n * sizeof *r), *v = malloc(n * sizeof *v);
    if (r && v) {
        rgrun_state(k->run, r, v, NULL, NULL);
        double dr = 0, dv = 0;
        for (size_t i = 0; i < n; i++) {
            double a = fabs(r[i].x - x->r[i].x) + fabs(r[i].y - x->r[i].y) +
                       fabs(r[i].z - x->r[i].z);
            /* folded coordinates differ by L */
            if (a > 0.5 * L) a = fabs(a - L);
            if (a > dr) dr = a;
            if (x->v) {
                double b = fabs(v[i].x - x->v[i].x) +
                           fabs(v[i].y - x->v[i].y) +
                           fabs(v[i].z - x->v[i].z);
                if (b > dv) dv = b;
            }
        }
        result(dr <= 1e-9 * L && dv <= 1e-9 * (1 + dv), "final state",
               "final.xyz is the checkpoint's end state (largest "
               "difference %.3g in position, %.3g in velocity)",
               dr, dv);
    }
    free(r);
    free(v);
}

static void check_final(check_ctx *k)
{
    snprintf(k->path, sizeof k->path, "%s/final.xyz", k->dir);
    char *text = NULL;
    size_t len;
    rgx_config x;
    memset(&x, 0, sizeof x);
    if (rgd_read(k->path, (size_t)1 << 36, &text, &len, k->err,
                 sizeof k->err) != RG_OK) {
        if (k->run && !k->done)
            result(-1, "final.xyz", "absent: the run is not complete");
        else
            result(0, "final.xyz", "%s", k->err);
    } else if (rgx_parse(text, len, &x, k->err, sizeof k->err) != 0) {
        result(0, "final.xyz", "%s", k->err);
    } else {
        result(1, "final.xyz", "%d particles in a box of sides %.10g %.10g "
               "%.10g", x.N, x.box[0], x.box[1], x.box[2]);
        check_in_box(&x);
        double delta = isnan(x.shear_offset) ? 0.0 : x.shear_offset;
        if (!(delta >= 0 && delta <= x.box[0])) delta = 0.0;
        check_overlaps(k, &x, delta);
        if (k->run) check_engine_accepts(k, &x, delta);
        if (k->run && k->done && x.N == k->c->p.N) check_final_state(k, &x);
    }
    rgx_free(&x);
    free(text);
}

int cmd_check(int argc, char **argv)
{
    if (argc >= 1 && (strcmp(argv[0], "--help") == 0 || strcmp(argv[0], "-h") == 0)) {
        check_help(stdout);
        return 0;
    }
    if (argc != 1 || argv[0][0] == '-') {
        cli_error("usage: roughgas check DIR (see roughgas check --help)");
        return 2;
    }
    check_ctx k;
    memset(&k, 0, sizeof k);
    k.dir = argv[0];
    struct stat sb;
    if (stat(k.dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        cli_error("check: %s is not a directory", k.dir);
        return 2;
    }
    nfail = nok = 0;
    check_checkpoint(&k);
    check_summary(&k);
    if (k.have_js && k.run) check_parameters(&k);
    check_series(&k);
    check_final(&k);
    if (k.js) jv_free(k.js);
    free(k.js);
    rgrun_destroy(k.run);
    printf("%d checks passed, %d failed\n", nok, nfail);
    return nfail ? 1 : 0;
}

/*
 * paperdata.c - the measurements of a paper directory, read (see
 * paperdata.h).
 */
#include "paperdata.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "durable.h"

#define MAX_TABLE ((size_t)256 << 20) /* bytes of table.tsv */
#define MAX_DATA ((size_t)64 << 20)   /* bytes of a run's data file */

rg_status rgpd_open(rgpd *d, const char *out, const rgp_cfg *c, char *err,
                    size_t len)
{
    char path[RGD_PATH];
    memset(d, 0, sizeof *d);
    d->out = out;
    d->c = c;
    snprintf(path, sizeof path, "%s/table.tsv", out);
    rg_status st = rgtsv_read(path, MAX_TABLE, RGTSV_TABS, &d->t, err, len);
    if (st != RG_OK) return st;
    if (rgtsv_col(&d->t, "point") != 0) {
        snprintf(err, len, "%.300s: the first column is not 'point' (not a "
                           "roughgas collect table)",
                 path);
        rgtsv_free(&d->t);
        return RG_ERR_FORMAT;
    }
    return RG_OK;
}

void rgpd_close(rgpd *d) { rgtsv_free(&d->t); }

int rgpd_find_e(const rgp_cfg *c, const char *e)
{
    for (int i = 0; i < c->ne; i++)
        if (strcmp(c->e[i], e) == 0) return i;
    return -1;
}

int rgpd_find_beta(const rgp_cfg *c, const char *b)
{
    for (int i = 0; i < c->nbeta; i++)
        if (strcmp(c->beta[i], b) == 0) return i;
    return -1;
}

void rgpd_name(const rgpd *d, long N, int ie, int ib, char *buf, size_t len)
{
    rgp_point_name(N, d->c->e[ie], ib < 0 ? "0" : d->c->beta[ib], buf, len);
}

double rgpd_val_at(const rgpd *d, const char *point, const char *key)
{
    return rgtsv_num(rgtsv_lookup(&d->t, point, key));
}

double rgpd_val(const rgpd *d, long N, int ie, int ib, const char *key)
{
    char p[256];
    rgpd_name(d, N, ie, ib, p, sizeof p);
    return rgpd_val_at(d, p, key);
}

int rgpd_steady_at(const rgpd *d, const char *p)
{
    const char *s = rgtsv_lookup(&d->t, p, "steady");
    return !s ? -1 : strcmp(s, "true") == 0 ? 1 : strcmp(s, "false") == 0 ? 0 : -1;
}

int rgpd_steady(const rgpd *d, long N, int ie, int ib)
{
    char p[256];
    rgpd_name(d, N, ie, ib, p, sizeof p);
    return rgpd_steady_at(d, p);
}

/* The whole of a data file of the point named p, or NULL. */
static char *run_file_at(const rgpd *d, const char *p, const char *name)
{
    char path[RGD_PATH], err[64], *text = NULL;
    size_t n;
    snprintf(path, sizeof path, "%s/runs/%s/%s", d->out, p, name);
    return rgd_read(path, MAX_DATA, &text, &n, err, sizeof err) == RG_OK
               ? text
               : NULL;
}

/* The whole of a data file of point (N, ie, ib), or NULL. */
static char *run_file(const rgpd *d, long N, int ie, int ib, const char *name)
{
    char p[256];
    rgpd_name(d, N, ie, ib, p, sizeof p);
    return run_file_at(d, p, name);
}

/* The next line at *p (its newline removed), or NULL at the end; the
 * lines are those fgets would give. */
static char *next_line(char **p)
{
    char *s = *p;
    if (!s || !*s) return NULL;
    char *nl = strchr(s, '\n');
    if (nl) {
        *nl = '\0';
        *p = nl + 1;
    } else {
        *p = s + strlen(s);
    }
    return s;
}

double rgpd_corr_mean(const rgpd *d, long N, int ie, int ib, int col,
                      double rlo, double rhi)
{
    char p[256];
    rgpd_name(d, N, ie, ib, p, sizeof p);
    return rgpd_corr_mean_at(d, p, col, rlo, rhi);
}

double rgpd_corr_mean_at(const rgpd *d, const char *point, int col,
                         double rlo, double rhi)
{
    char *text = run_file_at(d, point, "corr.tsv");
    if (!text) return NAN;
    double s = 0;
    int n = 0;
    char *p = text, *line;
    while ((line = next_line(&p)) != NULL) {
        if (line[0] == '#') continue;
        double v[16];
        char *q = line;
        int k = 0;
        for (; k < 16; k++) {
            char *e;
            v[k] = strtod(q, &e);
            if (e == q) break;
            q = e;
        }
        if (k <= col || !(v[0] >= rlo && v[0] < rhi) || !isfinite(v[col]))
            continue;
        s += v[col];
        n++;
    }
    free(text);
    return n ? s / n : (double)NAN;
}

void rgpd_phi_spread(const rgpd *d, long N, int ie, double lo, double hi,
                     double *frac, double *sd)
{
    *frac = *sd = NAN;
    char *text = run_file(d, N, ie, -1, "hist_phi.tsv");
    if (!text) return;
    double in = 0, all = 0, s1 = 0, s2 = 0;
    char *p = text, *line;
    while ((line = next_line(&p)) != NULL) {
        double x, dens, cnt;
        if (line[0] == '#' || sscanf(line, "%lf %lf %lf", &x, &dens, &cnt) != 3)
            continue;
        all += cnt;
        s1 += cnt * x;
        s2 += cnt * x * x;
        if (x >= lo && x <= hi) in += cnt;
    }
    free(text);
    if (all > 0) {
        *frac = in / all;
        double m = s1 / all;
        *sd = sqrt(fmax(0, s2 / all - m * m));
    }
}

void rgpd_vdf_asym(const rgpd *d, long N, int ie, int ib, const char *file,
                   int idx, double xmax, double *D, double *Derr,
                   double *chi2n)
{
    *D = *Derr = *chi2n = NAN;
    char *text = run_file(d, N, ie, ib, file);
    if (!text) return;
    enum { MAXB = 512 };
    double xs[MAXB], P[MAXB], E[MAXB];
    int n = 0, blank = 0, prev_blank = 0;
    char *p = text, *line;
    while ((line = next_line(&p)) != NULL) {
        if (line[0] == '\0') {
            if (!prev_blank) blank++;
            prev_blank = 1;
            continue;
        }
        prev_blank = 0;
        double x, pp, er;
        if (line[0] == '#' || blank != idx ||
            sscanf(line, "%lf %lf %lf", &x, &pp, &er) != 3 || n == MAXB)
            continue;
        xs[n] = x;
        P[n] = pp;
        E[n] = er;
        n++;
    }
    free(text);
    double sd = 0, se = 0, sc = 0;
    int np = 0;
    for (int i = 0; i < n; i++) {
        if (!(xs[i] > 0 && xs[i] < xmax)) continue;
        for (int j = 0; j < n; j++)
            if (fabs(xs[j] + xs[i]) < 1e-6 * (1 + fabs(xs[i]))) {
                double diff = P[j] - P[i], v = E[i] * E[i] + E[j] * E[j];
                if (!(v > 0)) break;
                sd += diff;
                se += v;
                sc += diff * diff / v;
                np++;
                break;
            }
    }
    if (np > 0) {
        *D = sd / np;
        *Derr = sqrt(se) / np;
        *chi2n = sc / np;
    }
}

/*
 * cli_report.c - the report of `roughgas paper` (report.md and report.html)
 * and `roughgas report DIR`, which writes it again.
 *
 * Every number in the report is read from the paper directory (table.tsv,
 * the runs' corr.tsv and hist_phi.tsv) and every verdict is computed from
 * those numbers and their error bars by the rules stated in the report
 * itself; nothing is tuned toward the paper's values. Both files are written
 * together, each under a temporary name renamed into place.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "analysis.h"
#include "cli.h"
#include "version.h"
#include "cli_paper.h"
#include "collide.h"
#include "output.h"
#include "rng.h"
#include "run.h"

/* ---------------------------------------------------------------------- */
/* table.tsv                                                              */

typedef struct {
    char *text;   /* the file, cut into fields in place */
    int ncol, nrow;
    char **head;  /* [ncol] */
    char **cell;  /* [nrow * ncol], NULL where a row is short */
} tsv;

static void tsv_free(tsv *t)
{
    free(t->text);
    free(t->head);
    free(t->cell);
    memset(t, 0, sizeof *t);
}

static int tsv_read(const char *path, tsv *t, char *err, size_t len)
{
    memset(t, 0, sizeof *t);
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, len, "%.300s: %s", path, strerror(errno));
        return -1;
    }
    size_t cap = 1 << 16, n = 0;
    t->text = malloc(cap);
    for (size_t k; t->text && (k = fread(t->text + n, 1, cap - n - 1, f)) > 0;) {
        n += k;
        if (n + 1 == cap) {
            char *x = cap < ((size_t)1 << 28) ? realloc(t->text, cap *= 2) : NULL;
            if (!x) {
                free(t->text);
                t->text = NULL;
            }
            t->text = x;
        }
    }
    fclose(f);
    if (!t->text) {
        snprintf(err, len, "%.300s: out of memory or larger than 256 MiB",
                 path);
        return -1;
    }
    t->text[n] = '\0';
    /* lines */
    int nline = 0;
    for (size_t i = 0; i < n; i++) nline += t->text[i] == '\n';
    char **lines = calloc((size_t)nline + 2, sizeof *lines);
    if (!lines) {
        tsv_free(t);
        snprintf(err, len, "out of memory");
        return -1;
    }
    int nl = 0;
    for (char *p = t->text; *p;) {
        char *e = strchr(p, '\n');
        if (e) *e = '\0';
        if (*p && *p != '#') lines[nl++] = p;
        if (!e) break;
        p = e + 1;
    }
    if (nl < 1) {
        free(lines);
        tsv_free(t);
        snprintf(err, len, "%.300s: empty", path);
        return -1;
    }
    t->ncol = 1;
    for (char *p = lines[0]; *p; p++) t->ncol += *p == '\t';
    t->nrow = nl - 1;
    t->head = calloc((size_t)t->ncol, sizeof *t->head);
    t->cell = calloc((size_t)t->nrow * (size_t)t->ncol + 1, sizeof *t->cell);
    if (!t->head || !t->cell) {
        free(lines);
        tsv_free(t);
        snprintf(err, len, "out of memory");
        return -1;
    }
    for (int l = 0; l < nl; l++) {
        char **dst = l == 0 ? t->head : t->cell + (size_t)(l - 1) * (size_t)t->ncol;
        char *p = lines[l];
        for (int k = 0; k < t->ncol && p; k++) {
            dst[k] = p;
            p = strchr(p, '\t');
            if (p) *p++ = '\0';
        }
    }
    free(lines);
    return 0;
}

static int tsv_col(const tsv *t, const char *name)
{
    for (int k = 0; k < t->ncol; k++)
        if (strcmp(t->head[k], name) == 0) return k;
    return -1;
}

static const char *tsv_text(const tsv *t, const char *point, const char *key)
{
    int k = tsv_col(t, key);
    if (k < 0) return NULL;
    for (int r = 0; r < t->nrow; r++) {
        char **row = t->cell + (size_t)r * (size_t)t->ncol;
        if (row[0] && strcmp(row[0], point) == 0) return row[k];
    }
    return NULL;
}

/* ---------------------------------------------------------------------- */
/* the data of the paper directory                                        */

typedef struct {
    const char *out;
    const paper_cfg *c;
    tsv t;
} paper_data;

static void pname(const paper_data *d, long N, int ie, int ib, char *buf,
                  size_t len)
{
    paper_point_name(N, d->c->e[ie], ib < 0 ? "0" : d->c->beta[ib], buf, len);
}

/* A summary value of point (N, e index, beta index; -1: beta 0), NaN when
 * the point or the key is missing or not a number. */
static double val(const paper_data *d, long N, int ie, int ib, const char *key)
{
    char p[256];
    pname(d, N, ie, ib, p, sizeof p);
    const char *s = tsv_text(&d->t, p, key);
    double x;
    return s && cli_parse_double(s, &x) == 0 ? x : (double)NAN;
}

/* 1 steady, 0 not, -1 unknown */
static int steady_of(const paper_data *d, long N, int ie, int ib)
{
    char p[256];
    pname(d, N, ie, ib, p, sizeof p);
    const char *s = tsv_text(&d->t, p, "steady");
    return !s ? -1 : strcmp(s, "true") == 0 ? 1 : strcmp(s, "false") == 0 ? 0 : -1;
}

static int find_e(const paper_cfg *c, const char *e)
{
    for (int i = 0; i < c->ne; i++)
        if (strcmp(c->e[i], e) == 0) return i;
    return -1;
}

static int find_beta(const paper_cfg *c, const char *b)
{
    for (int i = 0; i < c->nbeta; i++)
        if (strcmp(c->beta[i], b) == 0) return i;
    return -1;
}

static double num(const char *s)
{
    double x;
    return cli_parse_double(s, &x) == 0 ? x : (double)NAN;
}

/* A data file of point (N, e index, beta index) opened for reading, or
 * NULL. */
static FILE *run_file(const paper_data *d, long N, int ie, int ib,
                      const char *name)
{
    char p[256], path[4400];
    pname(d, N, ie, ib, p, sizeof p);
    snprintf(path, sizeof path, "%s/runs/%s/%s", d->out, p, name);
    return fopen(path, "r");
}

/* Mean of column col of a run's corr.tsv over bins with centre in
 * [rlo, rhi) (NaN entries skipped). */
static double corr_mean(const paper_data *d, long N, int ie, int ib, int col,
                        double rlo, double rhi)
{
    char line[1024];
    FILE *f = run_file(d, N, ie, ib, "corr.tsv");
    if (!f) return NAN;
    double s = 0;
    int n = 0;
    while (fgets(line, sizeof line, f)) {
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
    fclose(f);
    return n ? s / n : (double)NAN;
}

/* From a run's hist_phi.tsv: the fraction of cells with a local volume
 * fraction in [lo, hi], and the standard deviation of the distribution. */
static void phi_spread(const paper_data *d, long N, int ie, double lo,
                       double hi, double *frac, double *sd)
{
    char line[512];
    *frac = *sd = NAN;
    FILE *f = run_file(d, N, ie, -1, "hist_phi.tsv");
    if (!f) return;
    double in = 0, all = 0, s1 = 0, s2 = 0;
    while (fgets(line, sizeof line, f)) {
        double x, dens, cnt;
        if (line[0] == '#' || sscanf(line, "%lf %lf %lf", &x, &dens, &cnt) != 3)
            continue;
        all += cnt;
        s1 += cnt * x;
        s2 += cnt * x * x;
        if (x >= lo && x <= hi) in += cnt;
    }
    fclose(f);
    if (all > 0) {
        *frac = in / all;
        double m = s1 / all;
        *sd = sqrt(fmax(0, s2 / all - m * m));
    }
}

/* Asymmetry of the low-velocity part of one VDF component (gnuplot index
 * idx of a run's vdf file): over the bin pairs x, -x with 0 < x < xmax, the
 * mean of P(-x) - P(x) with its error, and chi^2 per pair of the
 * differences (about 1 for a symmetric distribution). */
static void vdf_asym(const paper_data *d, long N, int ie, int ib,
                     const char *file, int idx, double xmax, double *D,
                     double *Derr, double *chi2n)
{
    char line[512];
    *D = *Derr = *chi2n = NAN;
    FILE *f = run_file(d, N, ie, ib, file);
    if (!f) return;
    enum { MAXB = 512 };
    double xs[MAXB], P[MAXB], E[MAXB];
    int n = 0, blank = 0, prev_blank = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '\n') {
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
    fclose(f);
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

/* ---------------------------------------------------------------------- */
/* the two files at once                                                  */

typedef struct {
    rgd_file md, html;
    int in_list;
} rep;

static void html_esc(FILE *f, const char *s)
{
    for (; *s; s++) {
        if (*s == '<') fputs("&lt;", f);
        else if (*s == '>') fputs("&gt;", f);
        else if (*s == '&') fputs("&amp;", f);
        else fputc(*s, f);
    }
}

static void rep_end_list(rep *r)
{
    if (r->in_list) {
        fputs("\n", r->md.f);
        fputs("</ul>\n", r->html.f);
        r->in_list = 0;
    }
}

static void rep_h(rep *r, int level, const char *text)
{
    rep_end_list(r);
    for (int i = 0; i < level; i++) fputc('#', r->md.f);
    fprintf(r->md.f, " %s\n\n", text);
    fprintf(r->html.f, "<h%d>", level);
    html_esc(r->html.f, text);
    fprintf(r->html.f, "</h%d>\n", level);
}

/* A paragraph (li = 0) or a list item (li = 1) of printf-formatted text. */
static void rep_vtext(rep *r, int li, const char *fmt, va_list ap)
{
    char buf[8192];
    vsnprintf(buf, sizeof buf, fmt, ap);
    if (!li) {
        rep_end_list(r);
    } else if (!r->in_list) {
        fputs("<ul>\n", r->html.f);
        r->in_list = 1;
    }
    fprintf(r->md.f, li ? "- %s\n" : "%s\n\n", buf);
    fputs(li ? "<li>" : "<p>", r->html.f);
    html_esc(r->html.f, buf);
    fputs(li ? "</li>\n" : "</p>\n", r->html.f);
}

static void rep_p(rep *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void rep_p(rep *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    rep_vtext(r, 0, fmt, ap);
    va_end(ap);
}

static void rep_li(rep *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void rep_li(rep *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    rep_vtext(r, 1, fmt, ap);
    va_end(ap);
}

static void rep_code(rep *r, const char *text)
{
    rep_end_list(r);
    fprintf(r->md.f, "    %s\n\n", text);
    fputs("<pre>", r->html.f);
    html_esc(r->html.f, text);
    fputs("</pre>\n", r->html.f);
}

static void rep_row(rep *r, int head, int n, const char *const *cells)
{
    rep_end_list(r);
    fputs("|", r->md.f);
    for (int k = 0; k < n; k++) fprintf(r->md.f, " %s |", cells[k]);
    fputs("\n", r->md.f);
    if (head) {
        fputs("|", r->md.f);
        for (int k = 0; k < n; k++) fputs("---|", r->md.f);
        fputs("\n", r->md.f);
        fputs("<table>\n", r->html.f);
    }
    fputs("<tr>", r->html.f);
    for (int k = 0; k < n; k++) {
        fputs(head ? "<th>" : "<td>", r->html.f);
        html_esc(r->html.f, cells[k]);
        fputs(head ? "</th>" : "</td>", r->html.f);
    }
    fputs("</tr>\n", r->html.f);
}

static void rep_table_end(rep *r)
{
    fputs("\n", r->md.f);
    fputs("</table>\n", r->html.f);
}

static void rep_img(rep *r, const char *src, const char *caption)
{
    rep_end_list(r);
    fprintf(r->md.f, "![%s](%s)\n\n*%s*\n\n", caption, src, caption);
    fprintf(r->html.f, "<figure><img src=\"%s\" alt=\"", src);
    html_esc(r->html.f, caption);
    fputs("\" style=\"max-width:100%\"><figcaption>", r->html.f);
    html_esc(r->html.f, caption);
    fputs("</figcaption></figure>\n", r->html.f);
}

/* x +- err with two significant digits of the error. */
static const char *pm(char *buf, size_t len, double x, double err)
{
    if (!isfinite(x)) {
        snprintf(buf, len, "n/a");
    } else if (isfinite(err) && err > 0) {
        int dig = 1 - (int)floor(log10(err));
        if (dig < 0) dig = 0;
        if (dig > 8) dig = 8;
        snprintf(buf, len, "%.*f ± %.*f", dig, x, dig, err);
    } else {
        snprintf(buf, len, "%.4g", x);
    }
    return buf;
}

/* ---------------------------------------------------------------------- */
/* the claims                                                             */

/* theta/(theta+T) from theta/T and its error */
static double frac_of(double r) { return r / (1 + r); }
static double frac_err(double r, double er) { return er / ((1 + r) * (1 + r)); }

static void claim_row(rep *r, const char *claim, const char *paper,
                      const char *ours, const char *verdict)
{
    const char *cells[4] = {claim, paper, ours, verdict};
    rep_row(r, 0, 4, cells);
}

/* Number of sigmas between x and ref. */
static double zscore(double x, double err, double ref)
{
    return err > 0 ? (x - ref) / err : (double)NAN;
}

/* The null hypothesis of "Gaussian VDFs" as the paper measures them: an
 * ideal gas (uniform positions, Gaussian velocities of widths sv around the
 * shear profile, Gaussian spins of width sw) of the same N and box, nconf
 * configurations, through the same cell-wise observer. Cell means over
 * about ten particles make C a mixture of Gaussians of widths
 * sigma (1 - 1/n)^(1/2) over the occupancies n, and the shear profile
 * inside a cell adds to C_x; so a Gaussian gas does not give exactly
 * alpha = 2 and flatness 3 here, and measured values are compared with
 * this. 0, or -1. */
static int gaussian_reference(const paper_cfg *c, size_t nconf, rg_vec3 sv,
                              double sw, rgco_summary *out)
{
    int N = (int)c->N;
    double L = rgs_box_side(N, 0.01);
    rgco_config cc;
    rgrun_cells_config(N, &cc);
    cc.corr_every = 0;
    rgco *o = NULL;
    char err[256];
    if (rgco_create(&cc, N, L, 1.0, c->kappa, nconf, &o, err, sizeof err))
        return -1;
    rg_vec3 *x = malloc(3 * (size_t)N * sizeof *x);
    int rc = x ? 0 : -1;
    rg_rng g;
    rgrng_seed(&g, 20080101);
    for (size_t k = 0; k < nconf && rc == 0; k++) {
        rg_vec3 *pos = x, *v = x + N, *w = x + 2 * N;
        for (int i = 0; i < N; i++) {
            pos[i] = rgv_make((rgrng_uniform(&g) - 0.5) * L,
                              (rgrng_uniform(&g) - 0.5) * L,
                              (rgrng_uniform(&g) - 0.5) * L);
            v[i] = rgv_make(sv.x * rgrng_normal(&g) + pos[i].y,
                            sv.y * rgrng_normal(&g), sv.z * rgrng_normal(&g));
            w[i] = rgv_make(sw * rgrng_normal(&g), sw * rgrng_normal(&g),
                            sw * rgrng_normal(&g) - 0.5);
        }
        rc = rgco_add(o, pos, v, w, 0.0, (double)k, err, sizeof err);
    }
    if (rc == 0) rgco_result(o, out);
    free(x);
    rgco_destroy(o);
    return rc;
}

static void claims(rep *r, const paper_data *d)
{
    const paper_cfg *c = d->c;
    const long N = c->N;
    char ours[1024], verdict[1024], a[64], b[64];
    int e1 = find_e(c, "1"), e099 = find_e(c, "0.99"), e05 = find_e(c, "0.5");
    int bm = find_beta(c, "-0.999"), bp = find_beta(c, "1");
    const char *head[4] = {"claim of the paper", "paper", "roughgas",
                           "verdict"};
    rep_h(r, 2, "Claims of the paper beside our measurements");
    rep_p(r, "Rules for the verdicts: a value \"about X\" agrees when it is "
             "within 0.005 + 2 sigma of X; a difference or a trend counts "
             "when it exceeds 3 sigma (2 sigma for a step between neighbouring "
             "points); errors are one standard error from independent blocks "
             "of each run (cell-wise Lambda, temperatures) or from the "
             "scatter of the tail fits of %d independent blocks (alpha). "
             "Runs of %g + %g collisions per particle at N = %ld.",
          8, c->warmup, c->collisions, N);
    rep_row(r, 1, 4, head);

    /* 1. Lambda at e = 0.5, beta = 0 */
    if (e05 >= 0) {
        double x = val(d, N, e05, -1, "Lambda_cell"),
               ex = val(d, N, e05, -1, "Lambda_cell_err");
        int ok = fabs(x - 0.26) <= 0.005 + 2 * ex;
        snprintf(ours, sizeof ours, "%s", pm(a, sizeof a, x, ex));
        snprintf(verdict, sizeof verdict,
                 ok ? "agrees (%+.4f from 0.26)"
                    : "disagrees: %+.4f from 0.26 (%.1f sigma)",
                 x - 0.26, fabs(zscore(x, ex, 0.26)));
        claim_row(r, "⟨Λ⟩ at e = 0.5, β = 0 (Fig. 1a)", "about 0.26", ours,
                  verdict);
    }
    /* 2. Lambda at e = 1, beta = 0 differs from 1/3 */
    if (e1 >= 0) {
        double x = val(d, N, e1, -1, "Lambda_cell"),
               ex = val(d, N, e1, -1, "Lambda_cell_err");
        double z = zscore(x, ex, 1.0 / 3);
        snprintf(ours, sizeof ours, "%s", pm(a, sizeof a, x, ex));
        snprintf(verdict, sizeof verdict,
                 fabs(z) > 3 ? "confirmed: %+.4f from 1/3 (%.0f sigma)"
                             : "not resolved: %+.4f from 1/3 (%.1f sigma)",
                 x - 1.0 / 3, fabs(z));
        claim_row(r, "⟨Λ⟩ at e = 1, β = 0 differs from 1/3 (Fig. 1a)",
                  "below 1/3", ours, verdict);
    }
    /* 3. monotonic on each side of an extreme near beta = 0 */
    {
        char list[2048] = "";
        int all_ok = 1, nchk = 0;
        for (int ie = 0; ie < c->ne; ie++) {
            double dev[PAPER_MAX_BETA], er[PAPER_MAX_BETA];
            int kmax = -1;
            for (int k = 0; k < c->nbeta; k++) {
                dev[k] = fabs(val(d, N, ie, k, "Lambda_cell") - 1.0 / 3);
                er[k] = val(d, N, ie, k, "Lambda_cell_err");
                if (isfinite(dev[k]) && (kmax < 0 || dev[k] > dev[kmax]))
                    kmax = k;
            }
            if (kmax < 0) continue;
            int viol = 0;
            for (int k = 0; k + 1 < c->nbeta; k++) {
                double s = 2 * hypot(er[k], er[k + 1]);
                double step = dev[k + 1] - dev[k];
                if (k < kmax && step < -s) viol++;
                if (k >= kmax && step > s) viol++;
            }
            double bstar = num(c->beta[kmax]);
            int ok = viol == 0 && fabs(bstar) <= 0.25;
            all_ok &= ok;
            nchk++;
            snprintf(list + strlen(list), sizeof list - strlen(list),
                     "%se %s: extreme at β = %s, %d step%s against", 
                     strlen(list) ? "; " : "", c->e[ie], c->beta[kmax], viol,
                     viol == 1 ? "" : "s");
        }
        if (nchk)
            claim_row(r,
                      "⟨Λ⟩(β): strongest correlation near β = 0, monotonic "
                      "towards β = ±1 for every e (Fig. 1b)",
                      "yes", list,
                      all_ok ? "confirmed for every e"
                             : "not for every e (see the steps against)");
    }
    /* 3b. e = 1 and 0.99 overlap */
    if (e1 >= 0 && e099 >= 0) {
        double zmax = 0, dmax = 0;
        for (int k = 0; k < c->nbeta; k++) {
            double x1 = val(d, N, e1, k, "Lambda_cell"),
                   x2 = val(d, N, e099, k, "Lambda_cell");
            double s = hypot(val(d, N, e1, k, "Lambda_cell_err"),
                             val(d, N, e099, k, "Lambda_cell_err"));
            if (!isfinite(x1 - x2) || !(s > 0)) continue;
            if (fabs(x1 - x2) / s > zmax) {
                zmax = fabs(x1 - x2) / s;
                dmax = x1 - x2;
            }
        }
        snprintf(ours, sizeof ours,
                 "largest difference over β: %+.4f (%.1f sigma)", dmax, zmax);
        claim_row(r, "⟨Λ⟩(β) of e = 1 and e = 0.99 almost overlap (Fig. 1b)",
                  "almost overlap", ours,
                  fabs(dmax) <= 0.01 ? "confirmed (within 0.01)"
                                     : "not confirmed (more than 0.01 apart)");
    }
    /* 3c. N = Nlo, Nhi at beta = 0 */
    {
        double zmax = 0, dmax = 0;
        for (int ie = 0; ie < c->ne; ie++)
            for (int s = 0; s < 2; s++) {
                long M = s ? c->Nhi : c->Nlo;
                double x = val(d, M, ie, -1, "Lambda_cell"),
                       x0 = val(d, N, ie, -1, "Lambda_cell");
                double er = hypot(val(d, M, ie, -1, "Lambda_cell_err"),
                                  val(d, N, ie, -1, "Lambda_cell_err"));
                if (isfinite(x - x0) && er > 0 && fabs(x - x0) / er >= zmax) {
                    zmax = fabs(x - x0) / er;
                    dmax = x - x0;
                }
            }
        snprintf(ours, sizeof ours,
                 "largest change from N = %ld to %ld or %ld: %+.4f (%.1f "
                 "sigma)",
                 N, c->Nlo, c->Nhi, dmax, zmax);
        claim_row(r, "⟨Λ⟩ at β = 0 the same for N/2 and 2N (Fig. 1b)",
                  "robust", ours,
                  fabs(dmax) <= 0.01 ? "confirmed (within 0.01)"
                                     : "size-dependent by more than 0.01");
    }
    /* 4. theta/(theta+T) against theory */
    {
        double dmax = 0, rel_sum = 0;
        int n = 0;
        char at[64] = "";
        for (int ie = 0; ie < c->ne; ie++)
            for (int k = 0; k < c->nbeta; k++) {
                double rr = val(d, N, ie, k, "theta_over_T_cell");
                double bb = num(c->beta[k]);
                double th = frac_of(rgc_theta_over_T_theory(c->kappa, bb));
                double f = frac_of(rr);
                if (!isfinite(f)) continue;
                if (fabs(f - th) > fabs(dmax)) {
                    dmax = f - th;
                    snprintf(at, sizeof at, "e %s, β %s", c->e[ie],
                             c->beta[k]);
                }
                if (th > 0.05) {
                    rel_sum += fabs(f - th) / th;
                    n++;
                }
            }
        snprintf(ours, sizeof ours,
                 "largest difference %+.4f (at %s); mean |relative "
                 "difference| %.1f %% where the theory exceeds 0.05",
                 dmax, at, n ? 100 * rel_sum / n : (double)NAN);
        claim_row(r,
                  "θ/(θ+T) agrees well with the theory κ(1+β)/(1+2κ−β) "
                  "ratio (Fig. 2 inset)",
                  "agrees well", ours,
                  fabs(dmax) <= 0.02 ? "confirmed (within 0.02 everywhere)"
                                     : "differs by more than 0.02 somewhere");
    }
    /* 5. Gaussian at e = 1, beta = +-1, against an ideal gas measured the
     * same way (as many configurations as a run, at most 2000) */
    if (e1 >= 0) {
        double ns = val(d, N, e1, -1, "samples");
        size_t nref = isfinite(ns) && ns >= 16 ? (size_t)fmin(ns, 2000) : 64;
        int bs[2] = {bm, bp};
        for (int s = 0; s < 2; s++) {
            if (bs[s] < 0) continue;
            double aC = val(d, N, e1, bs[s], "alpha_C"),
                   eC = val(d, N, e1, bs[s], "alpha_C_err"),
                   aO = val(d, N, e1, bs[s], "alpha_Omega"),
                   eO = val(d, N, e1, bs[s], "alpha_Omega_err");
            double fC = val(d, N, e1, bs[s], "flatness_C"),
                   fO = val(d, N, e1, bs[s], "flatness_Omega");
            int st = steady_of(d, N, e1, bs[s]) == 1;
            /* the reference: a Gaussian gas of this run's temperatures */
            rg_vec3 sv = rgv_make(sqrt(val(d, N, e1, bs[s], "T_xx")),
                                  sqrt(val(d, N, e1, bs[s], "T_yy")),
                                  sqrt(val(d, N, e1, bs[s], "T_zz")));
            double sw = sqrt(val(d, N, e1, bs[s], "theta") / (c->kappa / 4));
            rgco_summary ref;
            int have_ref = isfinite(sv.x + sv.y + sv.z + sw) && sw > 0 &&
                           gaussian_reference(c, nref, sv, sw, &ref) == 0;
            char cl[128];
            snprintf(cl, sizeof cl,
                     "Gaussian VDFs at e = 1, β = %s (α_C = α_Ω = 2, Fig. 4)",
                     c->beta[bs[s]]);
            char rf[256] = "";
            if (have_ref) {
                char a2[64], b2[64];
                snprintf(rf, sizeof rf,
                         "; a Gaussian gas of the same temperatures measured "
                         "the same way (%zu configurations): α_C = %s, α_Ω = "
                         "%s, flatness %.3f, %.3f",
                         nref, pm(a2, sizeof a2, ref.alpha_C, ref.alpha_C_err),
                         pm(b2, sizeof b2, ref.alpha_Omega, ref.alpha_Omega_err),
                         ref.flatness_C[3], ref.flatness_Omega[3]);
            }
            snprintf(ours, sizeof ours,
                     "α_C = %s, α_Ω = %s; flatness %.3f, %.3f%s%s",
                     pm(a, sizeof a, aC, eC), pm(b, sizeof b, aO, eO), fC, fO,
                     st ? "" : " (no steady state: the gas heats up)", rf);
            double rC = have_ref ? ref.alpha_C : 2, rO = have_ref ? ref.alpha_Omega : 2;
            double zC = fabs(aC - rC) / hypot(eC, have_ref ? ref.alpha_C_err : 0),
                   zO = fabs(aO - rO) / hypot(eO, have_ref ? ref.alpha_Omega_err : 0);
            if (!isfinite(zC + zO))
                snprintf(verdict, sizeof verdict,
                         "no error bars (the block fits failed: too few "
                         "samples)");
            else
                snprintf(verdict, sizeof verdict,
                         zC <= 3 && zO <= 3
                             ? "confirmed: as Gaussian as the reference (α_C "
                               "%.1f, α_Ω %.1f sigma from it)"
                             : "not as Gaussian as the reference: α_C %.1f "
                               "sigma, α_Ω %.1f sigma from it",
                         zC, zO);
            claim_row(r, cl, "2, 2", ours, verdict);
        }
    }
    /* 6. shape of alpha(beta) at e = 1 */
    if (e1 >= 0) {
        const char *key[2] = {"alpha_C", "alpha_Omega"};
        double zs[2] = {0, 0};
        int ns = 0;
        for (int q = 0; q < 2; q++) {
            char ek[32];
            snprintf(ek, sizeof ek, "%s_err", key[q]);
            double s = 0;
            int n = 0;
            for (int k = 0; k < c->nbeta; k++) {
                double bb = num(c->beta[k]);
                if (!(bb > 0)) continue;
                char neg[16];
                snprintf(neg, sizeof neg, "%g", -bb);
                int km = find_beta(c, neg);
                if (km < 0) continue;
                double x = val(d, N, e1, k, key[q]) - val(d, N, e1, km, key[q]);
                double er = hypot(val(d, N, e1, k, ek), val(d, N, e1, km, ek));
                if (isfinite(x) && er > 0) {
                    s += fabs(x) / er;
                    n++;
                }
            }
            zs[q] = n ? s / n : (double)NAN;
            ns = n;
        }
        snprintf(ours, sizeof ours,
                 "mean |α(β) − α(−β)| over %d pairs: α_C %.1f sigma, α_Ω "
                 "%.1f sigma",
                 ns, zs[0], zs[1]);
        if (!isfinite(zs[0] + zs[1])) {
            snprintf(ours, sizeof ours, "no pairs ±β with error bars");
            snprintf(verdict, sizeof verdict,
                     "not measured (no error bars on α)");
        } else {
            snprintf(verdict, sizeof verdict, "%s; %s",
                     zs[0] > 3 ? "α_C asymmetric (confirmed)"
                               : "α_C not measurably asymmetric",
                     zs[1] <= 2 ? "α_Ω symmetric within errors (confirmed)"
                                : "α_Ω asymmetric (disagrees)");
        }
        claim_row(r,
                  "At e = 1, α_C(β) is asymmetric and α_Ω(β) symmetric "
                  "about β = 0 (Fig. 4)",
                  "asymmetric, symmetric", ours, verdict);
    }
    /* 6b. alphas fall with inelasticity */
    {
        char list[1024] = "";
        double prev = NAN;
        int mono = 1;
        for (int ie = 0; ie < c->ne; ie++) {
            double s = 0;
            int n = 0;
            for (int k = 0; k < c->nbeta; k++) {
                double x = val(d, N, ie, k, "alpha_C");
                if (isfinite(x)) {
                    s += x;
                    n++;
                }
            }
            double m = n ? s / n : (double)NAN;
            if (isfinite(prev) && m > prev) mono = 0;
            prev = m;
            snprintf(list + strlen(list), sizeof list - strlen(list),
                     "%se %s: %.3f", ie ? ", " : "", c->e[ie], m);
        }
        snprintf(ours, sizeof ours, "α_C averaged over β: %s", list);
        claim_row(r, "α_C and α_Ω decrease sharply with inelasticity (Fig. 4)",
                  "decrease", ours,
                  mono ? "confirmed (the mean α_C falls at every step of e)"
                       : "not monotonic in e");
    }
    /* 7. (A, B) fits */
    {
        struct {
            int ib;
            const char *key;
            double A, B;
            const char *label;
        } fits[3] = {{bm, "alpha_C", 5.0 / 8, 2.0 / 3, "C at β = −0.999"},
                     {bp, "alpha_C", 3.0 / 4, 1.0, "C at β = 1"},
                     {bp, "alpha_Omega", 3.0 / 8, 7.0 / 8, "Ω at β = 1"}};
        for (int q = 0; q < 3; q++) {
            if (fits[q].ib < 0) continue;
            double ev[PAPER_MAX_E], al[PAPER_MAX_E], er[PAPER_MAX_E];
            char ek[32];
            snprintf(ek, sizeof ek, "%s_err", fits[q].key);
            for (int ie = 0; ie < c->ne; ie++) {
                ev[ie] = num(c->e[ie]);
                al[ie] = val(d, N, ie, fits[q].ib, fits[q].key);
                er[ie] = val(d, N, ie, fits[q].ib, ek);
            }
            rga_abfit f;
            char cl[160], pp[64];
            snprintf(cl, sizeof cl, "α = 2 − A(1−e²)^B for %s (text)",
                     fits[q].label);
            snprintf(pp, sizeof pp, "A = %.3f, B = %.3f", fits[q].A,
                     fits[q].B);
            if (rga_ab_fit(c->ne, ev, al, er, &f) != RGA_OK) {
                claim_row(r, cl, pp, "too few points with α < 2 to fit",
                          "not measured");
                continue;
            }
            snprintf(ours, sizeof ours, "A = %s, B = %s (%d points, χ²/dof %.2g)",
                     pm(a, sizeof a, f.A, f.A_err),
                     pm(b, sizeof b, f.B, f.B_err), f.nused,
                     f.dof > 0 ? f.chi2 / f.dof : (double)NAN);
            double zA = fabs(zscore(f.A, f.A_err, fits[q].A)),
                   zB = fabs(zscore(f.B, f.B_err, fits[q].B));
            snprintf(verdict, sizeof verdict,
                     zA <= 2 && zB <= 2
                         ? "consistent (A %.1f, B %.1f sigma)"
                         : "differs: A by %.1f sigma, B by %.1f sigma",
                     zA, zB);
            claim_row(r, cl, pp, ours, verdict);
        }
    }
    /* 8. G_CC grows with inelasticity */
    {
        const char *bl[2] = {"0", "-0.999"};
        for (int s = 0; s < 2; s++) {
            int ib = find_beta(c, bl[s]);
            if (ib < 0) continue;
            char list[1024] = "";
            double prev = NAN;
            int up = 0, down = 0;
            for (int ie = 0; ie < c->ne; ie++) {
                double g = corr_mean(d, N, ie, ib, 12, 1.0, 2.0);
                if (isfinite(prev) && isfinite(g)) {
                    if (g > prev) up++;
                    else down++;
                }
                if (isfinite(g)) prev = g;
                snprintf(list + strlen(list), sizeof list - strlen(list),
                         "%se %s: %.3f", ie ? ", " : "", c->e[ie], g);
            }
            char cl[160];
            snprintf(cl, sizeof cl,
                     "G_CC^xx grows with inelasticity at β = %s (Fig. 5)",
                     bl[s]);
            snprintf(ours, sizeof ours,
                     "G_CC^xx / ⟨C_x²⟩ (C against the imposed profile) "
                     "averaged over 1 ≤ r/d < 2: %s",
                     list);
            snprintf(verdict, sizeof verdict,
                     down == 0 ? "confirmed (grows at every step of e)"
                               : "grows in %d of %d steps of e",
                     up, up + down);
            claim_row(r, cl, "grows", ours, verdict);
        }
    }
    /* 9. contact value of g(r) */
    {
        int ib = find_beta(c, "0");
        char list[1024] = "";
        for (int ie = 0; ib >= 0 && ie < c->ne; ie++)
            snprintf(list + strlen(list), sizeof list - strlen(list),
                     "%se %s: %.3f", ie ? ", " : "", c->e[ie],
                     corr_mean(d, N, ie, ib, 1, 1.0, 1.3));
        snprintf(ours, sizeof ours, "g averaged over 1 ≤ r/d < 1.3, β = 0: %s",
                 list);
        claim_row(r,
                  "g(r) featureless, its contact value rising slightly as e "
                  "falls (text)",
                  "slight rise", ours, "see the values (no error bars)");
    }
    /* 10. density distribution */
    {
        char list[1024] = "";
        double fmin = 1;
        for (int ie = 0; ie < c->ne; ie++) {
            double fr, sd;
            phi_spread(d, N, ie, 0.003, 0.017, &fr, &sd);
            if (isfinite(fr) && fr < fmin) fmin = fr;
            snprintf(list + strlen(list), sizeof list - strlen(list),
                     "%se %s: %.0f %% (sd %.4f)", ie ? ", " : "", c->e[ie],
                     100 * fr, sd);
        }
        snprintf(ours, sizeof ours,
                 "cells with 0.003 ≤ φ ≤ 0.017 at β = 0: %s", list);
        claim_row(r,
                  "local φ between 0.003 and 0.017 in about 90 % of cells, "
                  "the same for every e; no clustering (Fig. 2)",
                  "about 90 %", ours,
                  fmin >= 0.85 ? "confirmed (at least 85 % for every e)"
                               : "fewer cells in the range than the paper's");
    }
    /* 11. the low-velocity asymmetry of P(Omega_z) at e = 0.5, beta = 0 */
    {
        int ib = find_beta(c, "0");
        int ies[2] = {e05, find_e(c, "0.9")};
        char list[1024] = "";
        double zz = NAN, zx = NAN, z9 = NAN;
        for (int s = 0; s < 2 && ib >= 0; s++) {
            if (ies[s] < 0) continue;
            for (int k = 0; k < 3; k++) {
                double D, De, ch;
                vdf_asym(d, N, ies[s], ib, "vdf_Omega.tsv", k, 1.5, &D, &De,
                         &ch);
                if (s == 0 && k == 2) zz = D / De;
                if (s == 0 && k == 0) zx = D / De;
                if (s == 1 && k == 2) z9 = D / De;
                snprintf(list + strlen(list), sizeof list - strlen(list),
                         "%se %s Ω_%c: %+.4f ± %.4f (χ²/pair %.2f)",
                         strlen(list) ? "; " : "", c->e[ies[s]], "xyz"[k], D,
                         De, ch);
            }
        }
        snprintf(ours, sizeof ours,
                 "mean P(−x) − P(x) over 0 < x < 1.5 at β = 0: %s", list);
        snprintf(verdict, sizeof verdict,
                 "%s (e = 0.5: Ω_z %.1f sigma, Ω_x %.1f sigma); %s (e = 0.9: "
                 "Ω_z %.1f sigma)",
                 fabs(zz) > 3 && fabs(zx) <= 3 ? "asymmetry confirmed"
                                               : "asymmetry not resolved",
                 zz, zx,
                 fabs(z9) <= 3 ? "absent at e = 0.9 as the paper says"
                               : "but also present at e = 0.9, where the paper "
                                 "sees none",
                 z9);
        claim_row(r,
                  "The low-velocity part of P(Ω_z) is slightly asymmetric at "
                  "e = 0.5, β = 0; Ω_x, Ω_y and e > 0.7 are not (Fig. 3b)",
                  "asymmetric", ours, verdict);
    }
    rep_table_end(r);
}

/* ---------------------------------------------------------------------- */
/* the report                                                             */

static void points_table(rep *r, const paper_data *d)
{
    const paper_cfg *c = d->c;
    const char *head[10] = {"e",       "β",      "warm-up",
                            "⟨Λ⟩ (cell-wise)", "θ/(θ+T)", "theory",
                            "α_C",     "α_Ω",    "flatness C, Ω",
                            "steady"};
    rep_row(r, 1, 10, head);
    for (int s = 0; s < 3; s++)
        for (int ie = 0; ie < c->ne; ie++)
            for (int k = 0; k < c->nbeta; k++) {
                long M = s == 0 ? c->N : s == 1 ? c->Nlo : c->Nhi;
                if (s && strcmp(c->beta[k], "0") != 0) continue;
                char b0[48], b1[64], b2[64], b3[32], b4[64], b5[64], b6[48],
                    b7[16];
                snprintf(b0, sizeof b0, "%s%s", c->beta[k],
                         s ? (s == 1 ? " (N/2)" : " (2N)") : "");
                pm(b1, sizeof b1, val(d, M, ie, k, "Lambda_cell"),
                   val(d, M, ie, k, "Lambda_cell_err"));
                double rr = val(d, M, ie, k, "theta_over_T_cell");
                pm(b2, sizeof b2, frac_of(rr),
                   frac_err(rr, val(d, M, ie, k, "theta_over_T_cell_err")));
                snprintf(b3, sizeof b3, "%.4g",
                         frac_of(rgc_theta_over_T_theory(c->kappa,
                                                         num(c->beta[k]))));
                pm(b4, sizeof b4, val(d, M, ie, k, "alpha_C"),
                   val(d, M, ie, k, "alpha_C_err"));
                pm(b5, sizeof b5, val(d, M, ie, k, "alpha_Omega"),
                   val(d, M, ie, k, "alpha_Omega_err"));
                snprintf(b6, sizeof b6, "%.3f, %.3f",
                         val(d, M, ie, k, "flatness_C"),
                         val(d, M, ie, k, "flatness_Omega"));
                int st = steady_of(d, M, ie, k);
                snprintf(b7, sizeof b7, "%s",
                         st == 1 ? "yes" : st == 0 ? "no" : "n/a");
                char bw[32];
                snprintf(bw, sizeof bw, "%g", val(d, M, ie, k, "warmup"));
                const char *cells[10] = {c->e[ie], b0, bw, b1, b2,
                                         b3,       b4, b5, b6, b7};
                rep_row(r, 0, 10, cells);
            }
    rep_table_end(r);
}

static void figures(rep *r)
{
    static const char *const F[][2] = {
        {"fig1a", "Fig. 1a: Λ(t) = ⟨cos²Ψ⟩ at β = 0 for e = 1 and 0.5; insets "
                  "P(cos²Ψ) and P(cosΨ)"},
        {"fig1b", "Fig. 1b: ⟨cos²Ψ⟩ against β for each e, with 1/3 and the "
                  "N/2 and 2N points at β = 0"},
        {"fig2", "Fig. 2: distributions of the local volume fraction and of "
                 "θ at β = 0; θ/(θ+T) against β with theory; xy and yz "
                 "snapshots at e = 0.5"},
        {"fig3a", "Fig. 3a: VDFs at β = −0.999 for e = 0.99 and 0.5 "
                  "(translational main, rotational inset, ΔP inset)"},
        {"fig3b", "Fig. 3b: VDFs at β = 0 (rotational Ω_z main, translational "
                  "C_x inset, ΔP inset)"},
        {"fig4", "Fig. 4: tail exponents α_C (main) and α_Ω (inset) against "
                 "β for each e"},
        {"fig5", "Fig. 5: spatial velocity correlation G_CC^xx(r/d) at β = 0 "
                 "(main) and β = −0.999 (inset)"}};
    rep_h(r, 2, "Figures");
    for (size_t i = 0; i < sizeof F / sizeof *F; i++) {
        char src[64];
        snprintf(src, sizeof src, "figures/%s.png", F[i][0]);
        rep_img(r, src, F[i][1]);
    }
}

static int report_body(rep *r, const paper_data *d)
{
    double cpu_estimate = d->c->expected_cpu;
    const paper_cfg *c = d->c;
    /* run statistics from the table */
    double cpu = 0, coll = 0, samples = NAN;
    int n = 0, nsteady = 0;
    char nonsteady[2048] = "";
    int kp = tsv_col(&d->t, "point"), kc = tsv_col(&d->t, "cpu_seconds"),
        kn = tsv_col(&d->t, "collisions"), ks = tsv_col(&d->t, "steady"),
        km = tsv_col(&d->t, "samples"), kst = tsv_col(&d->t, "state");
    for (int row = 0; row < d->t.nrow; row++) {
        char **x = d->t.cell + (size_t)row * (size_t)d->t.ncol;
        if (kp < 0 || !x[kp]) continue;
        n++;
        if (kc >= 0 && x[kc]) cpu += num(x[kc]);
        if (kn >= 0 && x[kn]) coll += num(x[kn]);
        if (km >= 0 && x[km] && !isfinite(samples)) samples = num(x[km]);
        if (ks >= 0 && x[ks] && strcmp(x[ks], "true") == 0) nsteady++;
        else if (strlen(nonsteady) < sizeof nonsteady - 200)
            snprintf(nonsteady + strlen(nonsteady),
                     sizeof nonsteady - strlen(nonsteady), "%s%s (%s)",
                     nonsteady[0] ? ", " : "", x[kp],
                     kst >= 0 && x[kst] ? x[kst] : "?");
    }
    time_t now = time(NULL);
    char date[64];
    strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", gmtime(&now));

    rep_h(r, 1, "Gayen & Alam (2008) reproduced with roughgas");
    rep_p(r,
          "Orientational correlation and velocity distributions in uniform "
          "shear flow of a dilute granular gas, Phys. Rev. Lett. 100 (2008): "
          "every figure redrawn from our own runs, and each claim set beside "
          "what we measured. Written by roughgas %s on %s from the paper "
          "directory %s.",
          RG_VERSION, date, d->out);
    rep_h(r, 2, "What was run");
    rep_li(r, "Mode --%s: %d runs (e in {%s%s}, %d values of β from %s to %s, "
              "N = %ld; N = %ld and %ld at β = 0), φ = 0.01, κ = %g, shear "
              "rate 1, Lees-Edwards boundaries, seed %llu.",
           c->mode, n, c->e[0], c->ne > 1 ? ", ..." : "", c->nbeta,
           c->beta[0], c->beta[c->nbeta - 1], c->N, c->Nlo, c->Nhi, c->kappa,
           c->seed);
    rep_li(r, "Each run: at least %g collisions per particle of warm-up "
              "(max(%g, 5/ε) up to %g, ε = ((1−e²) + κ/(1+κ)(1−β²))/3 being "
              "the fraction of the energy dissipated per collision per "
              "particle, so that weakly dissipative points get the time to "
              "relax), then %g measured, with a sample every collision per "
              "particle (%g samples); the paper's runs are tens of thousands "
              "of collisions per particle (--full: %s).",
           c->warmup, c->warmup, c->warmup_cap, c->collisions, samples,
           strcmp(c->mode, "full") == 0 ? "this report" : "10000 + 50000");
    char t1[32], t2[32];
    cli_format_hms(cpu, t1, sizeof t1);
    cli_format_hms(cpu_estimate, t2, sizeof t2);
    rep_li(r, "%.3g collisions in all, %s of CPU time (expected before the "
              "start: %s).",
           coll, t1, isfinite(cpu_estimate) ? t2 : "not recorded");
    rep_li(r, "Cell-wise statistics as in the paper: peculiar velocities "
              "relative to the means of their own cell of a grid of n³ cells "
              "(n = round((N/8)^(1/3)), 10³ at N = 8000).");
    rep_li(r, "%d of %d runs reached a steady state.%s%s", nsteady, n,
           nonsteady[0] ? " Not steady: " : "", nonsteady);
    rep_p(r, "With e = 1 and β = 1 nothing dissipates, so the sheared gas "
             "heats up without bound (physics.md): its numbers describe a "
             "heating gas, not a steady state. Near β = −1 with e close to 1 "
             "the dissipation is so weak that short runs may not reach a "
             "steady state either; the table below says which did.");
    claims(r, d);
    rep_h(r, 2, "Every point");
    rep_p(r, "θ/(θ+T) from the cell-wise temperatures; theory from θ/T = "
             "κ(1+β)/(1+2κ−β) (Lun 1991, Huthmann & Zippelius 1997). Flatness "
             "⟨x⁴⟩/⟨x²⟩² of the pooled components (3 for a Gaussian).");
    points_table(r, d);
    rep_h(r, 2, "Notes on the comparison");
    rep_li(r, "Tail exponents depend on the range fitted. Ours: P = "
              "exp(−γ|x|^α) by Poisson maximum likelihood on |x| ≥ 2 up to "
              "the last bin with at least 20 counts, pooled components "
              "(tailfit.tsv of each run gives the range); a longer run "
              "reaches further into the tail. The paper does not state its "
              "range, so the (A, B) fits can differ for that reason alone.");
    rep_li(r, "The cell-wise measurement (about ten particles a cell, as in "
              "the paper) makes even a Gaussian gas give α slightly below 2 "
              "and a flatness slightly above 3; the Gaussian claims are "
              "judged against such a reference, not against 2.");
    rep_li(r, "θ/(θ+T) is compared with the Maxwellian closure of Lun (1991) "
              "and Huthmann & Zippelius (1997), which ignores the "
              "anisotropy of the sheared gas; a difference of a few per "
              "cent is what that closure leaves.");
    rep_li(r, "G_CC^xx uses velocities relative to the imposed profile: "
              "relative to their own cell's mean they sum to zero in each "
              "cell and correlate negatively out to a cell width (corr.tsv "
              "keeps both).");
    figures(r);
    rep_h(r, 2, "Reproduce");
    char cmd[4400], seed[40] = "";
    if (c->seed != 1) snprintf(seed, sizeof seed, " --seed %llu", c->seed);
    if (strcmp(c->mode, "custom") == 0)
        snprintf(cmd, sizeof cmd,
                 "build/roughgas paper --N %ld --warmup %g --collisions "
                 "%g%s --out %s",
                 c->N, c->warmup, c->collisions, seed, d->out);
    else
        snprintf(cmd, sizeof cmd, "build/roughgas paper --%s%s --out %s",
                 c->mode, seed, d->out);
    rep_code(r, cmd);
    rep_p(r, "Run it again to carry on after a stop; `roughgas report %s` "
             "writes this report again; the gnuplot scripts are in plots/ "
             "(see plots/README.md).",
          d->out);
    rep_end_list(r);
    return 0;
}

int paper_report(const char *out, const paper_cfg *c, char *err, size_t len)
{
    paper_data d = {out, c, {0}};
    char path[4200];
    snprintf(path, sizeof path, "%s/table.tsv", out);
    if (tsv_read(path, &d.t, err, len) != 0) return -1;
    if (tsv_col(&d.t, "point") != 0) {
        snprintf(err, len, "%.300s: the first column is not 'point' (not a "
                           "roughgas collect table)",
                 path);
        tsv_free(&d.t);
        return -1;
    }
    rep r;
    memset(&r, 0, sizeof r);
    if (rgd_open(&r.md, out, "report.md", err, len) != 0) {
        tsv_free(&d.t);
        return -1;
    }
    if (rgd_open(&r.html, out, "report.html", err, len) != 0) {
        rgd_abort(&r.md);
        tsv_free(&d.t);
        return -1;
    }
    fputs("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Gayen "
          "&amp; Alam (2008) reproduced with roughgas</title>\n<style>body{"
          "font-family:sans-serif;max-width:70em;margin:auto}table{border-"
          "collapse:collapse}td,th{border:1px solid #999;padding:3px 6px;"
          "vertical-align:top}</style></head><body>\n",
          r.html.f);
    report_body(&r, &d);
    fputs("</body></html>\n", r.html.f);
    tsv_free(&d.t);
    if (rgd_commit(&r.md, err, len) != 0) {
        rgd_abort(&r.html);
        return -1;
    }
    return rgd_commit(&r.html, err, len);
}

int cli_report(int argc, char **argv)
{
    if (argc == 1 && (strcmp(argv[0], "--help") == 0 ||
                      strcmp(argv[0], "-h") == 0)) {
        printf("usage: roughgas report DIR\n"
               "Writes DIR/report.md and DIR/report.html again from a "
               "roughgas paper directory\n(its paper.cfg, table.tsv and "
               "runs/).\n");
        return 0;
    }
    if (argc != 1 || argv[0][0] == '-') {
        cli_error("report: usage: roughgas report DIR (a roughgas paper "
                  "directory)");
        return 2;
    }
    paper_cfg c;
    char err[600];
    if (paper_cfg_read(argv[0], &c, err, sizeof err) != 0) {
        cli_error("report: %s", err);
        return 2;
    }
    if (paper_report(argv[0], &c, err, sizeof err) != 0) {
        cli_error("report: %s", err);
        return 1;
    }
    printf("%s/report.md\n%s/report.html\n", argv[0], argv[0]);
    return 0;
}

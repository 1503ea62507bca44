/*
 * claims.c - the claims of Gayen & Alam (2008) as a data table, the verdict
 * rules as pure functions, and the measurement of our side of each claim
 * from a paper directory (see claims.h).
 */
#include "claims.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "collide.h"
#include "durable.h"
#include "gaussref.h"

/* ---------------------------------------------------------------------- */
/* verdict rules                                                           */

double rgcl_zscore(double x, double err, double ref)
{
    return err > 0 ? (x - ref) / err : (double)NAN;
}

int rgcl_agrees(double x, double err, double ref, double tol, double k)
{
    return fabs(x - ref) <= tol + k * err;
}

int rgcl_differs(double z, double k) { return fabs(z) > k; }

int rgcl_consistent(double z, double k) { return fabs(z) <= k; }

int rgcl_within(double d, double tol) { return fabs(d) <= tol; }

int rgcl_trend(const double *x, size_t n, int dir, int *with, int *against)
{
    double prev = NAN;
    *with = *against = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i])) continue;
        if (isfinite(prev)) {
            if (dir > 0 ? x[i] > prev : x[i] < prev) ++*with;
            else ++*against;
        }
        prev = x[i];
    }
    return *against == 0;
}

int rgcl_step(const double *x, const double *err, const double *where,
              size_t n, double tol, double k, int *kmax, int *against)
{
    int km = -1;
    for (size_t i = 0; i < n; i++)
        if (isfinite(x[i]) && (km < 0 || x[i] > x[km])) km = (int)i;
    *kmax = km;
    *against = 0;
    if (km < 0) return 0;
    for (size_t i = 0; i + 1 < n; i++) {
        double s = k * hypot(err[i], err[i + 1]);
        double step = x[i + 1] - x[i];
        if ((int)i < km && step < -s) ++*against;
        if ((int)i >= km && step > s) ++*against;
    }
    return *against == 0 && fabs(where[km]) <= tol;
}

int rgcl_judge(const rgcl_test *t, const double *in, size_t n)
{
    int a, b;
    switch (t->rule) {
    case RGCL_AGREE: return n >= 2 && rgcl_agrees(in[0], in[1], t->ref, t->tol, t->k);
    case RGCL_DIFFER: return n >= 1 && rgcl_differs(in[0], t->k);
    case RGCL_WITHIN: return n >= 1 && rgcl_within(in[0] - t->ref, t->tol);
    case RGCL_ATLEAST: return n >= 1 && in[0] >= t->tol;
    case RGCL_TREND: return rgcl_trend(in, n, t->dir, &a, &b);
    case RGCL_STEP:
        return rgcl_step(in, in + n, in + 2 * n, n, t->tol, t->k, &a, &b);
    case RGCL_SHOW: return 1;
    }
    return 0;
}

/* ---------------------------------------------------------------------- */
/* helpers of the measurements                                             */

const char *rgcl_pm(char *buf, size_t len, double x, double err)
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

double rgcl_frac(double r) { return r / (1 + r); }
double rgcl_frac_err(double r, double er) { return er / ((1 + r) * (1 + r)); }

/* Append to a list of "a, b, c" (sep before every item but the first). */
static void add(char *list, size_t len, const char *sep, const char *fmt,
                ...) __attribute__((format(printf, 4, 5)));
static void add(char *list, size_t len, const char *sep, const char *fmt, ...)
{
    size_t n = strlen(list);
    if (n >= len) return;
    if (n) snprintf(list + n, len - n, "%s", sep);
    n = strlen(list);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(list + n, len - n, fmt, ap);
    va_end(ap);
}

/* Beta index of a check's point: beta 0 is -1 (the N/2 and 2N points are
 * always there); -2 when the grid lacks the value. */
static int beta_of(const rgp_cfg *c, const char *beta)
{
    if (strcmp(beta, "0") == 0) return -1;
    int ib = rgpd_find_beta(c, beta);
    return ib >= 0 ? ib : -2;
}

static double val_err(const rgpd *d, long N, int ie, int ib, const char *key)
{
    char ek[64];
    snprintf(ek, sizeof ek, "%s_err", key);
    return rgpd_val(d, N, ie, ib, ek);
}

/* ---------------------------------------------------------------------- */
/* the measurements, one per kind of claim                                 */

/* A value at a point, "about X" or "differs from X". */
static int m_value(const rgcl_claim *cl, const rgpd *d, rgcl_row *row)
{
    const rgcl_check *ck = &cl->check[0];
    int ie = rgpd_find_e(d->c, ck->e), ib = beta_of(d->c, ck->beta);
    if (ie < 0 || ib < -1) return -1;
    long N = d->c->N;
    double x = rgpd_val(d, N, ie, ib, ck->quantity),
           ex = val_err(d, N, ie, ib, ck->quantity);
    double ref = ck->test.ref, z = fabs(rgcl_zscore(x, ex, ref));
    int ok = ck->test.rule == RGCL_AGREE
                 ? rgcl_agrees(x, ex, ref, ck->test.tol, ck->test.k)
                 : rgcl_differs(z, ck->test.k);
    rgcl_pm(row->ours, sizeof row->ours, x, ex);
    snprintf(row->verdict, sizeof row->verdict, ok ? ck->yes : ck->no,
             x - ref, z);
    return 0;
}

/* The extreme of |quantity - X| over beta for every e, near beta 0. */
static int m_step(const rgcl_claim *cl, const rgpd *d, rgcl_row *row)
{
    const rgcl_check *ck = &cl->check[0];
    const rgp_cfg *c = d->c;
    char list[2048] = "";
    int all_ok = 1, nchk = 0;
    for (int ie = 0; ie < c->ne; ie++) {
        double dev[RGP_MAX_BETA], er[RGP_MAX_BETA], where[RGP_MAX_BETA];
        for (int k = 0; k < c->nbeta; k++) {
            dev[k] = fabs(rgpd_val(d, c->N, ie, k, ck->quantity) - ck->test.ref);
            er[k] = val_err(d, c->N, ie, k, ck->quantity);
            where[k] = rgtsv_num(c->beta[k]);
        }
        int kmax, viol;
        int ok = rgcl_step(dev, er, where, (size_t)c->nbeta, ck->test.tol,
                           ck->test.k, &kmax, &viol);
        if (kmax < 0) continue;
        all_ok &= ok;
        nchk++;
        add(list, sizeof list, "; ", "e %s: extreme at β = %s, %d step%s against",
            c->e[ie], c->beta[kmax], viol, viol == 1 ? "" : "s");
    }
    if (!nchk) return -1;
    snprintf(row->ours, sizeof row->ours, "%s", list);
    snprintf(row->verdict, sizeof row->verdict, "%s", all_ok ? ck->yes : ck->no);
    return 0;
}

/* The largest difference over beta between two values of e. */
static int m_overlap(const rgcl_claim *cl, const rgpd *d, rgcl_row *row)
{
    const rgcl_check *ck = &cl->check[0];
    const rgp_cfg *c = d->c;
    int e1 = rgpd_find_e(c, ck->e), e2 = rgpd_find_e(c, cl->check[1].e);
    if (e1 < 0 || e2 < 0) return -1;
    double zmax = 0, dmax = 0;
    for (int k = 0; k < c->nbeta; k++) {
        double x1 = rgpd_val(d, c->N, e1, k, ck->quantity),
               x2 = rgpd_val(d, c->N, e2, k, ck->quantity);
        double s = hypot(val_err(d, c->N, e1, k, ck->quantity),
                         val_err(d, c->N, e2, k, ck->quantity));
        if (!isfinite(x1 - x2) || !(s > 0)) continue;
        if (fabs(x1 - x2) / s > zmax) {
            zmax = fabs(x1 - x2) / s;
            dmax = x1 - x2;
        }
    }
    snprintf(row->ours, sizeof row->ours,
             "largest difference over β: %+.4f (%.1f sigma)", dmax, zmax);
    snprintf(row->verdict, sizeof row->verdict, "%s",
             rgcl_within(dmax, ck->test.tol) ? ck->yes : ck->no);
    return 0;
}

/* The largest change at beta 0 from N to N/2 or 2N. */
static int m_sizes(const rgcl_claim *cl, const rgpd *d, rgcl_row *row)
{
    const rgcl_check *ck = &cl->check[0];
    const rgp_cfg *c = d->c;
    double zmax = 0, dmax = 0;
    for (int ie = 0; ie < c->ne; ie++)
        for (int s = 0; s < 2; s++) {
            long M = s ? c->Nhi : c->Nlo;
            double x = rgpd_val(d, M, ie, -1, ck->quantity),
                   x0 = rgpd_val(d, c->N, ie, -1, ck->quantity);
            double er = hypot(val_err(d, M, ie, -1, ck->quantity),
                              val_err(d, c->N, ie, -1, ck->quantity));
            if (isfinite(x - x0) && er > 0 && fabs(x - x0) / er >= zmax) {
                zmax = fabs(x - x0) / er;
                dmax = x - x0;
            }
        }
    snprintf(row->ours, sizeof row->ours,
             "largest change from N = %ld to %ld or %ld: %+.4f (%.1f "
             "sigma)",
             c->N, c->Nlo, c->Nhi, dmax, zmax);
    snprintf(row->verdict, sizeof row->verdict, "%s",
             rgcl_within(dmax, ck->test.tol) ? ck->yes : ck->no);
    return 0;
}

/* theta/(theta+T) against the theory; theory values below the check's lo
 * are left out of the mean relative difference (it would divide by ~0). */
static int m_theory(const rgcl_claim *cl, const rgpd *d, rgcl_row *row)
{
    const rgcl_check *ck = &cl->check[0];
    const rgp_cfg *c = d->c;
    double dmax = 0, rel_sum = 0;
    int n = 0;
    char at[64] = "";
    for (int ie = 0; ie < c->ne; ie++)
        for (int k = 0; k < c->nbeta; k++) {
            double rr = rgpd_val(d, c->N, ie, k, ck->quantity);
            double bb = rgtsv_num(c->beta[k]);
            double th = rgcl_frac(rgc_theta_over_T_theory(c->kappa, bb));
            double f = rgcl_frac(rr);
            if (!isfinite(f)) continue;
            if (fabs(f - th) > fabs(dmax)) {
                dmax = f - th;
                snprintf(at, sizeof at, "e %s, β %s", c->e[ie], c->beta[k]);
            }
            if (th > ck->lo) {
                rel_sum += fabs(f - th) / th;
                n++;
            }
        }
    snprintf(row->ours, sizeof row->ours,
             "largest difference %+.4f (at %s); mean |relative "
             "difference| %.1f %% where the theory exceeds 0.05",
             dmax, at, n ? 100 * rel_sum / n : (double)NAN);
    snprintf(row->verdict, sizeof row->verdict, "%s",
             rgcl_within(dmax, ck->test.tol) ? ck->yes : ck->no);
    return 0;
}

/* Configurations of the Gaussian reference: as many as a run has samples,
 * at most this many (64 when a run has fewer than 16). */
#define GAUSS_MAX_CONF 2000
#define GAUSS_SEED 20080101

/* Tail exponents at a point against an ideal Gaussian gas of the point's
 * temperatures, measured the same way. */
static int m_gauss(const rgcl_claim *cl, const rgpd *d, rgcl_row *row)
{
    const rgcl_check *cC = &cl->check[0], *cO = &cl->check[1];
    const rgp_cfg *c = d->c;
    int e1 = rgpd_find_e(c, cC->e), ib = beta_of(c, cC->beta);
    if (e1 < 0 || ib < -1) return -1;
    const long N = c->N;
    double ns = rgpd_val(d, N, e1, -1, "samples");
    size_t nref = isfinite(ns) && ns >= 16 ? (size_t)fmin(ns, GAUSS_MAX_CONF) : 64;
    char a[64], b[64];
    double aC = rgpd_val(d, N, e1, ib, cC->quantity),
           eC = val_err(d, N, e1, ib, cC->quantity),
           aO = rgpd_val(d, N, e1, ib, cO->quantity),
           eO = val_err(d, N, e1, ib, cO->quantity);
    double fC = rgpd_val(d, N, e1, ib, "flatness_C"),
           fO = rgpd_val(d, N, e1, ib, "flatness_Omega");
    int st = rgpd_steady(d, N, e1, ib) == 1;
    /* the reference: a Gaussian gas of this run's N, phi, shear rate,
     * kappa and temperatures */
    rggr_params gp;
    gp.N = (int)rgpd_val(d, N, e1, ib, "N");
    gp.phi = rgpd_val(d, N, e1, ib, "phi");
    gp.shear = rgpd_val(d, N, e1, ib, "shear");
    gp.kappa = rgpd_val(d, N, e1, ib, "kappa");
    gp.sv = rgv_make(sqrt(rgpd_val(d, N, e1, ib, "T_xx")),
                     sqrt(rgpd_val(d, N, e1, ib, "T_yy")),
                     sqrt(rgpd_val(d, N, e1, ib, "T_zz")));
    gp.sw = sqrt(rgpd_val(d, N, e1, ib, "theta") / (gp.kappa / 4));
    gp.nconf = nref;
    gp.seed = GAUSS_SEED;
    rgco_summary ref;
    char err[256];
    int have_ref = isfinite(gp.sv.x + gp.sv.y + gp.sv.z + gp.sw + gp.phi +
                            gp.shear) &&
                   gp.sw > 0 && gp.N >= 2 &&
                   rggr_measure(&gp, &ref, err, sizeof err) == RG_OK;
    snprintf(row->claim, sizeof row->claim, cl->claim, cC->beta);
    char rf[256] = "";
    if (have_ref) {
        char a2[64], b2[64];
        snprintf(rf, sizeof rf,
                 "; a Gaussian gas of the same temperatures measured "
                 "the same way (%zu configurations): α_C = %s, α_Ω = "
                 "%s, flatness %.3f, %.3f",
                 nref, rgcl_pm(a2, sizeof a2, ref.alpha_C, ref.alpha_C_err),
                 rgcl_pm(b2, sizeof b2, ref.alpha_Omega, ref.alpha_Omega_err),
                 ref.flatness_C[3], ref.flatness_Omega[3]);
    }
    snprintf(row->ours, sizeof row->ours,
             "α_C = %s, α_Ω = %s; flatness %.3f, %.3f%s%s",
             rgcl_pm(a, sizeof a, aC, eC), rgcl_pm(b, sizeof b, aO, eO), fC, fO,
             st ? "" : " (no steady state: the gas heats up)", rf);
    /* without a reference, against the paper's 2 */
    double rC = have_ref ? ref.alpha_C : cC->test.ref,
           rO = have_ref ? ref.alpha_Omega : cO->test.ref;
    double zC = fabs(aC - rC) / hypot(eC, have_ref ? ref.alpha_C_err : 0),
           zO = fabs(aO - rO) / hypot(eO, have_ref ? ref.alpha_Omega_err : 0);
    if (!isfinite(zC + zO))
        snprintf(row->verdict, sizeof row->verdict, "%s", cl->none);
    else
        snprintf(row->verdict, sizeof row->verdict,
                 rgcl_consistent(zC, cC->test.k) && rgcl_consistent(zO, cO->test.k)
                     ? cC->yes
                     : cC->no,
                 zC, zO);
    return 0;
}

/* alpha(beta) against alpha(-beta) at one e: the mean |z| over the pairs;
 * the first check must differ, the second agree. */
static int m_symmetry(const rgcl_claim *cl, const rgpd *d, rgcl_row *row)
{
    const rgp_cfg *c = d->c;
    int e1 = rgpd_find_e(c, cl->check[0].e);
    if (e1 < 0) return -1;
    double zs[2] = {0, 0};
    int ns = 0;
    for (int q = 0; q < 2; q++) {
        const char *key = cl->check[q].quantity;
        double s = 0;
        int n = 0;
        for (int k = 0; k < c->nbeta; k++) {
            double bb = rgtsv_num(c->beta[k]);
            if (!(bb > 0)) continue;
            char neg[16];
            snprintf(neg, sizeof neg, "%g", -bb);
            int km = rgpd_find_beta(c, neg);
            if (km < 0) continue;
            double x = rgpd_val(d, c->N, e1, k, key) - rgpd_val(d, c->N, e1, km, key);
            double er = hypot(val_err(d, c->N, e1, k, key),
                              val_err(d, c->N, e1, km, key));
            if (isfinite(x) && er > 0) {
                s += fabs(x) / er;
                n++;
            }
        }
        zs[q] = n ? s / n : (double)NAN;
        ns = n;
    }
    snprintf(row->ours, sizeof row->ours,
             "mean |α(β) − α(−β)| over %d pairs: α_C %.1f sigma, α_Ω "
             "%.1f sigma",
             ns, zs[0], zs[1]);
    if (!isfinite(zs[0] + zs[1])) {
        snprintf(row->ours, sizeof row->ours, "no pairs ±β with error bars");
        snprintf(row->verdict, sizeof row->verdict, "%s", cl->none);
    } else {
        const rgcl_check *c0 = &cl->check[0], *c1 = &cl->check[1];
        snprintf(row->verdict, sizeof row->verdict, "%s; %s",
                 rgcl_differs(zs[0], c0->test.k) ? c0->yes : c0->no,
                 rgcl_consistent(zs[1], c1->test.k) ? c1->yes : c1->no);
    }
    return 0;
}

/* The mean over beta of a quantity, as e falls. */
static int m_trend_e(const rgcl_claim *cl, const rgpd *d, rgcl_row *row)
{
    const rgcl_check *ck = &cl->check[0];
    const rgp_cfg *c = d->c;
    char list[1024] = "";
    double m[RGP_MAX_E];
    for (int ie = 0; ie < c->ne; ie++) {
        double s = 0;
        int n = 0;
        for (int k = 0; k < c->nbeta; k++) {
            double x = rgpd_val(d, c->N, ie, k, ck->quantity);
            if (isfinite(x)) {
                s += x;
                n++;
            }
        }
        m[ie] = n ? s / n : (double)NAN;
        add(list, sizeof list, ", ", "e %s: %.3f", c->e[ie], m[ie]);
    }
    int with, against;
    int ok = rgcl_trend(m, (size_t)c->ne, ck->test.dir, &with, &against);
    snprintf(row->ours, sizeof row->ours, "α_C averaged over β: %s", list);
    snprintf(row->verdict, sizeof row->verdict, "%s", ok ? ck->yes : ck->no);
    return 0;
}

/* alpha = 2 - A (1 - e^2)^B fitted across e at one beta. */
static int m_abfit(const rgcl_claim *cl, const rgpd *d, rgcl_row *row)
{
    const rgcl_check *cA = &cl->check[0], *cB = &cl->check[1];
    const rgp_cfg *c = d->c;
    int ib = beta_of(c, cA->beta);
    if (ib < -1) return -1;
    double ev[RGP_MAX_E], al[RGP_MAX_E], er[RGP_MAX_E];
    for (int ie = 0; ie < c->ne; ie++) {
        ev[ie] = rgtsv_num(c->e[ie]);
        al[ie] = rgpd_val(d, c->N, ie, ib, cA->quantity);
        er[ie] = val_err(d, c->N, ie, ib, cA->quantity);
    }
    snprintf(row->paper, sizeof row->paper, cl->paper, cA->test.ref,
             cB->test.ref);
    rga_abfit f;
    if (rga_ab_fit(c->ne, ev, al, er, &f) != RG_OK) {
        snprintf(row->ours, sizeof row->ours, "too few points with α < 2 to fit");
        snprintf(row->verdict, sizeof row->verdict, "%s", cl->none);
        return 0;
    }
    char a[64], b[64];
    snprintf(row->ours, sizeof row->ours, "A = %s, B = %s (%d points, χ²/dof %.2g)",
             rgcl_pm(a, sizeof a, f.A, f.A_err), rgcl_pm(b, sizeof b, f.B, f.B_err),
             f.nused, f.dof > 0 ? f.chi2 / f.dof : (double)NAN);
    double zA = fabs(rgcl_zscore(f.A, f.A_err, cA->test.ref)),
           zB = fabs(rgcl_zscore(f.B, f.B_err, cB->test.ref));
    snprintf(row->verdict, sizeof row->verdict,
             rgcl_consistent(zA, cA->test.k) && rgcl_consistent(zB, cB->test.k)
                 ? cA->yes
                 : cA->no,
             zA, zB);
    return 0;
}

/* A column of corr.tsv (G_CC^xx) averaged over a range of r/d, as e
 * falls. */
static int m_corr_trend(const rgcl_claim *cl, const rgpd *d, rgcl_row *row)
{
    const rgcl_check *ck = &cl->check[0];
    const rgp_cfg *c = d->c;
    int ib = rgpd_find_beta(c, ck->beta);
    if (ib < 0) return -1;
    char list[1024] = "";
    double g[RGP_MAX_E];
    for (int ie = 0; ie < c->ne; ie++) {
        g[ie] = rgpd_corr_mean(d, c->N, ie, ib, ck->col, ck->lo, ck->hi);
        add(list, sizeof list, ", ", "e %s: %.3f", c->e[ie], g[ie]);
    }
    int up, down;
    int ok = rgcl_trend(g, (size_t)c->ne, ck->test.dir, &up, &down);
    snprintf(row->claim, sizeof row->claim, cl->claim, ck->beta);
    snprintf(row->ours, sizeof row->ours,
             "G_CC^xx / ⟨C_x²⟩ (C against the imposed profile) "
             "averaged over 1 ≤ r/d < 2: %s",
             list);
    snprintf(row->verdict, sizeof row->verdict, ok ? ck->yes : ck->no, up,
             up + down);
    return 0;
}

/* The mean of g over the bins of corr.tsv with lo <= r < hi at point
 * (N, ie, ib), with its counting error sqrt(sum g_err^2) / bins (pairs
 * counted as independent: the error of a Poisson count). */
static void contact_value(const rgpd *d, long N, int ie, int ib, double lo,
                          double hi, double *g, double *err)
{
    *g = *err = NAN;
    char p[256], path[RGD_PATH], rerr[64], *text = NULL;
    size_t n;
    rgpd_name(d, N, ie, ib, p, sizeof p);
    snprintf(path, sizeof path, "%s/runs/%s/corr.tsv", d->out, p);
    if (rgd_read(path, (size_t)64 << 20, &text, &n, rerr, sizeof rerr) != RG_OK)
        return;
    double sg = 0, se = 0;
    int nb = 0;
    for (char *line = text, *next; line && *line; line = next) {
        next = strchr(line, '\n');
        if (next) *next++ = '\0';
        double r, gg, ge;
        if (line[0] == '#' || sscanf(line, "%lf %lf %lf", &r, &gg, &ge) != 3)
            continue;
        if (!(r >= lo && r < hi)) continue;
        sg += gg;
        se += ge * ge;
        nb++;
    }
    free(text);
    if (nb > 0) {
        *g = sg / nb;
        *err = sqrt(se) / nb;
    }
}

/* The contact value of g(r): the mean of corr.tsv's g near contact, with
 * its counting error, at every e; the change from the first to the last e
 * counts beyond the claim's k sigma. */
static int m_contact(const rgcl_claim *cl, const rgpd *d, rgcl_row *row)
{
    const rgcl_check *ck = &cl->check[0];
    const rgp_cfg *c = d->c;
    int ib = rgpd_find_beta(c, ck->beta);
    if (ib < 0) return -1;
    char list[1024] = "";
    double g[RGP_MAX_E], ge[RGP_MAX_E];
    for (int ie = 0; ie < c->ne; ie++) {
        char pm[64];
        contact_value(d, c->N, ie, ib, ck->lo, ck->hi, &g[ie], &ge[ie]);
        add(list, sizeof list, ", ", "e %s: %s", c->e[ie],
            rgcl_pm(pm, sizeof pm, g[ie], ge[ie]));
    }
    snprintf(row->ours, sizeof row->ours,
             "g averaged over 1 ≤ r/d < 1.3, β = 0 (counting errors): %s", list);
    int a = 0, b = c->ne - 1;
    double dg = g[b] - g[a], de = hypot(ge[a], ge[b]);
    if (!isfinite(dg) || !(de > 0)) {
        snprintf(row->verdict, sizeof row->verdict, "%s", cl->none);
        return 0;
    }
    double z = dg / de;
    snprintf(row->verdict, sizeof row->verdict,
             rgcl_differs(z, 3.0)
                 ? (dg > 0 ? "rises from e = %s to %s by %.3f ± %.3f (%.1f "
                             "sigma)"
                           : "falls from e = %s to %s by %.3f ± %.3f (%.1f "
                             "sigma): disagrees")
                 : "no change from e = %s to %s beyond 3 sigma (%+.3f ± %.3f, "
                   "%.1f sigma)",
             c->e[a], c->e[b], fabs(dg), de, z);
    return 0;
}

/* The fraction of cells with lo <= phi <= hi at beta 0, every e. */
static int m_density(const rgcl_claim *cl, const rgpd *d, rgcl_row *row)
{
    const rgcl_check *ck = &cl->check[0];
    const rgp_cfg *c = d->c;
    char list[1024] = "";
    double fmin = 1;
    for (int ie = 0; ie < c->ne; ie++) {
        double fr, sd;
        rgpd_phi_spread(d, c->N, ie, ck->lo, ck->hi, &fr, &sd);
        if (isfinite(fr) && fr < fmin) fmin = fr;
        add(list, sizeof list, ", ", "e %s: %.0f %% (sd %.4f)", c->e[ie],
            100 * fr, sd);
    }
    snprintf(row->ours, sizeof row->ours,
             "cells with 0.003 ≤ φ ≤ 0.017 at β = 0: %s", list);
    snprintf(row->verdict, sizeof row->verdict, "%s",
             fmin >= ck->test.tol ? ck->yes : ck->no);
    return 0;
}

/* The low-velocity asymmetry of P(Omega) at beta 0: Omega_z at the first
 * check's e must be asymmetric and Omega_x not; Omega_z at the third
 * check's e symmetric. */
static int m_vdf_asym(const rgcl_claim *cl, const rgpd *d, rgcl_row *row)
{
    const rgp_cfg *c = d->c;
    const rgcl_check *c0 = &cl->check[0], *c1 = &cl->check[1],
                     *c2 = &cl->check[2];
    int ib = rgpd_find_beta(c, c0->beta);
    int ies[2] = {rgpd_find_e(c, c0->e), rgpd_find_e(c, c2->e)};
    char list[1024] = "";
    double zz = NAN, zx = NAN, z9 = NAN;
    for (int s = 0; s < 2 && ib >= 0; s++) {
        if (ies[s] < 0) continue;
        for (int k = 0; k < 3; k++) {
            double D, De, ch;
            rgpd_vdf_asym(d, c->N, ies[s], ib, c0->quantity, k, c0->hi, &D, &De,
                          &ch);
            if (s == 0 && k == 2) zz = D / De;
            if (s == 0 && k == 0) zx = D / De;
            if (s == 1 && k == 2) z9 = D / De;
            add(list, sizeof list, "; ", "e %s Ω_%c: %+.4f ± %.4f (χ²/pair %.2f)",
                c->e[ies[s]], "xyz"[k], D, De, ch);
        }
    }
    /* Omega_z at every e, and where its asymmetry is significant */
    char every[768] = "", sig[256] = "";
    for (int ie = 0; ib >= 0 && ie < c->ne; ie++) {
        double D, De, ch;
        rgpd_vdf_asym(d, c->N, ie, ib, c0->quantity, 2, c0->hi, &D, &De, &ch);
        add(every, sizeof every, ", ", "e %s: %+.4f ± %.4f (%.1f sigma)",
            c->e[ie], D, De, D / De);
        if (rgcl_differs(D / De, c0->test.k))
            add(sig, sizeof sig, ", ", "%s", c->e[ie]);
    }
    snprintf(row->ours, sizeof row->ours,
             "mean P(−x) − P(x) over 0 < x < 1.5 at β = 0: %s. Ω_z at every "
             "e: %s",
             list, every);
    int asym = rgcl_differs(zz, c0->test.k) && rgcl_consistent(zx, c1->test.k);
    snprintf(row->verdict, sizeof row->verdict,
             "%s (e = 0.5: Ω_z %.1f sigma, Ω_x %.1f sigma); %s (e = 0.9: "
             "Ω_z %.1f sigma). Beyond 3 sigma at e = %s",
             asym ? c0->yes : c0->no, zz, zx,
             rgcl_consistent(z9, c2->test.k) ? c2->yes : c2->no, z9,
             sig[0] ? sig : "none");
    return 0;
}

/* ---------------------------------------------------------------------- */
/* the table                                                               */

#define AGREE(x, t, kk) {RGCL_AGREE, (x), (t), (kk), 0}
#define DIFFER(x, kk) {RGCL_DIFFER, (x), 0, (kk), 0}
#define WITHIN(x, t) {RGCL_WITHIN, (x), (t), 0, 0}

static const rgcl_claim RGCL_TABLE[] = {
    {"lambda_e05", "⟨Λ⟩ at e = 0.5, β = 0 (Fig. 1a)", "about 0.26",
     {{"Lambda_cell", "0.5", "0", 0, 0, 0, AGREE(0.26, 0.005, 2),
       "agrees (%+.4f from 0.26)", "disagrees: %+.4f from 0.26 (%.1f sigma)"}},
     NULL, m_value},
    {"lambda_e1", "⟨Λ⟩ at e = 1, β = 0 differs from 1/3 (Fig. 1a)",
     "below 1/3",
     {{"Lambda_cell", "1", "0", 0, 0, 0, DIFFER(1.0 / 3, 3),
       "confirmed: %+.4f from 1/3 (%.0f sigma)",
       "not resolved: %+.4f from 1/3 (%.1f sigma)"}},
     NULL, m_value},
    {"lambda_peak",
     "⟨Λ⟩(β): strongest correlation near β = 0, monotonic towards β = ±1 "
     "for every e (Fig. 1b)",
     "yes",
     {{"Lambda_cell", NULL, NULL, 0, 0, 0, {RGCL_STEP, 1.0 / 3, 0.25, 2, 0},
       "confirmed for every e", "not for every e (see the steps against)"}},
     NULL, m_step},
    {"lambda_overlap", "⟨Λ⟩(β) of e = 1 and e = 0.99 almost overlap (Fig. 1b)",
     "almost overlap",
     {{"Lambda_cell", "1", NULL, 0, 0, 0, WITHIN(0, 0.01),
       "confirmed (within 0.01)",
       "not confirmed (more than 0.01 apart)"},
      {"Lambda_cell", "0.99", NULL, 0, 0, 0, WITHIN(0, 0.01), NULL, NULL}},
     NULL, m_overlap},
    {"lambda_size", "⟨Λ⟩ at β = 0 the same for N/2 and 2N (Fig. 1b)", "robust",
     {{"Lambda_cell", NULL, "0", 0, 0, 0, WITHIN(0, 0.01),
       "confirmed (within 0.01)",
       "size-dependent by more than 0.01"}},
     NULL, m_sizes},
    {"theta_theory",
     "θ/(θ+T) agrees well with the theory κ(1+β)/(1+2κ−β) ratio (Fig. 2 "
     "inset)",
     "agrees well",
     {{"theta_over_T_cell", NULL, NULL, 0, 0.05, 0, WITHIN(0, 0.02),
       "confirmed (within 0.02 everywhere)",
       "differs by more than 0.02 somewhere"}},
     NULL, m_theory},
    {"gauss_bm", "Gaussian VDFs at e = 1, β = %s (α_C = α_Ω = 2, Fig. 4)",
     "2, 2",
     {{"alpha_C", "1", "-0.999", 0, 0, 0, AGREE(2, 0, 3),
       "confirmed: as Gaussian as the reference (α_C %.1f, α_Ω %.1f sigma "
       "from it)",
       "not as Gaussian as the reference: α_C %.1f sigma, α_Ω %.1f sigma "
       "from it"},
      {"alpha_Omega", "1", "-0.999", 0, 0, 0, AGREE(2, 0, 3), NULL, NULL}},
     "no error bars (the block fits failed: too few samples)", m_gauss},
    {"gauss_bp", "Gaussian VDFs at e = 1, β = %s (α_C = α_Ω = 2, Fig. 4)",
     "2, 2",
     {{"alpha_C", "1", "1", 0, 0, 0, AGREE(2, 0, 3),
       "confirmed: as Gaussian as the reference (α_C %.1f, α_Ω %.1f sigma "
       "from it)",
       "not as Gaussian as the reference: α_C %.1f sigma, α_Ω %.1f sigma "
       "from it"},
      {"alpha_Omega", "1", "1", 0, 0, 0, AGREE(2, 0, 3), NULL, NULL}},
     "no error bars (the block fits failed: too few samples)", m_gauss},
    {"alpha_symmetry",
     "At e = 1, α_C(β) is asymmetric and α_Ω(β) symmetric about β = 0 (Fig. "
     "4)",
     "asymmetric, symmetric",
     {{"alpha_C", "1", NULL, 0, 0, 0, DIFFER(0, 3),
       "α_C asymmetric (confirmed)",
       "α_C not measurably asymmetric"},
      {"alpha_Omega", "1", NULL, 0, 0, 0, AGREE(0, 0, 2),
       "α_Ω symmetric within errors (confirmed)", "α_Ω asymmetric (disagrees)"}},
     "not measured (no error bars on α)", m_symmetry},
    {"alpha_trend", "α_C and α_Ω decrease sharply with inelasticity (Fig. 4)",
     "decrease",
     {{"alpha_C", NULL, NULL, 0, 0, 0, {RGCL_TREND, 0, 0, 0, -1},
       "confirmed (the mean α_C falls at every step of e)",
       "not monotonic in e"}},
     NULL, m_trend_e},
    {"abfit_C_bm", "α = 2 − A(1−e²)^B for C at β = −0.999 (text)",
     "A = %.3f, B = %.3f",
     {{"alpha_C", NULL, "-0.999", 0, 0, 0, AGREE(5.0 / 8, 0, 2),
       "consistent (A %.1f, B %.1f sigma)",
       "differs: A by %.1f sigma, B by %.1f sigma"},
      {"alpha_C", NULL, "-0.999", 0, 0, 0, AGREE(2.0 / 3, 0, 2), NULL, NULL}},
     "not measured", m_abfit},
    {"abfit_C_bp", "α = 2 − A(1−e²)^B for C at β = 1 (text)",
     "A = %.3f, B = %.3f",
     {{"alpha_C", NULL, "1", 0, 0, 0, AGREE(3.0 / 4, 0, 2),
       "consistent (A %.1f, B %.1f sigma)",
       "differs: A by %.1f sigma, B by %.1f sigma"},
      {"alpha_C", NULL, "1", 0, 0, 0, AGREE(1.0, 0, 2), NULL, NULL}},
     "not measured", m_abfit},
    {"abfit_Omega_bp", "α = 2 − A(1−e²)^B for Ω at β = 1 (text)",
     "A = %.3f, B = %.3f",
     {{"alpha_Omega", NULL, "1", 0, 0, 0, AGREE(3.0 / 8, 0, 2),
       "consistent (A %.1f, B %.1f sigma)",
       "differs: A by %.1f sigma, B by %.1f sigma"},
      {"alpha_Omega", NULL, "1", 0, 0, 0, AGREE(7.0 / 8, 0, 2), NULL, NULL}},
     "not measured", m_abfit},
    {"gcc_trend_b0", "G_CC^xx grows with inelasticity at β = %s (Fig. 5)",
     "grows",
     {{"corr.tsv G_CC^xx", NULL, "0", 12, 1.0, 2.0, {RGCL_TREND, 0, 0, 0, +1},
       "confirmed (grows at every step of e)", "grows in %d of %d steps of e"}},
     NULL, m_corr_trend},
    {"gcc_trend_bm", "G_CC^xx grows with inelasticity at β = %s (Fig. 5)",
     "grows",
     {{"corr.tsv G_CC^xx", NULL, "-0.999", 12, 1.0, 2.0, {RGCL_TREND, 0, 0, 0, +1},
       "confirmed (grows at every step of e)", "grows in %d of %d steps of e"}},
     NULL, m_corr_trend},
    {"contact",
     "g(r) featureless, its contact value rising slightly as e falls (text)",
     "slight rise",
     {{"corr.tsv g", NULL, "0", 1, 1.0, 1.3, {RGCL_SHOW, 0, 0, 0, 0},
       NULL, NULL}},
     "not measured", m_contact},
    {"density",
     "local φ between 0.003 and 0.017 in about 90 % of cells, the same for "
     "every e; no clustering (Fig. 2)",
     "about 90 %",
     {{"hist_phi.tsv", NULL, "0", 0, 0.003, 0.017, {RGCL_ATLEAST, 0, 0.85, 0, 0},
       "confirmed (at least 85 % for every e)",
       "fewer cells in the range than the paper's"}},
     NULL, m_density},
    {"omega_asym",
     "The low-velocity part of P(Ω_z) is slightly asymmetric at e = 0.5, β "
     "= 0; Ω_x, Ω_y and e > 0.7 are not (Fig. 3b)",
     "asymmetric",
     {{"vdf_Omega.tsv", "0.5", "0", 0, 0, 1.5, DIFFER(0, 3),
       "asymmetry confirmed",
       "asymmetry not resolved"},
      {"vdf_Omega.tsv", "0.5", "0", 0, 0, 0, AGREE(0, 0, 3), NULL, NULL},
      {"vdf_Omega.tsv", "0.9", "0", 0, 0, 0, AGREE(0, 0, 3),
       "absent at e = 0.9 as the paper says",
       "but also present at e = 0.9, where the paper sees none"}},
     NULL, m_vdf_asym},
};

size_t rgcl_count(void) { return sizeof RGCL_TABLE / sizeof *RGCL_TABLE; }

const rgcl_claim *rgcl_at(size_t k)
{
    return k < rgcl_count() ? &RGCL_TABLE[k] : NULL;
}

int rgcl_evaluate(size_t k, const rgpd *d, rgcl_row *row)
{
    const rgcl_claim *cl = rgcl_at(k);
    if (!cl) return 0;
    memset(row, 0, sizeof *row);
    snprintf(row->claim, sizeof row->claim, "%s", cl->claim);
    snprintf(row->paper, sizeof row->paper, "%s", cl->paper);
    return cl->measure(cl, d, row) == 0;
}

void rgcl_rules_text(const rgp_cfg *c, char *buf, size_t len)
{
    const rgcl_test *agree = &RGCL_TABLE[0].check[0].test,
                    *differ = &RGCL_TABLE[1].check[0].test,
                    *step = &RGCL_TABLE[2].check[0].test;
    snprintf(buf, len,
             "Rules for the verdicts: a value \"about X\" agrees when it is "
             "within %g + %g sigma of X; a difference or a trend counts "
             "when it exceeds %g sigma (%g sigma for a step between "
             "neighbouring points); errors are one standard error from "
             "independent blocks of each run (cell-wise Lambda, "
             "temperatures) or from the scatter of the tail fits of %d "
             "independent blocks (alpha). Runs of %g + %g collisions per "
             "particle at N = %ld.",
             agree->tol, agree->k, differ->k, step->k, 8, c->warmup,
             c->collisions, c->N);
}

/* ---------------------------------------------------------------------- */
/* Fig. 4: the tail-fit windows of every run                              */

const double RGCL_WIN_XMIN[RGCL_NWIN_XMIN] = {1.5, 2.0, 2.5, 3.0, 3.5};
const double RGCL_WIN_CUT[RGCL_NWIN_CUT] = {20.0, 100.0};

int rgcl_tail_window(const rgpd *d, const char *p, const char *what,
                     const char *comp, double x_min, double cut,
                     double *alpha, double *err, double *x_hi)
{
    double a = NAN, e = NAN, h = NAN;
    char path[RGD_PATH], rerr[64], *text = NULL;
    size_t n;
    int found = 0;
    snprintf(path, sizeof path, "%s/runs/%s/tailfit.tsv", d->out, p);
    if (rgd_read(path, (size_t)64 << 20, &text, &n, rerr, sizeof rerr) == RG_OK) {
        for (char *line = text, *next; line && *line && !found; line = next) {
            next = strchr(line, '\n');
            if (next) *next++ = '\0';
            if (line[0] == '#') continue;
            char *f[14];
            int k = 0;
            for (char *q = line; k < 14 && q;) {
                f[k++] = q;
                q = strchr(q, '\t');
                if (q) *q++ = '\0';
            }
            if (k < 13 || strcmp(f[0], what) != 0 || strcmp(f[1], comp) != 0 ||
                strcmp(f[4], "all") != 0 || rgtsv_num(f[2]) != x_min ||
                rgtsv_num(f[3]) != cut)
                continue;
            a = rgtsv_num(f[5]);
            e = rgtsv_num(f[6]);
            h = rgtsv_num(f[11]);
            found = 1;
        }
        free(text);
    }
    if (alpha) *alpha = a;
    if (err) *err = e;
    if (x_hi) *x_hi = h;
    return found ? 0 : -1;
}

rg_status rgcl_window_abfit(const rgpd *d, int ib, const char *what,
                            const char *comp, double x_min, double cut,
                            rga_abfit *f)
{
    const rgp_cfg *c = d->c;
    double ev[RGP_MAX_E], al[RGP_MAX_E], er[RGP_MAX_E];
    for (int ie = 0; ie < c->ne; ie++) {
        char p[256];
        rgpd_name(d, c->N, ie, ib, p, sizeof p);
        ev[ie] = rgtsv_num(c->e[ie]);
        rgcl_tail_window(d, p, what, comp, x_min, cut, &al[ie], &er[ie], NULL);
        if (rgpd_steady(d, c->N, ie, ib) != 1) al[ie] = NAN;
    }
    return rga_ab_fit(c->ne, ev, al, er, f);
}

void rgcl_tail_drift(const rgpd *d, const char *p, const char *what,
                     double cut, double *slope, double *err)
{
    double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
    int n = 0;
    for (int k = 0; k < RGCL_NWIN_XMIN; k++) {
        double a, e;
        if (rgcl_tail_window(d, p, what, "pooled", RGCL_WIN_XMIN[k], cut, &a,
                             &e, NULL) != 0 ||
            !isfinite(a) || !(e > 0))
            continue;
        double w = 1 / (e * e), x = RGCL_WIN_XMIN[k];
        S += w, Sx += w * x, Sy += w * a, Sxx += w * x * x, Sxy += w * x * a;
        n++;
    }
    double det = S * Sxx - Sx * Sx;
    *slope = *err = NAN;
    if (n < 3 || !(det > 0)) return;
    *slope = (S * Sxy - Sx * Sy) / det;
    *err = sqrt(S / det);
}

int rgcl_local_exponent(const rgpd *d, const char *p, const char *file,
                        double width, double min_count, rga_tail_local_pt *pt,
                        int max)
{
    char path[RGD_PATH], rerr[64], *text = NULL;
    size_t n;
    snprintf(path, sizeof path, "%s/runs/%s/%s", d->out, p, file);
    if (rgd_read(path, (size_t)64 << 20, &text, &n, rerr, sizeof rerr) != RG_OK)
        return -1;
    /* the pooled block (gnuplot index 3): x P err dP count ... */
    enum { MAXROW = 4096 };
    double *xs = malloc(3 * MAXROW * sizeof *xs), *cs = xs + MAXROW,
           *ks = xs + 2 * MAXROW;
    if (!xs) {
        free(text);
        return -1;
    }
    int nr = 0, block = 0, blank = 0;
    for (char *line = text, *next; line && *line; line = next) {
        next = strchr(line, '\n');
        if (next) *next++ = '\0';
        if (line[0] == '#') continue;
        if (line[0] == '\0') {
            if (++blank == 2 && nr == 0) block++;
            else if (blank == 2) break; /* the end of the pooled block */
            continue;
        }
        blank = 0;
        if (block != 3 || nr == MAXROW) continue;
        double v[5];
        char *q = line;
        int k = 0;
        for (; k < 5; k++) {
            char *e;
            v[k] = strtod(q, &e);
            if (e == q) break;
            q = e;
        }
        if (k < 5 || !(v[1] > 0) || !(v[4] > 0)) continue;
        xs[nr] = v[0], cs[nr] = v[4], ks[nr] = v[4] / v[1];
        nr++;
    }
    free(text);
    if (nr < 4) {
        free(xs);
        return -1;
    }
    /* equal bins: the width is the least spacing, norm = count / P the
     * same in every bin (vdf.h) */
    double w = HUGE_VAL, K = 0, R = 0;
    for (int i = 1; i < nr; i++)
        if (xs[i] - xs[i - 1] > 1e-9) w = fmin(w, xs[i] - xs[i - 1]);
    for (int i = 0; i < nr; i++) {
        K += ks[i] / nr;
        R = fmax(R, fabs(xs[i]) + 0.5 * w);
    }
    int half = w < HUGE_VAL ? (int)ceil(R / w - 1e-6) : 0;
    rga_vdf_bin *b = half >= 2 && half <= 100000
                         ? calloc((size_t)(2 * half), sizeof *b)
                         : NULL;
    if (!b) {
        free(xs);
        return -1;
    }
    for (int j = 0; j < 2 * half; j++) {
        b[j].x_lo = (j - half) * w;
        b[j].x_hi = (j - half + 1) * w;
        b[j].x = 0.5 * (b[j].x_lo + b[j].x_hi);
        b[j].norm = K;
    }
    for (int i = 0; i < nr; i++) {
        int j = (int)floor(xs[i] / w) + half;
        if (j >= 0 && j < 2 * half) b[j].count += cs[i];
    }
    free(xs);
    int np = rga_tail_local(b, 2 * half, width, min_count, pt, max);
    free(b);
    return np;
}

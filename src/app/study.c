/*
 * study.c - the friction study's trends against mu (see study.h).
 */
#include "study.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "claims.h"
#include "paper.h"

void rgst_trend_of(const double *x, const double *err, const int *use,
                   size_t n, double k, double kstep, rgst_trend *t)
{
    memset(t, 0, sizeof *t);
    t->first = t->last = t->big = t->big_to = -1;
    t->delta = t->sigma = t->z = NAN;
    t->has_err = 1;
    for (size_t i = 0; i < n; i++) {
        if (!use[i] || !isfinite(x[i])) continue;
        if (!(isfinite(err[i]) && err[i] > 0)) t->has_err = 0;
        if (t->first < 0) t->first = (int)i;
        t->last = (int)i;
        t->n++;
    }
    if (t->n < 2) {
        t->has_err = 0;
        return;
    }
    t->delta = x[t->last] - x[t->first];
    if (t->has_err) {
        t->sigma = hypot(err[t->first], err[t->last]);
        t->z = fabs(t->delta) / t->sigma;
        t->dir = t->z > k ? (t->delta > 0 ? 1 : -1) : 0;
    } else {
        t->dir = t->delta > 0 ? 1 : t->delta < 0 ? -1 : 0;
    }
    /* the steps between neighbouring points used */
    double bigstep = -1;
    int prev = -1;
    for (size_t i = 0; i < n; i++) {
        if (!use[i] || !isfinite(x[i])) continue;
        if (prev >= 0) {
            double step = x[i] - x[prev];
            if (fabs(step) > bigstep) {
                bigstep = fabs(step);
                t->big = prev;
                t->big_to = (int)i;
            }
            if (t->has_err) {
                double s = kstep * hypot(err[i], err[prev]);
                if (t->dir != 0 && step * t->dir < -s) t->against++;
                if (t->dir == 0 && fabs(step) > s) t->wiggles++;
            }
        }
        prev = (int)i;
    }
}

void rgst_trend_text(const rgst_trend *t, const double *x, const double *err,
                     const char *const *at, char *buf, size_t len)
{
    if (t->n < 2) {
        snprintf(buf, len, "too few points to tell (%d)", t->n);
        return;
    }
    char a[64], b[64];
    rgcl_pm(a, sizeof a, x[t->first], err[t->first]);
    rgcl_pm(b, sizeof b, x[t->last], err[t->last]);
    const char *fa = at[t->first], *la = at[t->last];
    size_t n;
    if (!t->has_err) {
        snprintf(buf, len,
                 "%s at μ = %s than at μ = %s (%s against %s; no error bars, "
                 "so not judged)",
                 t->dir > 0 ? "higher" : t->dir < 0 ? "lower" : "the same",
                 la, fa, b, a);
        return;
    }
    if (t->dir == 0) {
        n = (size_t)snprintf(buf, len,
                             "no change beyond the error bars: %s at μ = %s, "
                             "%s at μ = %s (%+.3g, %.1f sigma)",
                             a, fa, b, la, t->delta, t->z);
        if (t->wiggles && n < len)
            snprintf(buf + n, len - n,
                     ", but not flat in between (%d step%s beyond %g sigma; "
                     "the largest between μ = %s and %s)",
                     t->wiggles, t->wiggles == 1 ? "" : "s", RGST_KSTEP,
                     at[t->big], at[t->big_to]);
        return;
    }
    n = (size_t)snprintf(buf, len, "%s with μ: %s at μ = %s to %s at μ = %s "
                                   "(%+.3g, %.1f sigma)",
                         t->dir > 0 ? "rises" : "falls", a, fa, b, la,
                         t->delta, t->z);
    if (n >= len) return;
    if (t->against)
        snprintf(buf + n, len - n,
                 ", not monotonically (%d step%s %s by more than %g sigma)",
                 t->against, t->against == 1 ? "" : "s",
                 t->dir > 0 ? "down" : "up", RGST_KSTEP);
    else if (t->big >= 0)
        snprintf(buf + n, len - n, ", most between μ = %s and %s",
                 at[t->big], at[t->big_to]);
}

/* ---------------------------------------------------------------------- */
/* the observables                                                        */

static const rgst_obs OBS[] = {
    {"lambda", "⟨cos²Ψ⟩ (cell-wise)", "Lambda_cell", 0, 0, 0, 0},
    {"theta", "θ/(θ+T) (cell-wise)", "theta_over_T_cell", 1, 0, 0, 0},
    {"alpha_C", "α_C", "alpha_C", 0, 0, 0, 0},
    {"alpha_Omega", "α_Ω", "alpha_Omega", 0, 0, 0, 0},
    {"T", "T / (γ̇d)²", "T", 0, 0, 0, 0},
    {"sliding", "fraction of sliding collisions", "sliding_fraction", 0, 0, 0, 0},
    {"diss_t", "tangential share of the dissipation", "dissipation_tangential", 2,
     0, 0, 0},
    {"gcc", "G_CC^xx / ⟨C_x²⟩ over 1 ≤ r/d < 2", NULL, 3, 12, 1.0, 2.0},
    {"contact", "g(r) over 1 ≤ r/d < 1.3", NULL, 3, 1, 1.0, 1.3},
};
#define NOBS (sizeof OBS / sizeof *OBS)

size_t rgst_nobs(void) { return NOBS; }
const rgst_obs *rgst_obs_at(size_t k) { return k < NOBS ? &OBS[k] : NULL; }

void rgst_measure(const rgpd *d, size_t k, int ie, int ib, double *x,
                  double *err, int *steady)
{
    const rgp_cfg *c = d->c;
    const rgst_obs *o = &OBS[k];
    for (int im = 0; im < c->nmu; im++) {
        char p[256], ek[64];
        rgp_point_name_mu(c->N, c->e[ie], c->beta[ib], c->mu[im], p, sizeof p);
        steady[im] = rgpd_steady_at(d, p);
        x[im] = err[im] = NAN;
        if (o->kind == 3) {
            x[im] = rgpd_corr_mean_at(d, p, o->col, o->lo, o->hi);
            continue;
        }
        double v = rgpd_val_at(d, p, o->key);
        snprintf(ek, sizeof ek, "%s_err", o->key);
        double e = rgpd_val_at(d, p, ek);
        if (o->kind == 1) {
            x[im] = rgcl_frac(v);
            err[im] = rgcl_frac_err(v, e);
        } else if (o->kind == 2) {
            double all = rgpd_val_at(d, p, "dissipation_rate");
            x[im] = all > 0 ? v / all : (double)NAN;
        } else {
            x[im] = v;
            err[im] = e;
        }
    }
}

void rgst_sentence(const rgpd *d, size_t k, int ie, int ib, char *buf,
                   size_t len, rgst_trend *tout)
{
    const rgp_cfg *c = d->c;
    double x[RGP_MAX_MU], er[RGP_MAX_MU];
    int st[RGP_MAX_MU], use[RGP_MAX_MU];
    const char *at[RGP_MAX_MU];
    rgst_measure(d, k, ie, ib, x, er, st);
    char out[256] = "";
    for (int im = 0; im < c->nmu; im++) {
        at[im] = strcmp(c->mu[im], "inf") == 0 ? "∞" : c->mu[im];
        use[im] = st[im] != 0;
        if (st[im] == 0 && isfinite(x[im]))
            snprintf(out + strlen(out), sizeof out - strlen(out), "%s%s",
                     out[0] ? ", " : "", at[im]);
    }
    rgst_trend t;
    rgst_trend_of(x, er, use, (size_t)c->nmu, RGST_K, RGST_KSTEP, &t);
    rgst_trend_text(&t, x, er, at, buf, len);
    size_t n = strlen(buf);
    if (out[0] && n < len)
        snprintf(buf + n, len - n, " (left out, not steady: μ = %s)", out);
    if (tout) *tout = t;
}

/*
 * hcs.c - the cooling-state study's measurements and claims (see hcs.h).
 */
#include "hcs.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "claims.h"
#include "durable.h"
#include "hcsstat.h"
#include "stats.h"

/* columns of hcs_series.tsv after k and t */
enum { C_T, C_TH, C_R, C_L, C_P2, C_P4, C_A20, C_A02, C_A11, NCOL };

typedef struct {
    size_t n;
    double *x[NCOL]; /* [n] each */
} series;

static void series_free(series *s)
{
    for (int j = 0; j < NCOL; j++) free(s->x[j]);
    memset(s, 0, sizeof *s);
}

/* OUT/runs/<name>/hcs_series.tsv: 0, or -1 when missing or malformed */
static int series_read(const rgpd *d, const char *name, series *s)
{
    char path[RGD_PATH], *text = NULL, err[256];
    size_t n;
    memset(s, 0, sizeof *s);
    snprintf(path, sizeof path, "%s/runs/%s/hcs_series.tsv", d->out, name);
    if (rgd_read(path, 1u << 28, &text, &n, err, sizeof err) != RG_OK) return -1;
    size_t rows = 0;
    for (size_t i = 0; i < n; i++) rows += text[i] == '\n';
    for (int j = 0; j < NCOL; j++) s->x[j] = malloc((rows + 1) * sizeof(double));
    int bad = 0;
    for (int j = 0; j < NCOL; j++) bad |= !s->x[j];
    for (char *line = text, *next; !bad && line && *line; line = next) {
        next = strchr(line, '\n');
        if (next) *next++ = '\0';
        /* comments, and the line of column names */
        if (line[0] == '#' || !line[0] || line[0] == 'k') continue;
        char *p = line, *end;
        strtod(p, &end); /* k */
        strtod(end, &p); /* t */
        for (int j = 0; j < NCOL; j++) {
            s->x[j][s->n] = strtod(p, &end);
            if (end == p) bad = 1;
            p = end;
        }
        s->n++;
    }
    free(text);
    if (bad || s->n < 4) {
        series_free(s);
        return -1;
    }
    return 0;
}

/* mean of x[lo, hi) with its blocking error */
static rg_estimate part(const double *x, size_t lo, size_t hi)
{
    return rgst_block_mean(x + lo, hi > lo ? hi - lo : 0);
}

/* third quarter against fourth, in sigmas */
static double quarter_z(const double *x, size_t n)
{
    rg_estimate a = part(x, n / 2, 3 * n / 4), b = part(x, 3 * n / 4, n);
    return (a.mean - b.mean) / hypot(a.err, b.err);
}

/* -d ln T/ds over configurations [lo, hi): the mean of the increments
 * -(ln T_{k+1} - ln T_k)/ds with its blocking error */
static rg_estimate rate(const double *T, size_t lo, size_t hi, double ds)
{
    if (hi <= lo + 1) return (rg_estimate){NAN, NAN, 0};
    double *g = malloc((hi - lo) * sizeof *g);
    if (!g) return (rg_estimate){NAN, NAN, 0};
    for (size_t k = lo; k + 1 < hi; k++)
        g[k - lo] = -(log(T[k + 1]) - log(T[k])) / ds;
    rg_estimate e = rgst_block_mean(g, hi - lo - 1);
    free(g);
    return e;
}

/* the settling time of x in collisions per particle (+inf: not settled,
 * also when its last two quarters differ: the second half still drifts) */
static double settle_s(const double *x, size_t n, double ds)
{
    if (!rgcl_consistent(quarter_z(x, n), RGHCS_KZ)) return INFINITY;
    rg_estimate f = part(x, n / 2, n);
    size_t k = rga_hcs_settle(x, n, RGHCS_WIN, f.mean, f.err, RGHCS_K);
    return k > n / 2 ? (double)INFINITY : (double)k * ds;
}

static void from_series(const rgpd *d, rghcs_pt *p, double ds)
{
    series s;
    p->settle_r = p->settle_L = p->z_r = p->z_L = p->z_a20 = NAN;
    p->zeta = p->zeta_err = p->zeta3 = p->zeta3_err = p->zeta4 =
        p->zeta4_err = NAN;
    if (series_read(d, p->name, &s) != 0) return;
    size_t n = s.n;
    if (!p->driven) {
        p->settle_r = settle_s(s.x[C_R], n, ds);
        p->settle_L = settle_s(s.x[C_L], n, ds);
    }
    p->z_r = quarter_z(s.x[C_R], n);
    p->z_L = quarter_z(s.x[C_L], n);
    p->z_a20 = quarter_z(s.x[C_A20], n);
    rg_estimate z = rate(s.x[C_T], n / 2, n, ds),
                z3 = rate(s.x[C_T], n / 2, 3 * n / 4 + 1, ds),
                z4 = rate(s.x[C_T], 3 * n / 4, n, ds);
    p->zeta = z.mean, p->zeta_err = z.err;
    p->zeta3 = z3.mean, p->zeta3_err = z3.err;
    p->zeta4 = z4.mean, p->zeta4_err = z4.err;
    series_free(&s);
}

int rghcs_measure(const rgpd *d, int idx, rghcs_pt *p)
{
    const rgp_cfg *c = d->c;
    const char *e, *b;
    memset(p, 0, sizeof *p);
    p->idx = idx;
    p->driven = rgp_point_driven(c, idx);
    rgp_point(c, idx, &p->N, &e, &b);
    p->e = atof(e);
    p->beta = atof(b);
    rgp_point_dir(c, idx, p->name, sizeof p->name);
    const char *nm = p->name;
    if (!isfinite(rgpd_val_at(d, nm, "N"))) return -1;
    static const char *const key[] = {"hcs_theta_over_T", "hcs_Lambda",
                                      "hcs_P2", "hcs_P4", "hcs_a20",
                                      "hcs_a02", "hcs_a11"};
    double *dst[][2] = {{&p->r, &p->r_err},     {&p->L, &p->L_err},
                        {&p->P2, &p->P2_err},   {&p->P4, &p->P4_err},
                        {&p->a20, &p->a20_err}, {&p->a02, &p->a02_err},
                        {&p->a11, &p->a11_err}};
    for (size_t k = 0; k < sizeof key / sizeof *key; k++) {
        char ek[64];
        snprintf(ek, sizeof ek, "%s_err", key[k]);
        *dst[k][0] = rgpd_val_at(d, nm, key[k]);
        *dst[k][1] = rgpd_val_at(d, nm, ek);
    }
    p->flow2 = rgpd_val_at(d, nm, "flow_share_max");
    p->flow2_hom = rgpd_val_at(d, nm, "flow_share_homogeneous");
    p->flow4 = rgpd_val_at(d, nm, "flow_share_4_max");
    p->flow4_hom = rgpd_val_at(d, nm, "flow_share_4_homogeneous");
    p->run_s = rgpd_val_at(d, nm, "collisions_per_particle");
    double ds = rgpd_val_at(d, nm, "sample_every");
    p->r_th = p->driven ? rga_hcs_white_theta_over_T(c->kappa, p->beta)
                        : rga_hcs_theta_over_T(c->kappa, p->e, p->beta);
    p->a2_smooth = p->driven ? rga_hcs_a2_white(p->e) : rga_hcs_a2_cooling(p->e);
    p->zeta_th = rga_hcs_cooling_rate(c->kappa, p->e, p->beta, p->r);
    from_series(d, p, isfinite(ds) && ds > 0 ? ds : 1.0);
    return 0;
}

void rghcs_points_text(const rgpd *d, sbuf *b)
{
    sb_puts(b, "driven\tN\te\tbeta\tr\tr_err\tr_th\tLambda\tLambda_err\tP2"
               "\tP2_err\tP4\tP4_err\ta20\ta20_err\ta02\ta02_err\ta11"
               "\ta11_err\ta2_smooth\tsettle_r\tsettle_L\tzeta\tzeta_err"
               "\tzeta_th\tflow2\tflow2_hom\tflow4\tflow4_hom\tname\n");
    for (int i = 0; i < rgp_npoints(d->c); i++) {
        rghcs_pt p;
        if (rghcs_measure(d, i, &p) != 0) continue;
        double v[] = {p.r,     p.r_err,   p.r_th,      p.L,        p.L_err,
                      p.P2,    p.P2_err,  p.P4,        p.P4_err,   p.a20,
                      p.a20_err, p.a02,   p.a02_err,   p.a11,      p.a11_err,
                      p.a2_smooth, p.settle_r, p.settle_L, p.zeta, p.zeta_err,
                      p.zeta_th, p.flow2, p.flow2_hom, p.flow4,   p.flow4_hom};
        sb_printf(b, "%d\t%ld\t%g\t%g", p.driven, p.N, p.e, p.beta);
        for (size_t k = 0; k < sizeof v / sizeof *v; k++)
            sb_printf(b, "\t%.6g", v[k]);
        sb_printf(b, "\t%s\n", p.name);
    }
}

/* ---------------------------------------------------------------------- */
/* the claims                                                              */

/* the points of the grid at N, cooling or driven, in grid order */
static int grid_points(const rgpd *d, int driven, rghcs_pt *pt)
{
    int g = d->c->ne * d->c->nbeta, m = 0;
    for (int j = 0; j < g; j++) {
        int idx = 1 + j + (driven ? g : 0);
        if (rghcs_measure(d, idx, &pt[j]) == 0) m++;
        else pt[j].N = 0;
    }
    return m;
}

#define CAT(buf, ...)                                                       \
    snprintf((buf) + strlen(buf), sizeof(buf) - strlen(buf), __VA_ARGS__)

static double settled_of(const rghcs_pt *p)
{
    return fmax(p->settle_r, p->settle_L);
}

/* 1. time-independent values: the last two quarters agree */
static void claim_steady(const rghcs_pt *pt, int g, rghcs_claim *cl)
{
    int used = 0, ok = 0, unsettled = 0;
    for (int j = 0; j < g; j++) {
        const rghcs_pt *p = &pt[j];
        if (!p->N) continue;
        if (!isfinite(settled_of(p))) {
            unsettled++;
            continue;
        }
        used++;
        int good = rgcl_consistent(p->z_r, RGHCS_KZ) &&
                   rgcl_consistent(p->z_L, RGHCS_KZ) &&
                   rgcl_consistent(p->z_a20, RGHCS_KZ);
        ok += good;
        if (!good)
            CAT(cl->ours, "e %g β %g drifts (θ/T %+.1fσ, ⟨cos²Ψ⟩ %+.1fσ, "
                          "a20 %+.1fσ); ",
                p->e, p->beta, p->z_r, p->z_L, p->z_a20);
    }
    CAT(cl->ours, "of %d cooling runs settled within the run, %d have θ/T, "
                  "⟨cos²Ψ⟩ and a20 equal in the third and fourth quarters "
                  "within %gσ; %d did not settle within the run",
        used, ok, RGHCS_KZ, unsettled);
    cl->holds = used == 0 ? -1 : ok >= used - used / 10;
    snprintf(cl->verdict, sizeof cl->verdict, "%s",
             cl->holds < 0 ? "not judged: no run settled"
             : cl->holds  ? "confirmed: the scaled values are stationary in "
                            "the cooling state (at most one run in ten "
                            "drifts)"
                          : "not confirmed: more than one run in ten still "
                            "drifts in its last half");
}

/* 2. mostly perpendicular: <cos^2 Psi> below 1/3 */
static void claim_perp(const rghcs_pt *pt, int g, rghcs_claim *cl)
{
    int below = 0, above = 0, same = 0;
    char where[1024] = "";
    for (int j = 0; j < g; j++) {
        const rghcs_pt *p = &pt[j];
        if (!p->N || !isfinite(p->L)) continue;
        double z = rgcl_zscore(p->L, p->L_err, 1.0 / 3);
        if (z < -RGHCS_KZ) below++;
        else if (z > RGHCS_KZ) {
            above++;
            CAT(where, "%s(e %g, β %g: %.4f ± %.2g)", above > 1 ? ", " : "",
                p->e, p->beta, p->L, p->L_err);
        } else same++;
    }
    int n = below + above + same;
    CAT(cl->ours, "cooling runs at N %ld: ⟨cos²Ψ⟩ below 1/3 by more than "
                  "%gσ at %d of %d points, above at %d%s%s, consistent with "
                  "1/3 at %d",
        pt[0].N, RGHCS_KZ, below, n, above, above ? ": " : "", where, same);
    cl->holds = n == 0 ? -1 : below > n / 2 && above <= n / 4;
    snprintf(cl->verdict, sizeof cl->verdict, "%s",
             cl->holds < 0 ? "not judged: no data"
             : cl->holds  ? "confirmed: below 1/3 at most points, above only "
                            "where listed"
                          : "not confirmed: below 1/3 at no more than half "
                            "the points, or above at more than a quarter");
}

/* 3. the smooth limit is singular (beta -0.999) */
static void claim_singular(const rgpd *d, const rghcs_pt *pt, rghcs_claim *cl)
{
    int ib = rgpd_find_beta(d->c, "-0.999"), n = 0, ok = 0;
    for (int ie = 0; ib >= 0 && ie < d->c->ne; ie++) {
        const rghcs_pt *p = &pt[ie * d->c->nbeta + ib];
        if (!p->N) continue;
        n++;
        double za = rgcl_zscore(p->a20, p->a20_err, p->a2_smooth);
        double zl = rgcl_zscore(p->L, p->L_err, 1.0 / 3);
        int dif = rgcl_differs(za, RGHCS_KZ) && rgcl_differs(zl, RGHCS_KZ);
        ok += dif;
        CAT(cl->ours, "e %g: a20 %.4f ± %.2g against smooth %.4f (%+.1fσ), "
                      "⟨cos²Ψ⟩ %.4f ± %.2g against 1/3 (%+.1fσ)%s; ",
            p->e, p->a20, p->a20_err, p->a2_smooth, za, p->L, p->L_err, zl,
            isfinite(settled_of(p)) ? "" : " (not settled within the run)");
    }
    cl->holds = n == 0 ? -1 : ok == n;
    snprintf(cl->verdict, sizeof cl->verdict, "%s",
             cl->holds < 0 ? "not judged: no point at β = −0.999"
             : cl->holds
                 ? "confirmed: at β = −0.999 both a20 and ⟨cos²Ψ⟩ differ from "
                   "the smooth values by more than 3σ at every e"
                 : "not confirmed at every e (see the values)");
}

/* 4. the settling time grows sharply toward smooth spheres and hardly
 * depends on e: settle(-0.999) >= 5 settle(0) at every e (each floored
 * at one window; a run not settled within its length counts as longer),
 * and across e at each beta <= 0 where every e settled, the largest over
 * the smallest at most 2 */
static void claim_settle(const rgpd *d, const rghcs_pt *pt, rghcs_claim *cl)
{
    const rgp_cfg *c = d->c;
    int i0 = rgpd_find_beta(c, "0"), i1 = rgpd_find_beta(c, "-0.999");
    double floor_s = RGHCS_WIN * RGP_HCS_SAMPLE;
    int sharp = 0, n = 0, flat = 0, nb = 0;
    for (int ie = 0; ie < c->ne && i0 >= 0 && i1 >= 0; ie++) {
        const rghcs_pt *a = &pt[ie * c->nbeta + i1], *b = &pt[ie * c->nbeta + i0];
        if (!a->N || !b->N) continue;
        double sa = fmax(settled_of(a), floor_s), sb = fmax(settled_of(b), floor_s);
        if (!isfinite(sb)) { /* no reference: this e is not judged */
            CAT(cl->ours, "e %g: β = 0 not settled; ", a->e);
            continue;
        }
        n++;
        sharp += sa >= 5 * sb;
        CAT(cl->ours, "e %g: %s%g at β = −0.999, %g at β = 0; ", a->e,
            isfinite(sa) ? "" : "more than ", isfinite(sa) ? sa : a->run_s / 2,
            sb);
    }
    CAT(cl->ours, "across e (largest/smallest): ");
    for (int ib = 0; ib < c->nbeta; ib++) {
        if (atof(c->beta[ib]) > 0) continue;
        double lo = INFINITY, hi = 0;
        int m = 0;
        for (int ie = 0; ie < c->ne; ie++) {
            const rghcs_pt *p = &pt[ie * c->nbeta + ib];
            if (!p->N) continue;
            double s = fmax(settled_of(p), floor_s);
            lo = fmin(lo, s), hi = fmax(hi, s), m++;
        }
        if (m < 2) continue;
        if (!isfinite(hi)) {
            CAT(cl->ours, "β %s: not all settled; ", c->beta[ib]);
            continue;
        }
        nb++;
        flat += hi <= 2 * lo;
        CAT(cl->ours, "β %s: %.2g; ", c->beta[ib], hi / lo);
    }
    cl->holds = n == 0 || nb == 0 ? -1 : sharp == n && flat == nb;
    snprintf(cl->verdict, sizeof cl->verdict,
             "%s: the settling time is %s 5 times longer at β = −0.999 than "
             "at β = 0 at %d of %d e, and within a factor 2 across e at %d of "
             "%d β ≤ 0",
             cl->holds < 0 ? "not judged" : cl->holds ? "confirmed" : "not confirmed",
             "at least", sharp, n, flat, nb);
}

/* 5. driven: the smooth limit is regular */
static void claim_regular(const rgpd *d, const rghcs_pt *cool,
                          const rghcs_pt *drv, rghcs_claim *cl)
{
    int ib = rgpd_find_beta(d->c, "-0.999"), n = 0, ok = 0;
    for (int ie = 0; ib >= 0 && ie < d->c->ne; ie++) {
        const rghcs_pt *p = &drv[ie * d->c->nbeta + ib],
                       *q = &cool[ie * d->c->nbeta + ib];
        if (!p->N) continue;
        n++;
        int ag = rgcl_agrees(p->a20, p->a20_err, p->a2_smooth, RGHCS_A2TOL,
                             RGHCS_KZ);
        ok += ag;
        CAT(cl->ours, "e %g: driven a20 %.4f ± %.2g against smooth white "
                      "noise %.4f; cooling %.4f ± %.2g against %.4f; ",
            p->e, p->a20, p->a20_err, p->a2_smooth, q->a20, q->a20_err,
            q->a2_smooth);
    }
    cl->holds = n == 0 ? -1 : ok == n;
    snprintf(cl->verdict, sizeof cl->verdict,
             "%s: the driven a20 at β = −0.999 agrees with the smooth "
             "first-Sonine value (within %g + %gσ) at %d of %d e",
             cl->holds < 0 ? "not judged" : cl->holds ? "confirmed" : "not confirmed",
             RGHCS_A2TOL, RGHCS_KZ, ok, n);
}

/* 6. theta/T against the closure, Haff's law (a constant cooling rate per
 * collision) */
static void claim_theory(const rghcs_pt *cool, const rghcs_pt *drv, int g,
                         rghcs_claim *cl)
{
    int nc = 0, okc = 0, nd = 0, okd = 0, nh = 0, okh = 0;
    double dmin = INFINITY, dmax = -INFINITY, hmin = INFINITY, hmax = -INFINITY;
    for (int j = 0; j < g; j++) {
        const rghcs_pt *p = &cool[j], *q = &drv[j];
        if (p->N && isfinite(p->r) && isfinite(p->r_th) &&
            isfinite(settled_of(p))) {
            nc++;
            okc += rgcl_agrees(p->r, p->r_err, p->r_th, RGHCS_TOL * p->r_th,
                               RGHCS_KZ);
            double dev = p->r / p->r_th - 1;
            dmin = fmin(dmin, dev), dmax = fmax(dmax, dev);
            double z = (p->zeta3 - p->zeta4) / hypot(p->zeta3_err, p->zeta4_err);
            nh++;
            okh += rgcl_consistent(z, RGHCS_KZ);
            double hr = p->zeta / p->zeta_th;
            hmin = fmin(hmin, hr), hmax = fmax(hmax, hr);
        }
        if (q->N && isfinite(q->r) && q->beta > -0.9) { /* spins that
                                                           relax */
            nd++;
            okd += rgcl_agrees(q->r, q->r_err, q->r_th, RGHCS_TOL * q->r_th,
                               RGHCS_KZ);
        }
    }
    CAT(cl->ours, "cooling θ/T within %.0f%% + %gσ of Huthmann-Zippelius at "
                  "%d of %d settled runs (measured/theory − 1 from %+.3f to "
                  "%+.3f); driven θ/T against the spins' balance at %d of %d "
                  "(β > −0.9); Haff: −d ln T/ds equal in the last two "
                  "quarters within %gσ at %d of %d, measured over the "
                  "closure's rate at the measured θ/T from %.3f to %.3f",
        100 * RGHCS_TOL, RGHCS_KZ, okc, nc, dmin, dmax, okd, nd, RGHCS_KZ,
        okh, nh, hmin, hmax);
    cl->holds = nc == 0 ? -1 : okh >= nh - nh / 10 && okc >= nc / 2;
    snprintf(cl->verdict, sizeof cl->verdict,
             "%s: Haff's law (a constant rate per collision) holds at %d of "
             "%d runs; the closure is within %.0f%% at %d of %d cooling and "
             "%d of %d driven runs",
             cl->holds < 0 ? "not judged" : cl->holds ? "confirmed" : "not confirmed",
             okh, nh, 100 * RGHCS_TOL, okc, nc, okd, nd);
}

void rghcs_claims(const rgpd *d, rghcs_claim *out)
{
    static const char *const id[RGHCS_NCLAIM] = {
        "stationary", "perpendicular", "singular", "settling", "regular",
        "theory"};
    static const char *const words[RGHCS_NCLAIM] = {
        "The correlations reach time-independent values in the cooling state.",
        "Spin and velocity are mostly perpendicular (⟨cos²Ψ⟩ below 1/3); "
        "parallel only in a small range of the parameters.",
        "The smooth limit is singular: as β → −1, the correlation and a20 "
        "stay away from their values for smooth spheres.",
        "The time to reach the cooling state grows sharply as the roughness "
        "goes to zero and hardly depends on e.",
        "Under white-noise driving the smooth limit is regular: a20 goes to "
        "its smooth value.",
        "θ/T against the closure, and Haff's law for the total temperature."};
    int g = d->c->ne * d->c->nbeta;
    rghcs_pt *cool = calloc((size_t)g, sizeof *cool),
             *drv = calloc((size_t)g, sizeof *drv);
    for (int k = 0; k < RGHCS_NCLAIM; k++) {
        memset(&out[k], 0, sizeof out[k]);
        out[k].id = id[k];
        out[k].claim = words[k];
        out[k].holds = -1;
        snprintf(out[k].verdict, sizeof out[k].verdict, "not judged");
    }
    if (!cool || !drv) {
        free(cool);
        free(drv);
        return;
    }
    grid_points(d, 0, cool);
    grid_points(d, 1, drv);
    claim_steady(cool, g, &out[0]);
    claim_perp(cool, g, &out[1]);
    claim_singular(d, cool, &out[2]);
    claim_settle(d, cool, &out[3]);
    claim_regular(d, cool, drv, &out[4]);
    claim_theory(cool, drv, g, &out[5]);
    free(cool);
    free(drv);
}

const char *rghcs_rules_text(void)
{
    return "Every value is a mean over the second half of its run with a "
           "blocking error (Flyvbjerg-Petersen). A series has settled at the "
           "first window of 10 configurations (5 collisions per particle) "
           "from which on every window's mean lies within 4 sigma (the "
           "scatter of the window means in the second half and the final "
           "value's error) of the final value; a "
           "settling time in the second half, or a series whose third and "
           "fourth quarters differ by more than 3 sigma, counts as not "
           "settled within the run. Stationary: the third and fourth quarters agree within "
           "3 sigma for theta/T, <cos^2 Psi> and a20. Below or above 1/3: by "
           "more than 3 sigma. Singular: a20 and <cos^2 Psi> differ from the "
           "smooth values by more than 3 sigma at beta = -0.999. Settling: at "
           "least 5 times longer at beta = -0.999 than at beta = 0 (each at "
           "least one window; not settled counts as longer), within a factor 2 "
           "across e at every beta <= 0 where all e settled. Regular: the "
           "driven a20 within 0.01 + 3 sigma of the smooth first-Sonine "
           "value. Theory: theta/T within 10 % + 3 sigma; Haff: the cooling "
           "rate per collision equal in the last two quarters within 3 "
           "sigma at nine runs in ten.";
}

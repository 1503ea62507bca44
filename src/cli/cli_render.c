/*
 * cli_render.c - report.md and report.html of a paper directory (see
 * cli_render.h): the claims table of the library (claims.h) and every
 * point's numbers, set as Markdown and HTML at once (cli_doc.h). The
 * paper's report is the rows of PAPER_SECTIONS in order, its table of every
 * point the rows of POINT_COLS.
 */
#include "cli_render.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "claims.h"
#include "cli.h"
#include "cli_doc.h"
#include "collect.h"
#include "collide.h"
#include "durable.h"
#include "paperdata.h"
#include "cli_render_hcs.h"
#include "study.h"
#include "version.h"

/* the species of a mixture's points (below); nothing for one species */
static void species_section(cli_doc *r, const rgtsv *t);

/* ---------------------------------------------------------------------- */
/* the claims                                                             */

static void claims(cli_doc *r, const rgpd *d)
{
    const char *head[4] = {"claim of the paper", "paper", "roughgas",
                           "verdict"};
    char rules[1024];
    cli_doc_h(r, 2, "Claims of the paper beside our measurements");
    rgcl_rules_text(d->c, rules, sizeof rules);
    cli_doc_p(r, "%s", rules);
    cli_doc_row(r, 1, 4, head);
    for (size_t k = 0; k < rgcl_count(); k++) {
        rgcl_row row;
        if (!rgcl_evaluate(k, d, &row)) continue;
        const char *cells[4] = {row.claim, row.paper, row.ours, row.verdict};
        cli_doc_row(r, 0, 4, cells);
    }
    cli_doc_table_end(r);
}

/* ---------------------------------------------------------------------- */
/* the report                                                             */

/* A point of the table of every point: its size, e and beta indices, and
 * s (0 the main size, 1 N/2, 2 2N). */
typedef struct {
    long N;
    int ie, ib, s;
} point;

/* One column of the table of every point: its heading, the file its
 * values come from, what of that file (a summary key or two), and the
 * reader that sets a point's cell. */
typedef struct {
    const char *head, *file, *key, *key2;
    void (*read)(const rgpd *d, const point *p, const char *key,
                 const char *key2, char *buf, size_t len);
} point_col;

static void col_e(const rgpd *d, const point *p, const char *key,
                  const char *key2, char *buf, size_t len)
{
    (void)key, (void)key2;
    snprintf(buf, len, "%s", d->c->e[p->ie]);
}

static void col_beta(const rgpd *d, const point *p, const char *key,
                     const char *key2, char *buf, size_t len)
{
    (void)key, (void)key2;
    snprintf(buf, len, "%s%s", d->c->beta[p->ib],
             p->s ? (p->s == 1 ? " (N/2)" : " (2N)") : "");
}

/* key as %g */
static void col_num(const rgpd *d, const point *p, const char *key,
                    const char *key2, char *buf, size_t len)
{
    (void)key2;
    snprintf(buf, len, "%g", rgpd_val(d, p->N, p->ie, p->ib, key));
}

/* key ± key2 */
static void col_pm(const rgpd *d, const point *p, const char *key,
                   const char *key2, char *buf, size_t len)
{
    rgcl_pm(buf, len, rgpd_val(d, p->N, p->ie, p->ib, key),
            rgpd_val(d, p->N, p->ie, p->ib, key2));
}

/* the ratio r = key (± key2) as r / (1 + r) */
static void col_frac_pm(const rgpd *d, const point *p, const char *key,
                        const char *key2, char *buf, size_t len)
{
    double rr = rgpd_val(d, p->N, p->ie, p->ib, key);
    rgcl_pm(buf, len, rgcl_frac(rr),
            rgcl_frac_err(rr, rgpd_val(d, p->N, p->ie, p->ib, key2)));
}

/* theta/(theta+T) of the closure at the point's kappa and beta */
static void col_theory(const rgpd *d, const point *p, const char *key,
                       const char *key2, char *buf, size_t len)
{
    (void)key, (void)key2;
    snprintf(buf, len, "%.4g",
             rgcl_frac(rgc_theta_over_T_theory(d->c->kappa,
                                               rgtsv_num(d->c->beta[p->ib]))));
}

/* key, key2 as %.3f */
static void col_pair(const rgpd *d, const point *p, const char *key,
                     const char *key2, char *buf, size_t len)
{
    snprintf(buf, len, "%.3f, %.3f", rgpd_val(d, p->N, p->ie, p->ib, key),
             rgpd_val(d, p->N, p->ie, p->ib, key2));
}

static void col_steady(const rgpd *d, const point *p, const char *key,
                       const char *key2, char *buf, size_t len)
{
    (void)key, (void)key2;
    int st = rgpd_steady(d, p->N, p->ie, p->ib);
    snprintf(buf, len, "%s", st == 1 ? "yes" : st == 0 ? "no" : "n/a");
}

/* The columns of the table of every point. A value of a new observable
 * is one row: its heading, its file, its key, a reader. */
static const point_col POINT_COLS[] = {
    {"e", "paper.cfg", NULL, NULL, col_e},
    {"β", "paper.cfg", NULL, NULL, col_beta},
    {"warm-up", "table.tsv", "warmup", NULL, col_num},
    {"⟨Λ⟩ (cell-wise)", "table.tsv", "Lambda_cell", "Lambda_cell_err", col_pm},
    {"θ/(θ+T)", "table.tsv", "theta_over_T_cell", "theta_over_T_cell_err",
     col_frac_pm},
    {"theory", "paper.cfg", NULL, NULL, col_theory},
    {"α_C", "table.tsv", "alpha_C", "alpha_C_err", col_pm},
    {"α_Ω", "table.tsv", "alpha_Omega", "alpha_Omega_err", col_pm},
    {"flatness C, Ω", "table.tsv", "flatness_C", "flatness_Omega", col_pair},
    {"steady", "table.tsv", "steady", NULL, col_steady},
};
#define NPOINT_COLS ((int)(sizeof POINT_COLS / sizeof *POINT_COLS))

static void points_table(cli_doc *r, const rgpd *d)
{
    const rgp_cfg *c = d->c;
    const char *head[NPOINT_COLS];
    for (int j = 0; j < NPOINT_COLS; j++) head[j] = POINT_COLS[j].head;
    cli_doc_row(r, 1, NPOINT_COLS, head);
    for (int s = 0; s < 3; s++)
        for (int ie = 0; ie < c->ne; ie++)
            for (int k = 0; k < c->nbeta; k++) {
                if (s && strcmp(c->beta[k], "0") != 0) continue;
                point p = {s == 0 ? c->N : s == 1 ? c->Nlo : c->Nhi, ie, k, s};
                char buf[NPOINT_COLS][64];
                const char *cells[NPOINT_COLS];
                for (int j = 0; j < NPOINT_COLS; j++) {
                    const point_col *pc = &POINT_COLS[j];
                    pc->read(d, &p, pc->key, pc->key2, buf[j], sizeof buf[j]);
                    cells[j] = buf[j];
                }
                cli_doc_row(r, 0, NPOINT_COLS, cells);
            }
    cli_doc_table_end(r);
}

void cli_render_figures(cli_doc *r, const rgp_cfg *c)
{
    size_t nfig;
    const rgp_figure *fig = rgp_figures(c, &nfig);
    cli_doc_h(r, 2, "Figures");
    for (size_t i = 0; i < nfig; i++) {
        char src[64];
        snprintf(src, sizeof src, "figures/%s.png", fig[i].name);
        cli_doc_img(r, src, fig[i].caption);
    }
}

/* ---------------------------------------------------------------------- */
/* Fig. 4: the tail-fit windows                                           */

/* The paper's three fits alpha = 2 - A (1-e^2)^B. */
static const struct {
    const char *what, *beta, *label;
    double A, B;
} PAPER_AB[3] = {{"C", "-0.999", "C, β = −0.999", 5.0 / 8, 2.0 / 3},
                 {"C", "1", "C, β = 1", 3.0 / 4, 1.0},
                 {"Omega", "1", "Ω, β = 1", 3.0 / 8, 7.0 / 8}};

/* 1 when fit f agrees with the paper's (A, B) within 2 sigma in both (the
 * rule of the claims table's (A, B) rows). */
static int ab_agrees(const rga_abfit *f, double A, double B)
{
    return isfinite(f->A_err) && isfinite(f->B_err) &&
           fabs(f->A - A) <= 2 * f->A_err && fabs(f->B - B) <= 2 * f->B_err;
}

/* The (A, B) of every window, and in agree[k] the windows that reproduce
 * the paper's k-th fit. */
static void fig4_ab_table(cli_doc *r, const rgpd *d, const int *ibs,
                          char agree[3][512])
{
    const char *head[4] = {"window (x_min, cut)", PAPER_AB[0].label,
                           PAPER_AB[1].label, PAPER_AB[2].label};
    cli_doc_p(r, "The fit α = 2 − A(1−e²)^B over e = 0.99 … 0.5 (steady points "
             "only, weighted by the block errors) in each window, beside the "
             "paper's (A, B) = (5/8, 2/3), (3/4, 1) and (3/8, 7/8); ✓ marks "
             "agreement within 2σ in both A and B (not counted where the "
             "errors exceed half the paper's values).");
    cli_doc_row(r, 1, 4, head);
    for (int ix = 0; ix < RGCL_NWIN_XMIN; ix++)
        for (int ic = 0; ic < RGCL_NWIN_CUT; ic++) {
            double xm = RGCL_WIN_XMIN[ix], cut = RGCL_WIN_CUT[ic];
            char w[64], cell[3][160];
            snprintf(w, sizeof w, "%g, %g%s", xm, cut,
                     xm == 2.0 && cut == 20.0 ? " (default)" : "");
            for (int k = 0; k < 3; k++) {
                rga_abfit f;
                if (ibs[k] < 0 ||
                    rgcl_window_abfit(d, ibs[k], PAPER_AB[k].what, "pooled",
                                      xm, cut, &f) != RG_OK) {
                    snprintf(cell[k], sizeof cell[k], "n/a");
                    continue;
                }
                char a[64], b[64];
                int ok = ab_agrees(&f, PAPER_AB[k].A, PAPER_AB[k].B);
                /* errors as large as half the paper's values test nothing */
                int vague = !(f.A_err < 0.5 * PAPER_AB[k].A &&
                              f.B_err < 0.5 * PAPER_AB[k].B);
                snprintf(cell[k], sizeof cell[k], "A %s, B %s%s",
                         rgcl_pm(a, sizeof a, f.A, f.A_err),
                         rgcl_pm(b, sizeof b, f.B, f.B_err),
                         vague ? " (errors too large to tell)"
                         : ok  ? " ✓"
                               : "");
                ok = ok && !vague;
                if (ok && strlen(agree[k]) < 512 - 40)
                    snprintf(agree[k] + strlen(agree[k]),
                             512 - strlen(agree[k]), "%s(%g, %g)",
                             agree[k][0] ? ", " : "", xm, cut);
            }
            const char *cells[4] = {w, cell[0], cell[1], cell[2]};
            cli_doc_row(r, 0, 4, cells);
        }
    cli_doc_table_end(r);
    for (int k = 0; k < 3; k++)
        cli_doc_li(r, "%s: %s", PAPER_AB[k].label,
               agree[k][0] ? agree[k]
                           : "no window reproduces the paper's (A, B) within "
                             "2σ");
}

/* The drift counts of fig4_drift_tables. */
typedef struct {
    int fall, rise, flat, n;
    double smin, smax;
} drift_count;

/* alpha against x_min at beta -0.999 and 1, C then Omega. */
static void fig4_drift_tables(cli_doc *r, const rgpd *d, const int *ibs,
                              drift_count *dc)
{
    const rgp_cfg *c = d->c;
    cli_doc_p(r, "α against x_min (pooled, cut 20) at the two β of the paper's "
             "fits, and the weighted slope dα/dx_min with its error (the "
             "windows share their data, so that error is a lower bound).");
    const char *dh[9] = {"", "e", "x_min 1.5", "2", "2.5", "3", "3.5",
                         "dα/dx_min", "steady"};
    memset(dc, 0, sizeof *dc);
    dc->smin = HUGE_VAL;
    dc->smax = -HUGE_VAL;
    for (int w = 0; w < 2; w++) {
        cli_doc_row(r, 1, 9, dh);
        for (int k = 0; k < 2; k++) {
            int ib = ibs[k];
            if (ib < 0) continue;
            for (int ie = 0; ie < c->ne; ie++) {
                char p[256], lab[64], v[5][48], sl[64];
                rgpd_name(d, c->N, ie, ib, p, sizeof p);
                snprintf(lab, sizeof lab, "%s, β = %s", w ? "Ω" : "C",
                         c->beta[ib]);
                for (int ix = 0; ix < RGCL_NWIN_XMIN; ix++) {
                    double a, e;
                    rgcl_tail_window(d, p, w ? "Omega" : "C", "pooled",
                                     RGCL_WIN_XMIN[ix], 20.0, &a, &e, NULL);
                    rgcl_pm(v[ix], sizeof v[ix], a, e);
                }
                double s, se;
                rgcl_tail_drift(d, p, w ? "Omega" : "C", 20.0, &s, &se);
                rgcl_pm(sl, sizeof sl, s, se);
                int st = rgpd_steady(d, c->N, ie, ib);
                if (st == 1 && isfinite(s) && rgtsv_num(c->e[ie]) < 1) {
                    dc->n++;
                    if (s < -3 * se) dc->fall++;
                    else if (s > 3 * se) dc->rise++;
                    else dc->flat++;
                    dc->smin = fmin(dc->smin, s);
                    dc->smax = fmax(dc->smax, s);
                }
                const char *cells[9] = {lab,  c->e[ie], v[0], v[1], v[2],
                                        v[3], v[4],     sl,
                                        st == 1 ? "yes" : "no"};
                cli_doc_row(r, 0, 9, cells);
            }
        }
        cli_doc_table_end(r);
    }
}

/* The default window per component. */
static void fig4_components(cli_doc *r, const rgpd *d, const int *ibs)
{
    const rgp_cfg *c = d->c;
    cli_doc_p(r, "The default window per component (x: flow, y: gradient, z: "
             "vorticity) and pooled.");
    const char *ch[7] = {"", "e", "x", "y", "z", "pooled", "steady"};
    cli_doc_row(r, 1, 7, ch);
    for (int w = 0; w < 2; w++)
        for (int k = 0; k < 2; k++) {
            int ib = ibs[k];
            if (ib < 0) continue;
            for (int ie = 0; ie < c->ne; ie++) {
                static const char *const comp[4] = {"x", "y", "z", "pooled"};
                char p[256], lab[64], v[4][48];
                rgpd_name(d, c->N, ie, ib, p, sizeof p);
                snprintf(lab, sizeof lab, "α_%s, β = %s", w ? "Ω" : "C",
                         c->beta[ib]);
                for (int q = 0; q < 4; q++) {
                    double a, e;
                    rgcl_tail_window(d, p, w ? "Omega" : "C", comp[q], 2.0,
                                     20.0, &a, &e, NULL);
                    rgcl_pm(v[q], sizeof v[q], a, e);
                }
                int st = rgpd_steady(d, c->N, ie, ib);
                const char *cells[7] = {lab,  c->e[ie], v[0], v[1],
                                        v[2], v[3], st == 1 ? "yes" : "no"};
                cli_doc_row(r, 0, 7, cells);
            }
        }
    cli_doc_table_end(r);
}

static void fig4_section(cli_doc *r, const rgpd *d)
{
    const rgp_cfg *c = d->c;
    cli_doc_h(r, 2, "Fig. 4: what the tail exponents depend on");
    cli_doc_p(r, "Every run's tailfit.tsv holds the fit P = exp(−γ|x|^α) (P(0) = "
             "1, Poisson likelihood) in %d windows, for each component and "
             "pooled: lower edges x_min = 1.5, 2, 2.5, 3, 3.5 σ, and as "
             "upper edge the last bin before one with fewer than 20 or than "
             "100 counts; errors from the scatter of the 8 blocks of the "
             "run, each fitted over its window's range. The default window "
             "(Fig. 4, summary.json, the claims above) is pooled, x_min = 2, "
             "cut 20: chosen before any comparison and never tuned. Why: "
             "inside about 2σ a VDF is its core, where the deviations from a "
             "Maxwellian are the smooth Sonine-like corrections, not a tail "
             "(a Gaussian has fallen to e⁻² ≈ 0.14 at 2σ); the cut keeps "
             "only bins whose relative Poisson error is below 1/√20 ≈ 22 %%.",
          RGCL_NWIN_XMIN * RGCL_NWIN_CUT);
    int ibs[3];
    for (int k = 0; k < 3; k++) ibs[k] = rgpd_find_beta(c, PAPER_AB[k].beta);
    char agree[3][512] = {"", "", ""};
    fig4_ab_table(r, d, ibs, agree);
    int two[2] = {ibs[0], ibs[1]};
    drift_count dc;
    fig4_drift_tables(r, d, two, &dc);
    fig4_components(r, d, two);
    int nagree = (agree[0][0] != 0) + (agree[1][0] != 0) + (agree[2][0] != 0);
    if (dc.n == 0) return;
    cli_doc_p(r, "What the measurements support. At %d of the %d steady "
             "dissipative (point, C or Ω) cases above α falls with x_min "
             "beyond 3σ, at %d it rises, at %d it does not change beyond 3σ "
             "(slopes %.3g to %.3g per σ of x_min). %s %s",
          dc.fall, dc.n, dc.rise, dc.flat, dc.smin, dc.smax,
          dc.fall > dc.n / 2
              ? "So these tails are not one stretched exponential over "
                "1.5–3.5σ: the local exponent (fig4local) falls across the "
                "range, and α, and with it (A, B), is a property of the "
                "window as much as of e and β; a fit whose window is not "
                "stated cannot be compared to better than that spread."
              : "So within the errors α is mostly the same in every window: "
                "the tails are close to one stretched exponential over "
                "1.5–3.5σ, and the window does not explain a difference "
                "from the paper.",
          nagree == 3
              ? "Some window reproduces each of the paper's three (A, B) "
                "within 2σ (listed above)."
          : nagree > 0
              ? "Some window reproduces one or two of the paper's (A, B) "
                "within 2σ (listed above), none all three."
              : "No window reproduces any of the paper's three (A, B) within "
                "2σ: the difference is not the fit window alone.");
}

/* CPU time, collisions, samples and the runs that were not steady, from
 * the table; the names of those runs in the first keep bytes of
 * nonsteady (less 200). */
typedef struct {
    double cpu, coll, samples;
    int n, nsteady;
    char nonsteady[4096];
} run_stats;

static void table_stats(const rgpd *d, size_t keep, run_stats *s)
{
    memset(s, 0, sizeof *s);
    s->samples = NAN;
    int kp = rgtsv_col(&d->t, "point"), kc = rgtsv_col(&d->t, "cpu_seconds"),
        kn = rgtsv_col(&d->t, "collisions"), ks = rgtsv_col(&d->t, "steady"),
        km = rgtsv_col(&d->t, "samples"), kst = rgtsv_col(&d->t, "state");
    for (size_t row = 0; row < d->t.nrow; row++) {
        char **x = rgtsv_row(&d->t, row);
        if (kp < 0 || !x[kp]) continue;
        s->n++;
        if (kc >= 0 && x[kc]) s->cpu += rgtsv_num(x[kc]);
        if (kn >= 0 && x[kn]) s->coll += rgtsv_num(x[kn]);
        if (km >= 0 && x[km] && !isfinite(s->samples))
            s->samples = rgtsv_num(x[km]);
        if (ks >= 0 && x[ks] && strcmp(x[ks], "true") == 0) s->nsteady++;
        else if (strlen(s->nonsteady) < keep - 200)
            snprintf(s->nonsteady + strlen(s->nonsteady),
                     keep - strlen(s->nonsteady), "%s%s (%s)",
                     s->nonsteady[0] ? ", " : "", x[kp],
                     kst >= 0 && x[kst] ? x[kst] : "?");
    }
}

/* The title and what the report is. */
static void sec_title(cli_doc *r, const rgpd *d)
{
    time_t now = time(NULL);
    char date[64];
    strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", gmtime(&now));
    cli_doc_h(r, 1, "Gayen & Alam (2008) reproduced with roughgas");
    cli_doc_p(r,
          "Orientational correlation and velocity distributions in uniform "
          "shear flow of a dilute granular gas, Phys. Rev. Lett. 100 (2008): "
          "every figure redrawn from our own runs, and each claim set beside "
          "what we measured. Written by roughgas %s on %s from the paper "
          "directory %s.",
          RG_VERSION, date, d->out);
}

/* What was run: the grid, each run's length, the cost, the steady runs. */
static void sec_run(cli_doc *r, const rgpd *d)
{
    const rgp_cfg *c = d->c;
    double cpu_estimate = c->expected_cpu;
    run_stats st;
    table_stats(d, 2048, &st);
    /* the volume fraction and the shear rate as the runs had them */
    char phi[32] = "?", shear[32] = "?";
    double x = rgpd_val(d, c->N, 0, 0, "phi");
    if (isfinite(x)) snprintf(phi, sizeof phi, "%g", x);
    x = rgpd_val(d, c->N, 0, 0, "shear");
    if (isfinite(x)) snprintf(shear, sizeof shear, "%g", x);
    cli_doc_h(r, 2, "What was run");
    cli_doc_li(r, "Mode --%s: %d runs (e in {%s%s}, %d values of β from %s to %s, "
              "N = %ld; N = %ld and %ld at β = 0), φ = %s, κ = %g, shear "
              "rate %s, Lees-Edwards boundaries, seed %llu.",
           c->mode, st.n, c->e[0], c->ne > 1 ? ", ..." : "", c->nbeta,
           c->beta[0], c->beta[c->nbeta - 1], c->N, c->Nlo, c->Nhi, phi,
           c->kappa, shear, c->seed);
    cli_doc_li(r, "Each run: at least %g collisions per particle of warm-up "
              "(max(%g, 5/ε, 5/λ) up to %g, ε = ((1−e²) + κ/(1+κ)(1−β²))/3 "
              "being the fraction of the energy dissipated per collision per "
              "particle and λ = (4/3)q(1−q), q = (1+β)/(2(1+κ)), the rate at "
              "which the spin temperature relaxes, so that weakly "
              "dissipative points and nearly smooth spins get the time to "
              "relax), started near the steady state (T0 from the BGK "
              "solution of uniform shear flow, θ0 from the closure's θ/T; "
              "points.tsv), then %g measured, with a sample every collision "
              "per particle (%g samples); the paper's runs are tens of "
              "thousands of collisions per particle (--full: %s). Steady: T "
              "and θ of the two halves of the measurement within 5 %%, Λ "
              "within 1 %%.",
           c->warmup, c->warmup, c->warmup_cap, c->collisions, st.samples,
           strcmp(c->mode, "full") == 0 ? "this report" : "10000 + 50000");
    char t1[32], t2[32];
    cli_format_hms(st.cpu, t1, sizeof t1);
    cli_format_hms(cpu_estimate, t2, sizeof t2);
    cli_doc_li(r, "%.3g collisions in all, %s of CPU time (expected before the "
              "start: %s).",
           st.coll, t1, isfinite(cpu_estimate) ? t2 : "not recorded");
    cli_doc_li(r, "Cell-wise statistics as in the paper: peculiar velocities "
              "relative to the means of their own cell of a grid of n³ cells "
              "(n = round((N/8)^(1/3)), 10³ at N = 8000).");
    cli_doc_li(r, "%d of %d runs reached a steady state.%s%s", st.nsteady, st.n,
           st.nonsteady[0] ? " Not steady: " : "", st.nonsteady);
    cli_doc_p(r, "With e = 1 and β = 1 nothing dissipates, so the sheared gas "
             "heats up without bound (docs/physics.md): its numbers describe a "
             "heating gas, not a steady state. Near β = −1 with e close to 1 "
             "the dissipation is so weak that short runs may not reach a "
             "steady state either; the table below says which did.");
}

/* Every point's numbers (POINT_COLS). */
static void sec_points(cli_doc *r, const rgpd *d)
{
    cli_doc_h(r, 2, "Every point");
    cli_doc_p(r, "θ/(θ+T) from the cell-wise temperatures; theory from θ/T = "
             "κ(1+β)/(1+2κ−β) (Lun 1991, Huthmann & Zippelius 1997). Flatness "
             "⟨x⁴⟩/⟨x²⟩² of the pooled components (3 for a Gaussian).");
    points_table(r, d);
}

static void sec_notes(cli_doc *r, const rgpd *d)
{
    (void)d;
    cli_doc_h(r, 2, "Notes on the comparison");
    cli_doc_li(r, "Tail exponents depend on the range fitted. Ours: P = "
              "exp(−γ|x|^α) by Poisson maximum likelihood on |x| ≥ 2 up to "
              "the last bin with at least 20 counts, pooled components "
              "(tailfit.tsv of each run gives the range); a longer run "
              "reaches further into the tail. The paper does not state its "
              "range; the section on Fig. 4 below shows what nine other "
              "windows give.");
    cli_doc_li(r, "The cell-wise measurement (about ten particles a cell, as in "
              "the paper) makes even a Gaussian gas give α slightly below 2 "
              "and a flatness slightly above 3; the Gaussian claims are "
              "judged against such a reference, not against 2.");
    cli_doc_li(r, "θ/(θ+T) is compared with the Maxwellian closure of Lun (1991) "
              "and Huthmann & Zippelius (1997), which ignores the "
              "anisotropy of the sheared gas; a difference of a few per "
              "cent is what that closure leaves.");
    cli_doc_li(r, "G_CC^xx uses velocities relative to the imposed profile: "
              "relative to their own cell's mean they sum to zero in each "
              "cell and correlate negatively out to a cell width (corr.tsv "
              "keeps both).");
}

static void sec_species(cli_doc *r, const rgpd *d) { species_section(r, &d->t); }

static void sec_figures(cli_doc *r, const rgpd *d)
{
    cli_render_figures(r, d->c);
}

/* The command that makes this directory again. */
static void sec_reproduce(cli_doc *r, const rgpd *d)
{
    const rgp_cfg *c = d->c;
    cli_doc_h(r, 2, "Reproduce");
    char cmd[4400], seed[40] = "";
    if (c->seed != 1) snprintf(seed, sizeof seed, " --seed %llu", c->seed);
    if (strcmp(c->mode, "custom") == 0)
        snprintf(cmd, sizeof cmd,
                 "build/roughgas paper%s --N %ld --warmup %g --collisions "
                 "%g%s --out %s",
                 rgp_is_tails(c) ? " --tails" : "", c->N, c->warmup,
                 c->collisions, seed, d->out);
    else
        snprintf(cmd, sizeof cmd, "build/roughgas paper --%s%s --out %s",
                 c->mode, seed, d->out);
    cli_doc_code(r, cmd);
    cli_doc_p(r, "Run it again to carry on after a stop; `roughgas report %s` "
             "writes this report again; the gnuplot scripts are in plots/ "
             "(see plots/README.md).",
          d->out);
}

/* The sections of the paper's report, in order: what each reads and the
 * function that writes it. A new section is one row. */
static const struct {
    const char *reads; /* the files of the paper directory it reads */
    void (*write)(cli_doc *r, const rgpd *d);
} PAPER_SECTIONS[] = {
    {"paper.cfg", sec_title},
    {"table.tsv, paper.cfg", sec_run},
    {"table.tsv, runs/*/ data files (claims.h)", claims},
    {"table.tsv (POINT_COLS)", sec_points},
    {NULL, sec_notes},
    {"table.tsv (species columns)", sec_species},
    {"runs/*/tailfit.tsv, table.tsv", fig4_section},
    {"figures/*.png", sec_figures},
    {"paper.cfg", sec_reproduce},
};

static int report_body(cli_doc *r, const rgpd *d)
{
    for (size_t k = 0; k < sizeof PAPER_SECTIONS / sizeof *PAPER_SECTIONS; k++)
        PAPER_SECTIONS[k].write(r, d);
    cli_doc_end_list(r);
    return 0;
}

/* ---------------------------------------------------------------------- */
/* the friction study                                                     */

static const char *mu_label(const char *mu)
{
    return strcmp(mu, "inf") == 0 ? "∞" : mu;
}

/* Per observable: at how many (e, beta0) it rises, falls, stays. */
static void study_summary(cli_doc *r, const rgpd *d)
{
    const rgp_cfg *c = d->c;
    cli_doc_h(r, 2, "What friction changes");
    cli_doc_p(r, "Each line counts the %d combinations of e and β0 by how the "
             "quantity changes along μ, from its first to its last steady "
             "point (μ = %s to μ = %s when both are steady; the rule above); "
             "the table after it has the numbers and the ends used.",
          c->ne * c->nbeta, mu_label(c->mu[0]), mu_label(c->mu[c->nmu - 1]));
    for (size_t k = 0; k < rgst_nobs(); k++) {
        int up = 0, down = 0, flat = 0, hi = 0, lo = 0, same = 0, few = 0;
        char ups[512] = "", downs[512] = "";
        for (int ie = 0; ie < c->ne; ie++)
            for (int ib = 0; ib < c->nbeta; ib++) {
                char buf[1024], at[64];
                rgst_trend t;
                rgst_sentence(d, k, ie, ib, buf, sizeof buf, &t);
                snprintf(at, sizeof at, "e %s β0 %s", c->e[ie], c->beta[ib]);
                if (t.n < 2) few++;
                else if (!t.has_err) {
                    if (t.dir > 0) hi++;
                    else if (t.dir < 0) lo++;
                    else same++;
                }
                else if (t.dir > 0) {
                    up++;
                    snprintf(ups + strlen(ups), sizeof ups - strlen(ups),
                             "%s%s", ups[0] ? ", " : "", at);
                } else if (t.dir < 0) {
                    down++;
                    snprintf(downs + strlen(downs), sizeof downs - strlen(downs),
                             "%s%s", downs[0] ? ", " : "", at);
                } else flat++;
            }
        const rgst_obs *o = rgst_obs_at(k);
        char line[2048];
        if (hi + lo + same > 0 && up + down + flat == 0)
            snprintf(line, sizeof line,
                     "%s (no error bars, not judged): higher at μ = %s than "
                     "at μ = %s at %d, lower at %d, the same at %d",
                     o->label, mu_label(c->mu[c->nmu - 1]), mu_label(c->mu[0]),
                     hi, lo, same);
        else
            snprintf(line, sizeof line,
                     "%s: rises with μ at %d%s%s%s, falls at %d%s%s%s, no "
                     "change beyond the error bars at %d",
                     o->label, up, up ? " (" : "", ups, up ? ")" : "", down,
                     down ? " (" : "", downs, down ? ")" : "", flat);
        if (hi + lo + same > 0 && up + down + flat > 0)
            snprintf(line + strlen(line), sizeof line - strlen(line),
                     "; without error bars at %d", hi + lo + same);
        if (few)
            snprintf(line + strlen(line), sizeof line - strlen(line),
                     "; too few steady points to tell at %d", few);
        cli_doc_li(r, "%s.", line);
    }
}

static void study_trends(cli_doc *r, const rgpd *d)
{
    const rgp_cfg *c = d->c;
    cli_doc_h(r, 2, "Trends against μ");
    const char *head[4] = {"quantity", "e", "β0", "against μ (steady points)"};
    cli_doc_row(r, 1, 4, head);
    for (size_t k = 0; k < rgst_nobs(); k++)
        for (int ie = 0; ie < c->ne; ie++)
            for (int ib = 0; ib < c->nbeta; ib++) {
                char buf[1024];
                rgst_sentence(d, k, ie, ib, buf, sizeof buf, NULL);
                const char *cells[4] = {rgst_obs_at(k)->label, c->e[ie],
                                        c->beta[ib], buf};
                cli_doc_row(r, 0, 4, cells);
            }
    cli_doc_table_end(r);
}

static void study_points(cli_doc *r, const rgpd *d)
{
    const rgp_cfg *c = d->c;
    cli_doc_h(r, 2, "Every point");
    cli_doc_p(r, "θ/(θ+T), ⟨cos²Ψ⟩ from the cell-wise temperatures and "
             "velocities as in the 2008 paper; T in units of (γ̇d)²; D_t/D "
             "the tangential share of the dissipation.");
    const char *head[12] = {"e", "β0", "μ", "warm-up", "⟨Λ⟩ (cell-wise)",
                            "θ/(θ+T)", "α_C", "α_Ω", "T", "sliding",
                            "D_t/D", "steady"};
    cli_doc_row(r, 1, 12, head);
    for (int ie = 0; ie < c->ne; ie++)
        for (int ib = 0; ib < c->nbeta; ib++)
            for (int im = 0; im < c->nmu; im++) {
                char p[256], b[8][64];
                rgp_point_name_mu(c->N, c->e[ie], c->beta[ib], c->mu[im], p,
                                  sizeof p);
                rgcl_pm(b[0], 64, rgpd_val_at(d, p, "Lambda_cell"),
                        rgpd_val_at(d, p, "Lambda_cell_err"));
                double rr = rgpd_val_at(d, p, "theta_over_T_cell");
                rgcl_pm(b[1], 64, rgcl_frac(rr),
                        rgcl_frac_err(rr, rgpd_val_at(d, p, "theta_over_T_cell_err")));
                rgcl_pm(b[2], 64, rgpd_val_at(d, p, "alpha_C"),
                        rgpd_val_at(d, p, "alpha_C_err"));
                rgcl_pm(b[3], 64, rgpd_val_at(d, p, "alpha_Omega"),
                        rgpd_val_at(d, p, "alpha_Omega_err"));
                rgcl_pm(b[4], 64, rgpd_val_at(d, p, "T"), rgpd_val_at(d, p, "T_err"));
                snprintf(b[5], 64, "%.3f", rgpd_val_at(d, p, "sliding_fraction"));
                double dt = rgpd_val_at(d, p, "dissipation_tangential"),
                       da = rgpd_val_at(d, p, "dissipation_rate");
                snprintf(b[6], 64, "%.3f", da > 0 ? dt / da : (double)NAN);
                int st = rgpd_steady_at(d, p);
                snprintf(b[7], 64, "%s", st == 1 ? "yes" : st == 0 ? "no" : "n/a");
                char bw[32];
                snprintf(bw, sizeof bw, "%g", rgpd_val_at(d, p, "warmup"));
                const char *cells[12] = {c->e[ie], c->beta[ib], mu_label(c->mu[im]),
                                         bw, b[0], b[1], b[2], b[3], b[4],
                                         b[5], b[6], b[7]};
                cli_doc_row(r, 0, 12, cells);
            }
    cli_doc_table_end(r);
}

static int study_body(cli_doc *r, const rgpd *d)
{
    const rgp_cfg *c = d->c;
    run_stats s;
    table_stats(d, sizeof s.nonsteady, &s);
    time_t now = time(NULL);
    char date[64];
    strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", gmtime(&now));
    cli_doc_h(r, 1, "Friction study: Walton's e, μ, β0 in the sheared gas of "
                "Gayen & Alam (2008)");
    cli_doc_p(r, "The observables of Gayen & Alam, Phys. Rev. Lett. 100 (2008) "
             "measured against the Coulomb friction coefficient μ of "
             "Walton's model (docs/friction.md): μ = ∞ is the paper's "
             "constant tangential restitution β = β0, μ = 0 smooth spheres. "
             "There is no paper to check against, so this report has no "
             "verdicts: it states the measured trends, computed from the "
             "values and their error bars. Written by roughgas %s on %s from "
             "the study directory %s.",
          RG_VERSION, date, d->out);
    char phi[32] = "?", shear[32] = "?", elist[128] = "", blist[128] = "",
         mlist[160] = "", p0[256];
    rgp_point_dir(c, 0, p0, sizeof p0);
    double x = rgpd_val_at(d, p0, "phi");
    if (isfinite(x)) snprintf(phi, sizeof phi, "%g", x);
    x = rgpd_val_at(d, p0, "shear");
    if (isfinite(x)) snprintf(shear, sizeof shear, "%g", x);
    for (int i = 0; i < c->ne; i++)
        cli_doc_list_add(elist, sizeof elist, c->e[i]);
    for (int i = 0; i < c->nbeta; i++)
        cli_doc_list_add(blist, sizeof blist, c->beta[i]);
    for (int i = 0; i < c->nmu; i++)
        cli_doc_list_add(mlist, sizeof mlist, mu_label(c->mu[i]));
    cli_doc_h(r, 2, "What was run");
    cli_doc_li(r, "Mode --%s: %d runs (e in {%s}, β0 in {%s}, μ in {%s}), N = "
              "%ld, φ = %s, κ = %g, shear rate %s, Lees-Edwards boundaries, "
              "seed %llu.",
           c->mode, s.n, elist, blist, mlist, c->N, phi, c->kappa, shear,
           c->seed);
    cli_doc_li(r, "Each run: at least %g collisions per particle of warm-up "
              "(max(%g, 5/ε) up to %g, ε the constant-β dissipation per "
              "collision at β0), then %g measured, with a sample every "
              "collision per particle (%g samples).",
           c->warmup, c->warmup, c->warmup_cap, c->collisions, s.samples);
    char t1[32], t2[32];
    cli_format_hms(s.cpu, t1, sizeof t1);
    cli_format_hms(c->expected_cpu, t2, sizeof t2);
    cli_doc_li(r, "%.3g collisions in all, %s of CPU time (expected before the "
              "start: %s).",
           s.coll, t1, isfinite(c->expected_cpu) ? t2 : "not recorded");
    cli_doc_li(r, "%d of %d runs reached a steady state.%s%s", s.nsteady, s.n,
           s.nonsteady[0] ? " Not steady: " : "", s.nonsteady);
    cli_doc_p(r, "At μ = 0 the spins never change: θ keeps the value of the "
             "initial state, and θ/(θ+T) there measures that state, not a "
             "balance of the collisions. At small μ the rotational "
             "temperature relaxes slowly, so short runs may not be steady "
             "there; such points are drawn open in the figures and left out "
             "of the trends (each trend names them).");
    cli_doc_p(r, "Rule of the trends (no verdicts): the change from the first "
             "to the last steady point along μ counts when it exceeds %g "
             "sigma of the two points' errors; a step between neighbouring "
             "μ goes against it when it does so by more than %g sigma of the "
             "step. Errors are one standard error from independent blocks of "
             "each run (cell-wise Λ, temperatures) or from the scatter of "
             "the tail fits of 8 independent blocks (α); G_CC and g(r), the "
             "sliding fraction and the share of the dissipation have no "
             "error bars, so only their sign of change is given.",
          RGST_K, RGST_KSTEP);
    study_summary(r, d);
    study_trends(r, d);
    study_points(r, d);
    species_section(r, &d->t);
    cli_render_figures(r, c);
    cli_doc_h(r, 2, "Reproduce");
    char cmd[4400], seed[40] = "";
    if (c->seed != 1) snprintf(seed, sizeof seed, " --seed %llu", c->seed);
    if (strcmp(c->mode, "custom") == 0)
        snprintf(cmd, sizeof cmd,
                 "build/roughgas paper --study friction --N %ld --warmup %g "
                 "--collisions %g%s --out %s",
                 c->N, c->warmup, c->collisions, seed, d->out);
    else
        snprintf(cmd, sizeof cmd,
                 "build/roughgas paper --study friction --%s%s --out %s",
                 c->mode, seed, d->out);
    cli_doc_code(r, cmd);
    cli_doc_p(r, "Run it again to carry on after a stop; `roughgas report %s` "
             "writes this report again; the gnuplot scripts are in plots/ "
             "(fric1.gp ... fric4.gp, see plots/README.md).",
          d->out);
    cli_doc_end_list(r);
    return 0;
}

/* ---------------------------------------------------------------------- */
/* mixtures: the species of a collected table                             */

#define SPECIES_MAX 8 /* RG_SPECIES_MAX */

/* The species named by a collected table's columns species.NAME.index,
 * ordered by that index (then by name): how many, at most SPECIES_MAX. */
static int table_species(const rgtsv *t, char names[SPECIES_MAX][40])
{
    int n = 0;
    double idx[SPECIES_MAX];
    for (size_t c = 0; c < t->ncol; c++) {
        const char *h = t->head[c];
        size_t k = strlen(h);
        if (strncmp(h, "species.", 8) != 0 || k < 15 ||
            strcmp(h + k - 6, ".index") != 0 || k - 14 >= 40 || n == SPECIES_MAX)
            continue;
        char nm[40];
        memcpy(nm, h + 8, k - 14);
        nm[k - 14] = '\0';
        double x = NAN;
        for (size_t row = 0; row < t->nrow && !isfinite(x); row++)
            x = rgtsv_num(rgtsv_row(t, row)[c]);
        int at = n;
        while (at > 0 && (idx[at - 1] > x ||
                          (idx[at - 1] == x && strcmp(names[at - 1], nm) > 0))) {
            idx[at] = idx[at - 1];
            memcpy(names[at], names[at - 1], 40);
            at--;
        }
        idx[at] = x;
        memcpy(names[at], nm, 40);
        n++;
    }
    return n;
}

/* A value of row x by column name, NaN when absent. */
static double cell_num(const rgtsv *t, char **x, const char *name)
{
    int k = rgtsv_col(t, name);
    return k >= 0 ? rgtsv_num(x[k]) : (double)NAN;
}

static double species_num(const rgtsv *t, char **x, const char *sp,
                          const char *key)
{
    char name[96];
    snprintf(name, sizeof name, "species.%s.%s", sp, key);
    return cell_num(t, x, name);
}

/* The species of every mixture point of the collected table t (nothing
 * when no point is a mixture): a table per species and point, and the
 * temperature ratios with their errors. */
static void species_section(cli_doc *r, const rgtsv *t)
{
    char sp[SPECIES_MAX][40];
    int ns = table_species(t, sp);
    int kp = rgtsv_col(t, "point");
    if (ns == 0 || kp < 0) return;
    cli_doc_h(r, 2, "Species");
    cli_doc_p(r, "Each species of the mixtures: its particles N, diameter d and "
             "mass m; its partial temperatures over the mixture's, T_k/T "
             "(T_k = m ⟨C·C⟩/3 over its particles, T of the whole gas "
             "mass-weighted) and θ_k/θ (θ_k = I ⟨Ω·Ω⟩/3); its orientational "
             "correlation Λ_k; its share of the pressure P_k/P (its kinetic "
             "part and half the collisional virial of each of its "
             "collisions, so that the shares add up to 1). T_k/T_0 is the "
             "ratio to the first species' temperature, a ratio estimator "
             "over the samples with its blocking error (1 in equipartition); "
             "its cell-wise version uses the velocities relative to the "
             "centre-of-mass velocity of each cell, which takes about a "
             "share m/M (M the mass of a cell) from a heavy species' "
             "temperature and, under shear, adds m times the shear left "
             "inside a cell, (γ̇h)²/12 in C_x (docs/mixtures.md).");
    const char *head[11] = {"point", "species", "N", "d", "m", "T_k/T",
                            "θ_k/θ", "Λ_k", "P_k/P", "T_k/T_0",
                            "T_k/T_0 (cell-wise)"};
    cli_doc_row(r, 1, 11, head);
    for (size_t row = 0; row < t->nrow; row++) {
        char **x = rgtsv_row(t, row);
        if (!x[kp]) continue;
        double T = cell_num(t, x, "T"), th = cell_num(t, x, "theta"),
               P = cell_num(t, x, "P");
        for (int a = 0; a < ns; a++) {
            if (!isfinite(species_num(t, x, sp[a], "index"))) continue;
            char b[9][64];
            snprintf(b[0], 64, "%.0f", species_num(t, x, sp[a], "N"));
            snprintf(b[1], 64, "%g", species_num(t, x, sp[a], "diameter"));
            snprintf(b[2], 64, "%g", species_num(t, x, sp[a], "mass"));
            snprintf(b[3], 64, "%.4f", species_num(t, x, sp[a], "T") / T);
            snprintf(b[4], 64, "%.4f", species_num(t, x, sp[a], "theta") / th);
            rgcl_pm(b[5], 64, species_num(t, x, sp[a], "Lambda"),
                    species_num(t, x, sp[a], "Lambda_err"));
            snprintf(b[6], 64, "%.4f", species_num(t, x, sp[a], "P") / P);
            rgcl_pm(b[7], 64, species_num(t, x, sp[a], "T_over_T0"),
                    species_num(t, x, sp[a], "T_over_T0_err"));
            rgcl_pm(b[8], 64, species_num(t, x, sp[a], "T_over_T0_cell"),
                    species_num(t, x, sp[a], "T_over_T0_cell_err"));
            const char *cells[11] = {x[kp], sp[a], b[0], b[1], b[2], b[3],
                                     b[4], b[5], b[6], b[7], b[8]};
            cli_doc_row(r, 0, 11, cells);
        }
    }
    cli_doc_table_end(r);
    /* the temperature ratios, one line a point */
    for (size_t row = 0; row < t->nrow; row++) {
        char **x = rgtsv_row(t, row);
        if (!x[kp] || !isfinite(species_num(t, x, sp[0], "index"))) continue;
        char line[2048] = "";
        for (int a = 1; a < ns; a++) {
            if (!isfinite(species_num(t, x, sp[a], "index"))) continue;
            char pm[64];
            rgcl_pm(pm, sizeof pm, species_num(t, x, sp[a], "T_over_T0"),
                    species_num(t, x, sp[a], "T_over_T0_err"));
            snprintf(line + strlen(line), sizeof line - strlen(line),
                     "%sT_%s/T_%s = %s", line[0] ? ", " : "", sp[a], sp[0], pm);
        }
        if (line[0]) cli_doc_li(r, "%s: %s.", x[kp], line);
    }
}

/* ---------------------------------------------------------------------- */
/* the report of a sweep directory                                        */

/* The columns of DIR/sweep.tsv whose values differ between points. */
static int sweep_axes(const rgtsv *sw, int *cols, int max)
{
    int n = 0;
    for (size_t c = 2; c < sw->ncol && n < max; c++) {
        int differs = 0;
        for (size_t row = 1; row < sw->nrow && !differs; row++) {
            const char *a = rgtsv_row(sw, 0)[c], *b = rgtsv_row(sw, row)[c];
            differs = (a == NULL) != (b == NULL) || (a && strcmp(a, b) != 0);
        }
        if (differs) cols[n++] = (int)c;
    }
    return n;
}

static int sweep_body(cli_doc *r, const char *dir, const rgtsv *sw,
                      const rgtsv *t, const rgcol_result *cr)
{
    time_t now = time(NULL);
    char date[64];
    strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", gmtime(&now));
    cli_doc_h(r, 1, "Sweep report");
    cli_doc_p(r, "The points of the sweep directory %s, collected (roughgas "
             "collect); written by roughgas %s on %s.",
          dir, RG_VERSION, date);
    int axes[32];
    int na = sweep_axes(sw, axes, 32);
    char what[1024] = "";
    for (int k = 0; k < na; k++)
        snprintf(what + strlen(what), sizeof what - strlen(what), "%s%s",
                 k ? ", " : "", sw->head[axes[k]]);
    cli_doc_h(r, 2, "What was run");
    cli_doc_li(r, "%zu points in sweep.tsv, %zu complete%s%s.", sw->nrow,
           cr->rows, na ? "; varied: " : "", what);
    if (cr->incomplete || cr->skipped)
        cli_doc_li(r, "%zu without a summary yet, %zu unreadable (left out).",
               cr->incomplete, cr->skipped);
    cli_doc_h(r, 2, "Every point");
    cli_doc_p(r, "T and θ of the whole gas (mass-weighted for a mixture), Λ "
             "from the cell-wise C and Ω, tail exponent α_C of the cell-wise "
             "velocity distribution.");
    const char *head[40];
    int nh = 0;
    head[nh++] = "point";
    for (int k = 0; k < na; k++) head[nh++] = sw->head[axes[k]];
    const char *more[] = {"T", "θ", "θ/T", "⟨Λ⟩ (cell-wise)", "α_C", "steady"};
    for (int k = 0; k < 6; k++) head[nh++] = more[k];
    cli_doc_row(r, 1, nh, head);
    int kname = rgtsv_col(sw, "name");
    for (size_t row = 0; row < sw->nrow; row++) {
        char **y = rgtsv_row(sw, row);
        const char *name = kname >= 0 ? y[kname] : NULL;
        char **x = NULL;
        int kp = rgtsv_col(t, "point");
        for (size_t q = 0; name && kp >= 0 && q < t->nrow && !x; q++)
            if (rgtsv_row(t, q)[kp] && strcmp(rgtsv_row(t, q)[kp], name) == 0)
                x = rgtsv_row(t, q);
        const char *cells[40];
        char b[6][64];
        int nc = 0;
        cells[nc++] = name ? name : "?";
        for (int k = 0; k < na; k++) cells[nc++] = y[axes[k]] ? y[axes[k]] : "";
        if (x) {
            rgcl_pm(b[0], 64, cell_num(t, x, "T"), cell_num(t, x, "T_err"));
            rgcl_pm(b[1], 64, cell_num(t, x, "theta"),
                    cell_num(t, x, "theta_err"));
            rgcl_pm(b[2], 64, cell_num(t, x, "theta_over_T"),
                    cell_num(t, x, "theta_over_T_err"));
            rgcl_pm(b[3], 64, cell_num(t, x, "Lambda_cell"),
                    cell_num(t, x, "Lambda_cell_err"));
            rgcl_pm(b[4], 64, cell_num(t, x, "alpha_C"),
                    cell_num(t, x, "alpha_C_err"));
            int ks = rgtsv_col(t, "steady");
            snprintf(b[5], 64, "%s",
                     ks >= 0 && x[ks] ? (strcmp(x[ks], "true") == 0 ? "yes"
                                                                    : "no")
                                      : "n/a");
        } else {
            for (int k = 0; k < 6; k++) snprintf(b[k], 64, "%s", k ? "" : "not run");
        }
        for (int k = 0; k < 6; k++) cells[nc++] = b[k];
        cli_doc_row(r, 0, nc, cells);
    }
    cli_doc_table_end(r);
    species_section(r, t);
    cli_doc_h(r, 2, "Reproduce");
    cli_doc_p(r, "`roughgas collect %s` gives every key of every point's "
             "summary.json as a column (species.NAME.KEY, pairs.A-B.KEY for "
             "mixtures); `roughgas report %s` writes this report again.",
          dir, dir);
    cli_doc_end_list(r);
    return 0;
}

rg_status cli_render_sweep_report(const char *dir, char *err, size_t len)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/sweep.tsv", dir);
    rgtsv sw, t;
    memset(&sw, 0, sizeof sw);
    memset(&t, 0, sizeof t);
    rg_status st = rgtsv_read(path, (size_t)1 << 28, RGTSV_TABS, &sw, err, len);
    if (st != RG_OK) return st;
    sbuf table = {NULL, 0, 0, 0}, notes = {NULL, 0, 0, 0};
    rgcol_result cr;
    memset(&cr, 0, sizeof cr);
    st = rgcol_collect(dir, &table, &notes, &cr, err, len);
    sb_free(&notes);
    if (st == RG_ERR_MISSING) { /* nothing complete yet: an empty table */
        st = RG_OK;
        sb_free(&table);
        table.s = strdup("point\n");
        table.n = table.s ? 6 : 0;
        if (!table.s) st = RG_ERR_NOMEM;
    }
    if (st == RG_OK) {
        st = rgtsv_parse(table.s, table.n, RGTSV_TABS, 0, &t, err, len);
        table.s = NULL; /* the table owns the text */
    }
    sb_free(&table);
    if (st != RG_OK) {
        rgtsv_free(&sw);
        return st;
    }
    cli_doc r;
    memset(&r, 0, sizeof r);
    if ((st = rgd_open(&r.md, dir, "report.md", err, len)) == RG_OK &&
        (st = rgd_open(&r.html, dir, "report.html", err, len)) != RG_OK)
        rgd_abort(&r.md);
    if (st == RG_OK) {
        fputs("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>"
              "Sweep report</title>\n<style>body{font-family:sans-serif;"
              "max-width:70em;margin:auto}table{border-collapse:collapse}"
              "td,th{border:1px solid #999;padding:3px 6px;vertical-align:"
              "top}</style></head><body>\n",
              r.html.f);
        sweep_body(&r, dir, &sw, &t, &cr);
        fputs("</body></html>\n", r.html.f);
        if ((st = rgd_commit(&r.md, err, len)) != RG_OK) rgd_abort(&r.html);
        else st = rgd_commit(&r.html, err, len);
    }
    rgtsv_free(&t);
    rgtsv_free(&sw);
    return st;
}

rg_status cli_render_report(const char *out, const rgp_cfg *c, char *err,
                            size_t len)
{
    rgpd d;
    rg_status st = rgpd_open(&d, out, c, err, len);
    if (st != RG_OK) return st;
    cli_doc r;
    memset(&r, 0, sizeof r);
    if ((st = rgd_open(&r.md, out, "report.md", err, len)) != RG_OK) {
        rgpd_close(&d);
        return st;
    }
    if ((st = rgd_open(&r.html, out, "report.html", err, len)) != RG_OK) {
        rgd_abort(&r.md);
        rgpd_close(&d);
        return st;
    }
    fputs(rgp_is_hcs(c)
              ? "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>"
                "The cooling state of rough spheres with roughgas</title>\n"
          : rgp_is_friction(c)
              ? "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>"
                "Friction study with roughgas</title>\n"
              : "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>"
                "Gayen &amp; Alam (2008) reproduced with roughgas</title>\n",
          r.html.f);
    fputs("<style>body{"
          "font-family:sans-serif;max-width:70em;margin:auto}table{border-"
          "collapse:collapse}td,th{border:1px solid #999;padding:3px 6px;"
          "vertical-align:top}</style></head><body>\n",
          r.html.f);
    if (rgp_is_hcs(c)) cli_render_hcs(&r, &d);
    else if (rgp_is_friction(c)) study_body(&r, &d);
    else report_body(&r, &d);
    fputs("</body></html>\n", r.html.f);
    rgpd_close(&d);
    if ((st = rgd_commit(&r.md, err, len)) != RG_OK) {
        rgd_abort(&r.html);
        return st;
    }
    return rgd_commit(&r.html, err, len);
}

/*
 * paper.c - the study of Gayen & Alam (2008) as data (see paper.h).
 */
#include "paper.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "collide.h"
#include "durable.h"
#include "hcsstat.h"
#include "run.h"
#include "tsv.h"

/* The paper's grid (Figs. 1b, 2, 4): beta = -0.999 where the paper uses it
 * (the perfectly smooth limit with e = 1 has nothing to dissipate). */
static const char *const PAPER_E[] = {"1", "0.99", "0.9", "0.7", "0.5"};
static const char *const PAPER_BETA[] = {"-0.999", "-0.75", "-0.5",
                                         "-0.25",  "0",     "0.25",
                                         "0.5",    "0.75",  "1"};
#define NE (sizeof PAPER_E / sizeof *PAPER_E)
#define NBETA (sizeof PAPER_BETA / sizeof *PAPER_BETA)

const rgp_mode RGP_MODES[2] = {{"quick", 200, 800, 2000},
                               {"full", 10000, 50000, 30000}};

/* The friction study's grid: the paper's three dissipative e
 * that relax quickly, a measured beta0 (glass, cellulose acetate: about
 * 0.4) and the perfectly rough one, mu from frictionless to constant beta.
 * Its presets: the paper's run lengths (36 points at N 8000; roughgas
 * paper prints the expected time first, from rgp_calibrate). */
static const char *const STUDY_E[] = {"0.9", "0.7", "0.5"};
static const char *const STUDY_BETA[] = {"0.4", "1"};
static const char *const STUDY_MU[] = {"0", "0.05", "0.1", "0.2", "0.5", "inf"};
#define SNE (sizeof STUDY_E / sizeof *STUDY_E)
#define SNBETA (sizeof STUDY_BETA / sizeof *STUDY_BETA)
#define SNMU (sizeof STUDY_MU / sizeof *STUDY_MU)

const rgp_mode RGP_STUDY_MODES[2] = {{"quick", 200, 800, 2000},
                                     {"full", 10000, 50000, 30000}};

/* The tails preset: the two series of the paper's fits of
 * alpha(e), long enough for bins out to x = 5 with >= 100 counts. A
 * Gaussian has the thinnest tail: P(5) = exp(-12.5) of P(0), so a bin of
 * 0.05 sigma at x = 5 collects 3 N 0.05 exp(-12.5) / sqrt(2 pi) = 1.8e-3
 * counts per sample of N = 8000 pooled components, and 100 counts take
 * 56000 samples: 60000 collisions per particle measured, the paper's own
 * length. The warm-up rule as the full mode's from 1000 (the runs start
 * near their steady states). */
static const char *const TAILS_E[] = {"0.99", "0.9", "0.7", "0.5"};
static const char *const TAILS_BETA[] = {"-0.999", "1"};
#define TNE (sizeof TAILS_E / sizeof *TAILS_E)
#define TNBETA (sizeof TAILS_BETA / sizeof *TAILS_BETA)
const rgp_mode RGP_TAILS_MODE = {"tails", 1000, 60000, 30000};

/* The cooling-state study's grid (docs/hcs.md) and presets. */
static const char *const HCS_E[] = {"0.9", "0.7", "0.5"};
static const char *const HCS_BETA[] = {"-0.999", "-0.99", "-0.95", "-0.9",
                                       "-0.75",  "-0.5",  "-0.25", "0",
                                       "0.25",   "0.5",   "0.75",  "0.9",
                                       "1"};
#define HNE (sizeof HCS_E / sizeof *HCS_E)
#define HNBETA (sizeof HCS_BETA / sizeof *HCS_BETA)
const rgp_mode RGP_HCS_MODES[3] = {{"quick", 20, 60, 60},
                                   {"standard", 100, 300, 300},
                                   {"full", 300, 400, 1000}};
const long RGP_HCS_NMODE[3] = {1000, 8000, 8000};

static const rgp_figure HCS_FIGURES[] = {
    {"hcs_lambda", "HCS 1: ⟨cos²Ψ⟩ against β for each e, cooling (filled) "
                   "and white-noise driven (open), with 1/3 (no "
                   "correlation) dashed"},
    {"hcs_ratio", "HCS 2: θ/T against β for each e, cooling with the "
                  "Huthmann-Zippelius closure (lines) and driven with the "
                  "spins' balance (dashed)"},
    {"hcs_cumulants", "HCS 3: the cumulants a20 (top), a02 (middle) and a11 "
                      "(bottom) against β, cooling (left) and driven (right); "
                      "a20's smooth first-Sonine values at β = −1 as "
                      "crosses"},
    {"hcs_settle", "HCS 4: collisions per particle until θ/T (top) and "
                   "⟨cos²Ψ⟩ (bottom) stay within their errors of the final "
                   "values, from θ/T = 1, against β"},
    {"hcs_pcos", "HCS 5: P(cos Ψ) in the cooling state at e = 0.7 for a few "
                 "β (global C and Ω, the second half of each run)"}};
#define NHFIG (sizeof HCS_FIGURES / sizeof *HCS_FIGURES)

static const rgp_figure STUDY_FIGURES[] = {
    {"fric1", "Friction 1: ⟨cos²Ψ⟩ (top) and θ/(θ+T) (bottom) against μ "
              "for each e; β0 = 0.4 left, β0 = 1 right; μ = ∞ is constant "
              "β = β0; open symbols: no steady state"},
    {"fric2", "Friction 2: tail exponents α_C (top) and α_Ω (bottom) "
              "against μ for each e; β0 = 0.4 left, β0 = 1 right"},
    {"fric3", "Friction 3: the fraction of sliding collisions (top), T in "
              "units of (γ̇d)² (middle) and the tangential share of the "
              "dissipation (bottom) against μ"},
    {"fric4", "Friction 4: G_CC^xx(r/d) / ⟨C_x²⟩ at the most inelastic e "
              "for each μ; β0 = 0.4 left, β0 = 1 right"}};
#define NSFIG (sizeof STUDY_FIGURES / sizeof *STUDY_FIGURES)

const rgp_figure RGP_FIGURES[RGP_NFIG] = {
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
    {"fig4local", "Beyond Fig. 4: the local exponent d ln(−ln P)/d ln x of "
                  "the pooled VDFs (P(0) = 1), C (top) and Ω (bottom), at "
                  "β = −0.999 (left) and β = 1 (right) for each e; flat and "
                  "equal to α where P = exp(−γx^α) holds; open symbols: no "
                  "steady state"},
    {"fig5", "Fig. 5: spatial velocity correlation G_CC^xx(r/d) at β = 0 "
             "(main) and β = −0.999 (inset)"}};

void rgp_cfg_init(rgp_cfg *c, const rgp_mode *m, long N, double warmup,
                  double collisions, unsigned long long seed)
{
    memset(c, 0, sizeof *c);
    c->N = N;
    c->Nlo = N / 2;
    c->Nhi = 2 * N;
    c->warmup = isfinite(warmup) ? warmup : m->warmup;
    c->warmup_cap = fmax(m->warmup_cap, c->warmup);
    c->collisions = isfinite(collisions) ? collisions : m->collisions;
    c->seed = seed;
    c->kappa = RGP_KAPPA;
    c->expected_cpu = NAN;
    int custom = c->N != RGP_N || c->warmup != m->warmup ||
                 c->collisions != m->collisions;
    snprintf(c->mode, sizeof c->mode, "%s", custom ? "custom" : m->name);
    c->ne = (int)NE;
    c->nbeta = (int)NBETA;
    for (size_t i = 0; i < NE; i++) snprintf(c->e[i], 16, "%s", PAPER_E[i]);
    for (size_t i = 0; i < NBETA; i++)
        snprintf(c->beta[i], 16, "%s", PAPER_BETA[i]);
}

void rgp_cfg_init_friction(rgp_cfg *c, const rgp_mode *m, long N,
                           double warmup, double collisions,
                           unsigned long long seed)
{
    rgp_cfg_init(c, m, N, warmup, collisions, seed);
    int custom = c->N != RGP_STUDY_N || c->warmup != m->warmup ||
                 c->collisions != m->collisions;
    snprintf(c->mode, sizeof c->mode, "%s", custom ? "custom" : m->name);
    snprintf(c->study, sizeof c->study, "friction");
    c->Nlo = c->Nhi = N;
    c->ne = (int)SNE;
    c->nbeta = (int)SNBETA;
    c->nmu = (int)SNMU;
    for (size_t i = 0; i < SNE; i++) snprintf(c->e[i], 16, "%s", STUDY_E[i]);
    for (size_t i = 0; i < SNBETA; i++)
        snprintf(c->beta[i], 16, "%s", STUDY_BETA[i]);
    for (size_t i = 0; i < SNMU; i++) snprintf(c->mu[i], 16, "%s", STUDY_MU[i]);
}

void rgp_cfg_init_hcs(rgp_cfg *c, const rgp_mode *m, long N, double warmup,
                      double collisions, unsigned long long seed)
{
    rgp_cfg_init(c, m, N, warmup, collisions, seed);
    c->warmup_cap = fmax(m->warmup_cap, c->warmup);
    long Nm = RGP_HCS_NMODE[m - RGP_HCS_MODES];
    int custom = c->N != Nm || c->warmup != m->warmup ||
                 c->collisions != m->collisions;
    snprintf(c->mode, sizeof c->mode, "%s", custom ? "custom" : m->name);
    snprintf(c->study, sizeof c->study, "hcs");
    c->Nlo = N;
    c->Nhi = 2 * N;
    c->ne = (int)HNE;
    c->nbeta = (int)HNBETA;
    for (size_t i = 0; i < HNE; i++) snprintf(c->e[i], 16, "%s", HCS_E[i]);
    for (size_t i = 0; i < HNBETA; i++)
        snprintf(c->beta[i], 16, "%s", HCS_BETA[i]);
}

int rgp_is_hcs(const rgp_cfg *c) { return strcmp(c->study, "hcs") == 0; }

int rgp_point_driven(const rgp_cfg *c, int idx)
{
    return rgp_is_hcs(c) && idx > c->ne * c->nbeta;
}

void rgp_hcs_drive(const rgp_cfg *c, double e, double beta, char *chi2,
                   size_t len, double *theta0)
{
    double k = c->kappa, eta = k * (1 + beta) / (2 * (1 + k)), q = eta / k;
    double A = (1 - e * e) / 4 + eta * (1 - eta), B = eta * eta / k,
           C = q * (1 - q), r = rga_hcs_white_theta_over_T(k, beta);
    double phi = RGP_PHI, chi = (1 - phi / 2) / pow(1 - phi, 3),
           nu = 4 * chi * (6 * phi / M_PI) * sqrt(M_PI);
    snprintf(chi2, len, "%.4g", 4.0 / 3.0 * nu * ((A - B) - (B - C) * r));
    char buf[32];
    snprintf(buf, sizeof buf, "%.4g", r);
    *theta0 = atof(buf);
}

int rgp_is_friction(const rgp_cfg *c) { return strcmp(c->study, "friction") == 0; }

int rgp_is_tails(const rgp_cfg *c) { return strcmp(c->study, "tails") == 0; }

void rgp_cfg_init_tails(rgp_cfg *c, long N, double warmup, double collisions,
                        unsigned long long seed)
{
    rgp_cfg_init(c, &RGP_TAILS_MODE, N, warmup, collisions, seed);
    snprintf(c->study, sizeof c->study, "tails");
    c->Nlo = c->Nhi = N;
    c->ne = (int)TNE;
    c->nbeta = (int)TNBETA;
    for (size_t i = 0; i < TNE; i++) snprintf(c->e[i], 16, "%s", TAILS_E[i]);
    for (size_t i = 0; i < TNBETA; i++)
        snprintf(c->beta[i], 16, "%s", TAILS_BETA[i]);
}

const rgp_figure *rgp_figures(const rgp_cfg *c, size_t *n)
{
    if (rgp_is_friction(c)) {
        *n = NSFIG;
        return STUDY_FIGURES;
    }
    if (rgp_is_hcs(c)) {
        *n = NHFIG;
        return HCS_FIGURES;
    }
    if (rgp_is_tails(c)) { /* fig4 and fig4local */
        *n = 2;
        return &RGP_FIGURES[5];
    }
    *n = RGP_NFIG;
    return RGP_FIGURES;
}

double rgp_spin_relaxation(double kappa, double beta)
{
    double q = (1 + beta) / (2 * (1 + kappa)); /* eta_t / kappa */
    return 4.0 / 3.0 * q * (1 - q);
}

/* The warm-up of a friction point is the constant-beta rule's at beta0:
 * friction only lowers the tangential dissipation, and at the study's e
 * the normal part alone gives 5 / eps below the plain warm-up (and the
 * spins of beta0 0.4 and 1 relax within 20 collisions per particle). */
double rgp_point_warmup(const rgp_cfg *c, double e, double beta)
{
    if (rgp_is_hcs(c)) { /* driven points; the spins start at balance */
        double eh = ((1 - e * e) + c->kappa / (1 + c->kappa) * (1 - beta * beta)) / 3;
        return ceil(fmin(c->warmup_cap, fmax(c->warmup, 5 / eh)));
    }
    double eps = ((1 - e * e) + c->kappa / (1 + c->kappa) * (1 - beta * beta)) / 3;
    if (!(eps > 1e-12)) return c->warmup;
    double w = fmax(c->warmup, 5 / eps), rot = rgp_spin_relaxation(c->kappa, beta);
    if (rot > 0) w = fmax(w, 5 / rot);
    return ceil(fmin(c->warmup_cap, w));
}

double rgp_steady_T(double phi, double kappa, double shear, double e,
                    double beta)
{
    double r = rgc_theta_over_T_theory(kappa, beta);
    double D = (1 - e * e) + kappa / (1 + kappa) * (1 - beta * beta) * (1 + r / kappa);
    if (!(D > 0) || !(phi > 0) || !(shear > 0)) return NAN;
    double zs = D / 2.4;                      /* zeta / nu_eta */
    double as = sqrt(1.5 * zs) * (1 + zs);    /* shear / nu_eta */
    double nu = shear / (0.8 * as);           /* collisions per particle per time */
    double chi = (1 - phi / 2) / pow(1 - phi, 3), n = 6 * phi / M_PI;
    double s = nu / (4 * chi * n * sqrt(M_PI)); /* sqrt(T) */
    return s * s;
}

void rgp_point_start(const rgp_cfg *c, double e, double beta, double *T0,
                     double *theta0)
{
    double T = rgp_steady_T(RGP_PHI, c->kappa, RGP_SHEAR, e, beta);
    if (!isfinite(T) || !(T > 0) || !(T < 1e11)) {
        *T0 = *theta0 = 1; /* no steady state: the default start */
        return;
    }
    /* four significant digits: the table shows what the runs were given */
    char buf[32];
    snprintf(buf, sizeof buf, "%.4g", T);
    *T0 = atof(buf);
    snprintf(buf, sizeof buf, "%.4g", *T0 * rgc_theta_over_T_theory(c->kappa, beta));
    *theta0 = atof(buf);
}

void rgp_point_name(long N, const char *e, const char *beta, char *buf,
                    size_t len)
{
    snprintf(buf, len, "N%ld_e%s_beta%s", N, e, beta);
}

void rgp_point_name_mu(long N, const char *e, const char *beta,
                       const char *mu, char *buf, size_t len)
{
    snprintf(buf, len, "N%ld_e%s_beta%s_mu%s", N, e, beta, mu);
}

int rgp_npoints(const rgp_cfg *c)
{
    if (rgp_is_friction(c)) return c->ne * c->nbeta * c->nmu;
    if (rgp_is_tails(c)) return c->ne * c->nbeta;
    if (rgp_is_hcs(c)) return 2 * c->ne * c->nbeta + 1;
    return c->ne * (c->nbeta + 2);
}

const char *rgp_point_mu(const rgp_cfg *c, int idx)
{
    return rgp_is_friction(c) && c->nmu > 0 ? c->mu[idx % c->nmu] : NULL;
}

void rgp_point_dir(const rgp_cfg *c, int idx, char *buf, size_t len)
{
    long N;
    const char *e, *b, *mu = rgp_point_mu(c, idx);
    rgp_point(c, idx, &N, &e, &b);
    if (mu) {
        rgp_point_name_mu(N, e, b, mu, buf, len);
    } else if (rgp_is_hcs(c)) { /* named by the drive too, 0 cooling */
        char chi2[32] = "0";
        double th0;
        if (rgp_point_driven(c, idx))
            rgp_hcs_drive(c, atof(e), atof(b), chi2, sizeof chi2, &th0);
        snprintf(buf, len, "N%ld_e%s_beta%s_drive-white%s", N, e, b, chi2);
    } else {
        rgp_point_name(N, e, b, buf, len);
    }
}

void rgp_point(const rgp_cfg *c, int idx, long *N, const char **e,
               const char **beta)
{
    if (rgp_is_friction(c)) {
        int j = idx / c->nmu;
        *N = c->N, *e = c->e[j / c->nbeta], *beta = c->beta[j % c->nbeta];
        return;
    }
    if (rgp_is_tails(c)) {
        *N = c->N, *e = c->e[idx / c->nbeta], *beta = c->beta[idx % c->nbeta];
        return;
    }
    if (rgp_is_hcs(c)) { /* the 2N run, then cooling, then driven */
        int g = c->ne * c->nbeta, j = (idx - 1) % g;
        if (idx == 0) *N = c->Nhi, *e = "0.7", *beta = "0";
        else *N = c->N, *e = c->e[j / c->nbeta], *beta = c->beta[j % c->nbeta];
        return;
    }
    int grid = c->ne * c->nbeta;
    if (idx < c->ne) {
        *N = c->Nhi, *e = c->e[idx], *beta = "0";
    } else if (idx < c->ne + grid) {
        int j = idx - c->ne;
        *N = c->N, *e = c->e[j / c->nbeta], *beta = c->beta[j % c->nbeta];
    } else {
        *N = c->Nlo, *e = c->e[idx - c->ne - grid], *beta = "0";
    }
}

double rgp_grid_collisions(const rgp_cfg *c)
{
    double sum = 0;
    for (int p = 0; p < rgp_npoints(c); p++) {
        long N;
        const char *e, *b;
        rgp_point(c, p, &N, &e, &b);
        double w = rgp_is_hcs(c) && !rgp_point_driven(c, p)
                       ? 0.0
                       : rgp_point_warmup(c, atof(e), atof(b));
        sum += (double)N * (w + c->collisions);
    }
    return sum / 2.0;
}

void rgp_points_text(const rgp_cfg *c, sbuf *b)
{
    if (rgp_is_friction(c)) {
        sb_puts(b, "# the grid of roughgas paper --study friction (a roughgas "
                   "sweep table)\nN\te\tbeta\tmu\twarmup\n");
        for (int p = 0; p < rgp_npoints(c); p++) {
            long N;
            const char *e, *be;
            rgp_point(c, p, &N, &e, &be);
            sb_printf(b, "%ld\t%s\t%s\t%s\t%.17g\n", N, e, be,
                      rgp_point_mu(c, p),
                      rgp_point_warmup(c, atof(e), atof(be)));
        }
        return;
    }
    if (rgp_is_hcs(c)) {
        sb_puts(b, "# the grid of roughgas paper --study hcs (a roughgas sweep "
                   "table): free cooling from theta/T = 1 without warm-up, "
                   "and white-noise driving (rgp_hcs_drive); the TC model "
                   "(RGP_HCS_TC) against inelastic collapse\n"
                   "N\te\tbeta\tshear\twarmup\tsample-every\tdrive-white"
                   "\tT0\ttheta0\tflow-stop\ttc\n");
        for (int p = 0; p < rgp_npoints(c); p++) {
            long N;
            const char *e, *be;
            rgp_point(c, p, &N, &e, &be);
            char chi2[32] = "0";
            double th0 = 1, w = 0;
            if (rgp_point_driven(c, p)) {
                rgp_hcs_drive(c, atof(e), atof(be), chi2, sizeof chi2, &th0);
                w = rgp_point_warmup(c, atof(e), atof(be));
            }
            sb_printf(b, "%ld\t%s\t%s\t0\t%.17g\t%g\t%s\t1\t%.10g\t0\t%g\n",
                      N, e, be, w, RGP_HCS_SAMPLE, chi2, th0, RGP_HCS_TC);
        }
        return;
    }
    sb_puts(b, "# the grid of roughgas paper (a roughgas sweep table); T0 and "
               "theta0 start each run near its steady state (rgp_point_start)\n"
               "N\te\tbeta\twarmup\tT0\ttheta0\n");
    for (int p = 0; p < rgp_npoints(c); p++) {
        long N;
        const char *e, *be;
        rgp_point(c, p, &N, &e, &be);
        double T0, th0;
        rgp_point_start(c, atof(e), atof(be), &T0, &th0);
        sb_printf(b, "%ld\t%s\t%s\t%.17g\t%.10g\t%.10g\n", N, e, be,
                  rgp_point_warmup(c, atof(e), atof(be)), T0, th0);
    }
}

/* ---------------------------------------------------------------------- */
/* paper.cfg                                                              */

rg_status rgp_cfg_write(const char *out, const rgp_cfg *c, char *err,
                        size_t len)
{
    sbuf b = {NULL, 0, 0, 0};
    sb_puts(&b, "# roughgas paper settings (compared when the command is run "
                "again)\n");
    sb_printf(&b, "mode %s\nN %ld\nNlo %ld\nNhi %ld\nwarmup %.17g\n", c->mode,
              c->N, c->Nlo, c->Nhi, c->warmup);
    sb_printf(&b, "warmup_cap %.17g\ncollisions %.17g\nseed %llu\nkappa %.17g\ne",
              c->warmup_cap, c->collisions, c->seed, c->kappa);
    for (int i = 0; i < c->ne; i++) sb_printf(&b, " %s", c->e[i]);
    sb_puts(&b, "\nbeta");
    for (int i = 0; i < c->nbeta; i++) sb_printf(&b, " %s", c->beta[i]);
    if (c->study[0]) sb_printf(&b, "\nstudy %s", c->study);
    if (rgp_is_friction(c)) {
        sb_puts(&b, "\nmu");
        for (int i = 0; i < c->nmu; i++) sb_printf(&b, " %s", c->mu[i]);
    }
    sb_printf(&b, "\n# not compared: the CPU time expected at the last start\n"
                  "expected_cpu %.6g\n",
              c->expected_cpu);
    if (b.oom) {
        sb_free(&b);
        snprintf(err, len, "out of memory");
        return RG_ERR_NOMEM;
    }
    char path[RGD_PATH];
    snprintf(path, sizeof path, "%s/paper.cfg", out);
    rg_status st = rgd_write(path, b.s, b.n, err, len);
    sb_free(&b);
    return st;
}

/* A whole string as a finite number. */
static int parse_num(const char *s, double *out)
{
    *out = rgtsv_num(s);
    return isfinite(*out) ? 0 : -1;
}

/* Blank-separated words of rest into dst (each shorter than 16 bytes, at
 * most max); 0, or -1 when there are none, too many or too long ones. */
static int cfg_words(char *rest, char (*dst)[16], int max, int *n)
{
    *n = 0;
    char *p = rest;
    for (;;) {
        p += strspn(p, " \t");
        if (!*p) break;
        size_t k = strcspn(p, " \t");
        if (*n == max || k >= 16) return -1;
        memcpy(dst[*n], p, k);
        dst[(*n)++][k] = '\0';
        p += k;
    }
    return *n > 0 ? 0 : -1;
}

rg_status rgp_cfg_read(const char *out, rgp_cfg *c, char *err, size_t len)
{
    char path[RGD_PATH], *text = NULL, rderr[512];
    size_t n;
    snprintf(path, sizeof path, "%s/paper.cfg", out);
    rg_status st = rgd_read(path, 1u << 20, &text, &n, rderr, sizeof rderr);
    if (st != RG_OK) {
        snprintf(err, len, "%.400s (not a roughgas paper directory?)", rderr);
        return st;
    }
    memset(c, 0, sizeof *c);
    c->expected_cpu = NAN;
    int seen = 0, bad = 0, ln = 0;
    for (char *line = text, *next; !bad && line && *line; line = next) {
        next = strchr(line, '\n');
        if (next) *next++ = '\0';
        ln++;
        line[strcspn(line, "\r")] = '\0';
        if (line[0] == '#' || line[0] == '\0') continue;
        char *sp = strchr(line, ' ');
        if (!sp) {
            bad = 1;
            break;
        }
        *sp = '\0';
        char *v = sp + 1;
        double x = NAN;
        int num = parse_num(v, &x) == 0;
        if (strcmp(line, "mode") == 0 && strlen(v) < sizeof c->mode) {
            snprintf(c->mode, sizeof c->mode, "%s", v);
            seen |= 1;
        } else if (strcmp(line, "N") == 0 && num && x >= 2 && x <= 1e7) {
            c->N = (long)x;
            seen |= 2;
        } else if (strcmp(line, "Nlo") == 0 && num && x >= 2 && x <= 1e7) {
            c->Nlo = (long)x;
            seen |= 4;
        } else if (strcmp(line, "Nhi") == 0 && num && x >= 2 && x <= 1e7) {
            c->Nhi = (long)x;
            seen |= 8;
        } else if (strcmp(line, "warmup") == 0 && num && x >= 0) {
            c->warmup = x;
            seen |= 16;
        } else if (strcmp(line, "expected_cpu") == 0) {
            c->expected_cpu = num ? x : (double)NAN;
        } else if (strcmp(line, "warmup_cap") == 0 && num && x >= 0) {
            c->warmup_cap = x;
            seen |= 1024;
        } else if (strcmp(line, "collisions") == 0 && num && x > 0) {
            c->collisions = x;
            seen |= 32;
        } else if (strcmp(line, "seed") == 0 && num && x >= 0) {
            c->seed = strtoull(v, NULL, 10);
            seen |= 64;
        } else if (strcmp(line, "kappa") == 0 && num && x > 0) {
            c->kappa = x;
            seen |= 128;
        } else if (strcmp(line, "e") == 0 &&
                   cfg_words(v, c->e, RGP_MAX_E, &c->ne) == 0) {
            seen |= 256;
        } else if (strcmp(line, "beta") == 0 &&
                   cfg_words(v, c->beta, RGP_MAX_BETA, &c->nbeta) == 0) {
            seen |= 512;
        } else if (strcmp(line, "study") == 0 &&
                   (strcmp(v, "friction") == 0 || strcmp(v, "tails") == 0 ||
                    strcmp(v, "hcs") == 0)) {
            snprintf(c->study, sizeof c->study, "%s", v);
            seen |= 2048;
        } else if (strcmp(line, "mu") == 0 &&
                   cfg_words(v, c->mu, RGP_MAX_MU, &c->nmu) == 0) {
            seen |= 4096;
        } else {
            bad = 1;
        }
    }
    free(text);
    /* a study names its mu values; the 2008 paper has neither line */
    /* the tails preset names no mu either */
    if (!bad && seen != 2047 && seen != (2047 | 2048 | 4096) &&
        !(seen == (2047 | 2048) && (strcmp(c->study, "tails") == 0 ||
                                    strcmp(c->study, "hcs") == 0)))
        bad = -1;
    if (bad) {
        if (bad > 0)
            snprintf(err, len, "%.300s:%d: a malformed or unknown setting",
                     path, ln);
        else
            snprintf(err, len, "%.300s: a setting is missing", path);
        return RG_ERR_FORMAT;
    }
    return RG_OK;
}

int rgp_cfg_same(const rgp_cfg *a, const rgp_cfg *b)
{
    if (a->N != b->N || a->Nlo != b->Nlo || a->Nhi != b->Nhi ||
        a->warmup != b->warmup || a->warmup_cap != b->warmup_cap ||
        a->collisions != b->collisions ||
        a->seed != b->seed || a->kappa != b->kappa || a->ne != b->ne ||
        a->nbeta != b->nbeta || strcmp(a->study, b->study) != 0 ||
        a->nmu != b->nmu)
        return 0;
    for (int i = 0; i < a->nmu; i++)
        if (strcmp(a->mu[i], b->mu[i]) != 0) return 0;
    for (int i = 0; i < a->ne; i++)
        if (strcmp(a->e[i], b->e[i]) != 0) return 0;
    for (int i = 0; i < a->nbeta; i++)
        if (strcmp(a->beta[i], b->beta[i]) != 0) return 0;
    return 1;
}

/* ---------------------------------------------------------------------- */
/* calibration                                                            */

/* Collisions per CPU second of a short run of rc (its N given). */
static double calibrate_run(const rg_run_config *rc0,
                            double (*cpu_seconds)(void))
{
    rg_run_config rc = *rc0;
    long N = rc.p.N;
    rg_run *r = NULL;
    char err[256];
    double t0 = cpu_seconds();
    if (rgrun_create(&rc, &r, err, sizeof err) != RG_OK) return NAN;
    rg_status st;
    do st = rgrun_advance(r, 1u << 20);
    while (st == RG_OK);
    double cpu = cpu_seconds() - t0;
    double coll = rgrun_cpp(r) * (double)N / 2.0;
    rgrun_destroy(r);
    return st == RG_END && cpu > 0 ? coll / cpu : (double)NAN;
}

double rgp_calibrate(long N, double kappa, double (*cpu_seconds)(void))
{
    rg_run_config rc;
    rgrun_config_default(&rc);
    rc.p.N = (int)N;
    rc.p.kappa = kappa;
    rc.warmup = 2;
    rc.collisions = 10;
    return calibrate_run(&rc, cpu_seconds);
}

double rgp_calibrate_cfg(const rgp_cfg *c, double (*cpu_seconds)(void))
{
    if (!rgp_is_hcs(c)) return rgp_calibrate(c->N, c->kappa, cpu_seconds);
    rg_run_config rc; /* a cooling run of the study's kind */
    rgrun_config_default(&rc);
    rc.p.N = (int)c->N;
    rc.p.kappa = c->kappa;
    rc.p.e = 0.7;
    rc.p.beta = 0;
    rc.p.shear = 0;
    rc.p.tc = RGP_HCS_TC;
    rc.warmup = 0;
    rc.collisions = 12;
    rc.sample_every = RGP_HCS_SAMPLE;
    return calibrate_run(&rc, cpu_seconds);
}

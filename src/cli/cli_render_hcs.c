/*
 * cli_render_hcs.c - the cooling-state study's report (see
 * cli_render_hcs.h): every number comes from hcs.h on the directory's
 * table.tsv and series.
 */
#include "cli_render_hcs.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "claims.h"
#include "hcs.h"
#include "version.h"

static void what_was_run(cli_doc *r, const rgpd *d)
{
    const rgp_cfg *c = d->c;
    char elist[128] = "", blist[256] = "";
    for (int i = 0; i < c->ne; i++)
        cli_doc_list_add(elist, sizeof elist, c->e[i]);
    for (int i = 0; i < c->nbeta; i++)
        cli_doc_list_add(blist, sizeof blist, c->beta[i]);
    cli_doc_h(r, 2, "What was run");
    cli_doc_li(r, "Preset %s: %d runs, seed %llu, κ = %g, φ = %g, no shear. "
                  "Free cooling at e in {%s} and β in {%s} at N = %ld from a "
                  "Maxwellian with θ/T = 1, %g collisions per particle each "
                  "without warm-up; one more at N = %ld, e = 0.7, β = 0.",
               c->mode, rgp_npoints(c), c->seed, c->kappa, RGP_PHI, elist,
               blist, c->N, c->collisions, c->Nhi);
    cli_doc_li(r, "The same grid under white noise on the translations "
                  "(--drive-white χ² chosen for a steady T near 1, θ0 at the "
                  "spins' balance): a warm-up of %g to %g collisions per "
                  "particle (5/ε), then %g measured.",
               c->warmup, c->warmup_cap, c->collisions);
    cli_doc_li(r, "A sample every %g collisions per particle; the observables "
                  "of each sample are those of cellobs_hcs (global C = v − "
                  "⟨v⟩ and Ω = ω − ⟨ω⟩, scaled by their own thermal speeds).",
               RGP_HCS_SAMPLE);
}

static void claims_section(cli_doc *r, const rgpd *d)
{
    rghcs_claim cl[RGHCS_NCLAIM];
    rghcs_claims(d, cl);
    int yes = 0, no = 0, nj = 0;
    for (int k = 0; k < RGHCS_NCLAIM; k++) {
        if (cl[k].holds > 0) yes++;
        else if (cl[k].holds == 0) no++;
        else nj++;
    }
    cli_doc_h(r, 2, "Claims");
    cli_doc_p(r, "%d of %d claims confirmed, %d not confirmed, %d not judged. "
                 "Rules: %s",
              yes, RGHCS_NCLAIM, no, nj, rghcs_rules_text());
    const char *head[4] = {"", "Claim", "Measured", "Verdict"};
    cli_doc_row(r, 1, 4, head);
    for (int k = 0; k < RGHCS_NCLAIM; k++) {
        char num[8];
        snprintf(num, sizeof num, "%d", k + 1);
        const char *row[4] = {num, cl[k].claim, cl[k].ours, cl[k].verdict};
        cli_doc_row(r, 0, 4, row);
    }
    cli_doc_table_end(r);
}

static void points_section(cli_doc *r, const rgpd *d)
{
    cli_doc_h(r, 2, "Points");
    cli_doc_p(r, "Means over the second half of each run with blocking "
                 "errors; θ/T theory: Huthmann-Zippelius (cooling) or the "
                 "spins' balance (driven); settling in collisions per "
                 "particle (∞: not within the run); flow: the largest share "
                 "of the kinetic energy in the mean velocities of 2³ cells "
                 "over its value in a homogeneous gas.");
    const char *head[12] = {"run",     "e",     "β",   "θ/T",
                            "theory",  "⟨cos²Ψ⟩", "⟨P₂⟩", "a20",
                            "a02",     "a11",   "settle θ/T, Λ", "flow"};
    cli_doc_row(r, 1, 12, head);
    for (int i = 0; i < rgp_npoints(d->c); i++) {
        rghcs_pt p;
        if (rghcs_measure(d, i, &p) != 0) continue;
        char kind[32], e[16], b[16], c1[48], c2[24], c3[48], c4[48], c5[48],
            c6[48], c7[48], c8[24], c9[48];
        snprintf(kind, sizeof kind, "%s N %ld", p.driven ? "driven" : "cooling",
                 p.N);
        snprintf(e, sizeof e, "%g", p.e);
        snprintf(b, sizeof b, "%g", p.beta);
        rgcl_pm(c1, sizeof c1, p.r, p.r_err);
        snprintf(c2, sizeof c2, "%.4g", p.r_th);
        rgcl_pm(c3, sizeof c3, p.L, p.L_err);
        rgcl_pm(c9, sizeof c9, p.P2, p.P2_err);
        rgcl_pm(c4, sizeof c4, p.a20, p.a20_err);
        rgcl_pm(c5, sizeof c5, p.a02, p.a02_err);
        rgcl_pm(c6, sizeof c6, p.a11, p.a11_err);
        if (p.driven) snprintf(c7, sizeof c7, "-");
        else snprintf(c7, sizeof c7, "%g, %g", p.settle_r, p.settle_L);
        if (isfinite(p.flow2 / p.flow2_hom))
            snprintf(c8, sizeof c8, "%.2g", p.flow2 / p.flow2_hom);
        else
            snprintf(c8, sizeof c8, "-"); /* driven: no flow watch */
        const char *row[12] = {kind, e, b, c1, c2, c3, c9, c4, c5, c6, c7, c8};
        cli_doc_row(r, 0, 12, row);
    }
    cli_doc_table_end(r);
}

/* the 2N run against the run at N of the same (e, beta) */
static void size_section(cli_doc *r, const rgpd *d)
{
    const rgp_cfg *c = d->c;
    int ie = rgpd_find_e(c, "0.7"), ib = rgpd_find_beta(c, "0");
    rghcs_pt a, b;
    if (ie < 0 || ib < 0 || rghcs_measure(d, 0, &b) != 0 ||
        rghcs_measure(d, 1 + ie * c->nbeta + ib, &a) != 0)
        return;
    cli_doc_h(r, 2, "Size");
    const char *what[4] = {"θ/T", "⟨cos²Ψ⟩", "a20", "a11"};
    double x[4][4] = {{a.r, a.r_err, b.r, b.r_err},
                      {a.L, a.L_err, b.L, b.L_err},
                      {a.a20, a.a20_err, b.a20, b.a20_err},
                      {a.a11, a.a11_err, b.a11, b.a11_err}};
    char line[1024] = "";
    for (int k = 0; k < 4; k++) {
        char u[48], v[48];
        rgcl_pm(u, sizeof u, x[k][0], x[k][1]);
        rgcl_pm(v, sizeof v, x[k][2], x[k][3]);
        snprintf(line + strlen(line), sizeof line - strlen(line),
                 "%s%s %s at N %ld, %s at N %ld (%+.1fσ)", k ? "; " : "",
                 what[k], u, a.N, v, b.N,
                 (x[k][2] - x[k][0]) / hypot(x[k][1], x[k][3]));
    }
    cli_doc_p(r, "Cooling at e = 0.7, β = 0: %s. Largest flow share over "
                 "its homogeneous value: %.2g at N %ld, %.2g at N %ld.",
              line, a.flow2 / a.flow2_hom, a.N, b.flow2 / b.flow2_hom, b.N);
}

void cli_render_hcs(cli_doc *r, const rgpd *d)
{
    const rgp_cfg *c = d->c;
    cli_doc_h(r, 1, "The homogeneous cooling state of rough spheres");
    cli_doc_p(r, "Free cooling of rough inelastic hard spheres (constant e "
                 "and β) and the same gas under white-noise driving: θ/T, "
                 "the orientational correlation of velocity and spin, the "
                 "fourth cumulants and the time the cooling state takes to "
                 "settle (docs/hcs.md). Each verdict below is computed from "
                 "the measured values and their error bars. Written by "
                 "roughgas %s from the study directory %s.",
              RG_VERSION, d->out);
    what_was_run(r, d);
    claims_section(r, d);
    size_section(r, d);
    points_section(r, d);
    cli_render_figures(r, c);
    cli_doc_h(r, 2, "Reproduce");
    char cmd[4400];
    if (strcmp(c->mode, "custom") == 0)
        snprintf(cmd, sizeof cmd,
                 "build/roughgas paper --study hcs --N %ld --warmup %g "
                 "--collisions %g --seed %llu --out %s",
                 c->N, c->warmup, c->collisions, c->seed, d->out);
    else
        snprintf(cmd, sizeof cmd,
                 "build/roughgas paper --study hcs%s%s --seed %llu --out %s",
                 strcmp(c->mode, "standard") == 0 ? "" : " --",
                 strcmp(c->mode, "standard") == 0 ? "" : c->mode, c->seed,
                 d->out);
    cli_doc_code(r, cmd);
    cli_doc_p(r, "Run it again to carry on after a stop; `roughgas report %s` "
                 "writes this report again from the stored data.",
              d->out);
}

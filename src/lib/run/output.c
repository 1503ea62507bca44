/*
 * output.c - summary.json, timeseries.tsv, profile.tsv and extended XYZ,
 * each written atomically (see output.h).
 */
#include "output.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hcsstat.h"
#include "params.h"
#include "run_walls.h"

void rgout_json_number(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.17g", x);
    else
        fputs("null", f);
}

void rgout_json_box(FILE *f, const double box[3])
{
    fprintf(f, ",\n  \"box\": {\"x\": ");
    rgout_json_number(f, box[0]);
    fprintf(f, ", \"y\": ");
    rgout_json_number(f, box[1]);
    fprintf(f, ", \"z\": ");
    rgout_json_number(f, box[2]);
    fprintf(f, "}");
}

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

static void kv_num(FILE *f, const char *key, double x)
{
    fprintf(f, ",\n  \"%s\": ", key);
    rgout_json_number(f, x);
}

static void kv_str(FILE *f, const char *key, const char *s)
{
    fprintf(f, ",\n  \"%s\": ", key);
    json_string(f, s);
}

/* The paper's cell-wise statistics (cellobs.h): the same keys in
 * summary.json and analysis.json. */
static void json_cells(FILE *f, const rgco_summary *cs)
{
    kv_num(f, "Lambda_cell", cs->Lambda.mean);
    kv_num(f, "Lambda_cell_err", cs->Lambda.err);
    kv_num(f, "T_cell", cs->T.mean);
    kv_num(f, "T_cell_err", cs->T.err);
    kv_num(f, "theta_cell", cs->theta.mean);
    kv_num(f, "theta_cell_err", cs->theta.err);
    kv_num(f, "theta_over_T_cell", cs->theta_over_T.mean);
    kv_num(f, "theta_over_T_cell_err", cs->theta_over_T.err);
    kv_num(f, "alpha_C", cs->alpha_C);
    kv_num(f, "alpha_C_err", cs->alpha_C_err);
    kv_num(f, "gamma_C", cs->gamma_C);
    kv_num(f, "gamma_C_err", cs->gamma_C_err);
    kv_num(f, "alpha_Omega", cs->alpha_Omega);
    kv_num(f, "alpha_Omega_err", cs->alpha_Omega_err);
    kv_num(f, "gamma_Omega", cs->gamma_Omega);
    kv_num(f, "gamma_Omega_err", cs->gamma_Omega_err);
    kv_num(f, "flatness_C", cs->flatness_C[3]);
    kv_num(f, "flatness_Omega", cs->flatness_Omega[3]);
    for (int k = 0; k < cs->nvalues; k++) /* the observables' own */
        kv_num(f, cs->values[k].key, cs->values[k].value);
}

static void sub_num(FILE *f, const char *indent, int first, const char *key,
                    double x)
{
    fprintf(f, "%s\n%s\"%s\": ", first ? "" : ",", indent, key);
    rgout_json_number(f, x);
}

/* mu as the option spells it: a number, or "inf" (constant beta) */
static void sub_mu(FILE *f, const char *indent, double mu)
{
    if (mu < HUGE_VAL) sub_num(f, indent, 0, "mu", mu);
    else fprintf(f, ",\n%s\"mu\": \"inf\"", indent);
}

/* A species' cell-wise results (cellobs.h), under the global names. */
static void json_species_cells(FILE *f, const char *in,
                               const rgco_species_summary *q)
{
    sub_num(f, in, 0, "Lambda_cell", q->Lambda.mean);
    sub_num(f, in, 0, "Lambda_cell_err", q->Lambda.err);
    sub_num(f, in, 0, "T_cell", q->T.mean);
    sub_num(f, in, 0, "T_cell_err", q->T.err);
    sub_num(f, in, 0, "theta_cell", q->theta.mean);
    sub_num(f, in, 0, "theta_cell_err", q->theta.err);
    sub_num(f, in, 0, "theta_over_T_cell", q->theta_over_T.mean);
    sub_num(f, in, 0, "theta_over_T_cell_err", q->theta_over_T.err);
    sub_num(f, in, 0, "T_over_T0_cell", q->T_ratio.mean);
    sub_num(f, in, 0, "T_over_T0_cell_err", q->T_ratio.err);
    sub_num(f, in, 0, "alpha_C", q->alpha_C);
    sub_num(f, in, 0, "alpha_C_err", q->alpha_C_err);
    sub_num(f, in, 0, "gamma_C", q->gamma_C);
    sub_num(f, in, 0, "gamma_C_err", q->gamma_C_err);
    sub_num(f, in, 0, "alpha_Omega", q->alpha_Omega);
    sub_num(f, in, 0, "alpha_Omega_err", q->alpha_Omega_err);
    sub_num(f, in, 0, "gamma_Omega", q->gamma_Omega);
    sub_num(f, in, 0, "gamma_Omega_err", q->gamma_Omega_err);
    sub_num(f, in, 0, "flatness_C", q->flatness_C[3]);
    sub_num(f, in, 0, "flatness_Omega", q->flatness_Omega[3]);
}

/* A polydisperse species: its distribution as configured (the table's
 * mean is "diameter") and its particles' moments of the diameter. */
static void json_poly(FILE *f, const char *in, const rg_sim *sim,
                      const rg_species *sp, int a)
{
    static const char *const dist[] = {"given", "uniform", "lognormal"};
    fprintf(f, ",\n%s\"distribution\": \"%s\"", in,
            dist[sp->dist >= 0 && sp->dist <= 2 ? sp->dist : 0]);
    if (sp->dist != RG_DIST_NONE) {
        sub_num(f, in, 0, "width", sp->width);
        if (sp->dmin > 0.0) sub_num(f, in, 0, "cut_min", sp->dmin);
        if (sp->dmax > 0.0) sub_num(f, in, 0, "cut_max", sp->dmax);
        fprintf(f, ",\n%s\"mass_law\": \"%s\"", in,
                sp->mass_law == RG_MASS_EQUAL ? "equal" : "volume");
    }
    const double *d = rgs_diameters(sim);
    double mom[4] = {0, 0, 0, 0}, lo = HUGE_VAL, hi = 0.0;
    for (int i = 0; i < rgs_N(sim); i++) {
        if (rgs_species(sim, i) != a) continue;
        double x = d[i];
        mom[0] += 1.0, mom[1] += x, mom[2] += x * x, mom[3] += x * x * x;
        lo = fmin(lo, x), hi = fmax(hi, x);
    }
    for (int k = 1; k < 4; k++) mom[k] /= mom[0] > 0 ? mom[0] : 1.0;
    sub_num(f, in, 0, "d_mean", mom[1]);
    sub_num(f, in, 0, "d2_mean", mom[2]);
    sub_num(f, in, 0, "d3_mean", mom[3]);
    sub_num(f, in, 0, "d_width", sqrt(fmax(mom[2] - mom[1] * mom[1], 0.0)) /
                                     mom[1]);
    sub_num(f, in, 0, "d_min", lo);
    sub_num(f, in, 0, "d_max", hi);
}

/* A polydisperse run: "size_classes" keyed q1 .. q4, the quartiles of the
 * diameters, each with its diameters and its T and theta. */
static void json_classes(FILE *f, const rg_result *res)
{
    fprintf(f, ",\n  \"size_classes\": {");
    for (int k = 0; k < res->nclass; k++) {
        const rg_class_result *q = &res->size_class[k];
        const char *in = "      ";
        fprintf(f, "%s\n    \"q%d\": {\n      \"N\": %d", k ? "," : "", k + 1,
                q->N);
        sub_num(f, in, 0, "d_min", q->d_min);
        sub_num(f, in, 0, "d_max", q->d_max);
        sub_num(f, in, 0, "d_mean", q->d_mean);
        sub_num(f, in, 0, "T", q->T.mean);
        sub_num(f, in, 0, "T_err", q->T.err);
        sub_num(f, in, 0, "theta", q->theta.mean);
        sub_num(f, in, 0, "theta_err", q->theta.err);
        fprintf(f, "\n    }");
    }
    fprintf(f, "\n  }");
}

/* A mixture: "species" keyed by name (the table, then what was measured of
 * each) and "pairs" keyed "A-B" (each pair's law and its collisions). */
static void json_species(FILE *f, const rg_run_config *c, const rg_sim *sim,
                         const rg_result *res)
{
    const rg_mixture *m = &c->mix;
    int counts[RG_SPECIES_MAX] = {0};
    for (int i = 0; i < rgs_N(sim); i++) counts[rgs_species(sim, i)]++;
    fprintf(f, ",\n  \"species\": {");
    for (int a = 0; a < c->nspecies; a++) {
        const rg_species *sp = &m->sp[a];
        fprintf(f, "%s\n    ", a ? "," : "");
        json_string(f, c->species_name[a]);
        fprintf(f, ": {\n      \"index\": %d,\n      \"N\": %d", a, counts[a]);
        const char *in = "      ";
        sub_num(f, in, 0, "fraction", (double)counts[a] / rgs_N(sim));
        sub_num(f, in, 0, "diameter", sp->diameter);
        sub_num(f, in, 0, "mass", sp->mass);
        sub_num(f, in, 0, "kappa", sp->kappa);
        if (rgs_diameters(sim)) json_poly(f, in, sim, sp, a);
        if (a < res->nspecies) {
            const rg_species_result *q = &res->species[a];
            sub_num(f, in, 0, "T", q->T.mean);
            sub_num(f, in, 0, "T_err", q->T.err);
            sub_num(f, in, 0, "theta", q->theta.mean);
            sub_num(f, in, 0, "theta_err", q->theta.err);
            sub_num(f, in, 0, "theta_over_T", q->theta_over_T.mean);
            sub_num(f, in, 0, "theta_over_T_err", q->theta_over_T.err);
            sub_num(f, in, 0, "T_over_T0", q->T_ratio.mean);
            sub_num(f, in, 0, "T_over_T0_err", q->T_ratio.err);
            sub_num(f, in, 0, "Lambda", q->Lambda.mean);
            sub_num(f, in, 0, "Lambda_err", q->Lambda.err);
            static const char *ax = "xyz";
            for (int i = 0; i < 3; i++)
                for (int j = i; j < 3; j++) {
                    char key[24];
                    snprintf(key, sizeof key, "P_%c%c", ax[i], ax[j]);
                    sub_num(f, in, 0, key, 0.5 * (q->P[i][j] + q->P[j][i]));
                }
            sub_num(f, in, 0, "P", q->Pmean);
            sub_num(f, in, 0, "P_kin", q->Pmean_kin);
        }
        if (a < res->cells.nspecies)
            json_species_cells(f, in, &res->cells.species[a]);
        fprintf(f, "\n    }");
    }
    fprintf(f, "\n  }");
    fprintf(f, ",\n  \"pairs\": {");
    int first = 1;
    for (int a = 0; a < c->nspecies; a++)
        for (int b = a; b < c->nspecies; b++) {
            char key[2 * RGRUN_NAME_MAX + 2];
            snprintf(key, sizeof key, "%s-%s", c->species_name[a],
                     c->species_name[b]);
            fprintf(f, "%s\n    ", first ? "" : ",");
            first = 0;
            json_string(f, key);
            fprintf(f, ": {");
            const rg_contact *ct = &m->pair[a][b];
            const char *in = "      ";
            sub_num(f, in, 1, "e", ct->e);
            sub_num(f, in, 0, "beta", ct->beta);
            sub_mu(f, in, ct->mu);
            if (a < res->nspecies && b < res->nspecies)
                fprintf(f, ",\n%s\"collisions\": %llu", in,
                        (unsigned long long)res->pair_collisions[a][b]);
            fprintf(f, "\n    }");
        }
    fprintf(f, "\n  }");
}

/* "parameters": every row of the registry (params.h) under its name, as
 * the option spells it (numbers; "inf" as a string, JSON has none). */
static void json_parameters(FILE *f, const rg_run_config *c)
{
    fprintf(f, ",\n  \"parameters\": {");
    for (size_t k = 0; k < rg_param_count(); k++) {
        const rg_param *p = rg_param_at(k);
        char v[64];
        rg_param_format(p, c, v, sizeof v);
        fprintf(f, "%s\n    ", k ? "," : "");
        json_string(f, p->name);
        if (isfinite(rg_param_value(p, c))) fprintf(f, ": %s", v);
        else fprintf(f, ": \"%s\"", v);
    }
    fprintf(f, "\n  }");
}

double rgout_theta_over_T_theory(const rg_params *p)
{
    /* the closures are of one species' gas, free or sheared */
    if (p->mu < HUGE_VAL || p->visco > 0.0 || p->walls != RG_WALLS_NONE)
        return (double)NAN;
    if (p->mix && (p->mix->n > 1 || rgs_mixture_is_poly(p->mix)))
        return (double)NAN;
    if (p->shear > 0.0) return rgc_theta_over_T_theory(p->kappa, p->beta);
    if (p->drive_white > 0.0)
        return p->drive_spin ? (double)NAN
                             : rga_hcs_white_theta_over_T(p->kappa, p->beta);
    if (p->e == 1.0 && p->beta == -1.0) return (double)NAN;
    return rga_hcs_theta_over_T(p->kappa, p->e, p->beta);
}

rg_status rgout_summary(const char *dir, const rg_run *run, const rg_result *res,
                  const rg_timing *tm, char *err, size_t len)
{
    rgd_file a;
    rg_status st = rgd_open(&a, dir, "summary.json", err, len);
    if (st != RG_OK) return st;
    rgout_summary_write(a.f, run, res, tm);
    return rgd_commit(&a, err, len);
}

void rgout_summary_write(FILE *f, const rg_run *run, const rg_result *res,
                         const rg_timing *tm)
{
    const rg_run_config *c = rgrun_config(run);
    const rg_sim *sim = rgrun_sim(run);
    size_t nsamp;
    const rg_sample *smp = rgrun_samples(run, &nsamp);
    size_t nmeas = 0;
    for (size_t k = 0; k < nsamp; k++) nmeas += smp[k].measuring != 0;

    fprintf(f, "{\n  \"program\": \"roughgas\"");
    kv_str(f, "version", RG_VERSION);
    fprintf(f, ",\n  \"N\": %d", c->p.N);
    kv_num(f, "phi", c->p.phi);
    kv_num(f, "e", c->p.e);
    kv_num(f, "beta", c->p.beta);
    /* JSON has no infinity: constant beta (mu = inf) is the string "inf",
     * as the option is spelt */
    if (c->p.mu < HUGE_VAL) kv_num(f, "mu", c->p.mu);
    else kv_str(f, "mu", "inf");
    kv_num(f, "kappa", c->p.kappa);
    kv_num(f, "shear", c->p.shear);
    fprintf(f, ",\n  \"seed\": %llu", (unsigned long long)c->p.seed);
    kv_num(f, "T0", c->p.T0);
    kv_num(f, "warmup", c->warmup);
    kv_num(f, "collisions_per_particle", c->collisions);
    kv_num(f, "sample_every", c->sample_every);
    kv_num(f, "L", rgs_L(sim));
    double box[3];
    rgs_box(sim, box);
    rgout_json_box(f, box);
    fprintf(f, ",\n  \"cells_per_side\": %d", rgs_cells_per_side(sim));
    fprintf(f, ",\n  \"collisions\": %llu",
            (unsigned long long)rgs_collisions(sim));
    fprintf(f, ",\n  \"events\": %llu", (unsigned long long)rgs_events(sim));
    fprintf(f, ",\n  \"samples\": %zu", nmeas);
    kv_num(f, "time", res->t_measured);
    kv_num(f, "wall_seconds", tm->wall_seconds);
    kv_num(f, "cpu_seconds", tm->cpu_seconds);
    fprintf(f, ",\n  \"steady\": %s", res->steady ? "true" : "false");
    kv_str(f, "state", res->state);
    kv_str(f, "steady_reason", res->reason);
    kv_num(f, "T_drift", res->T_drift);
    kv_num(f, "theta_drift", res->theta_drift);
    kv_num(f, "Lambda_drift", res->Lambda_drift);
    fprintf(f, ",\n  \"rescales\": %d", res->rescales);
    /* free cooling's flow watch (run.h); null under shear */
    fprintf(f, ",\n  \"flow_stopped\": %s",
            rgrun_flow_stopped(run) ? "true" : "false");
    for (int n = 2; n <= 4; n += 2) {
        double fs, fe, fm;
        rgrun_flow(run, n, &fs, &fe, &fm, NULL);
        kv_num(f, n == 2 ? "flow_share" : "flow_share_4", fs);
        kv_num(f, n == 2 ? "flow_share_max" : "flow_share_4_max", fm);
        kv_num(f, n == 2 ? "flow_share_homogeneous" : "flow_share_4_homogeneous",
               fe);
    }
    kv_num(f, "T", res->T.mean);
    kv_num(f, "T_err", res->T.err);
    kv_num(f, "theta", res->theta.mean);
    kv_num(f, "theta_err", res->theta.err);
    kv_num(f, "theta_over_T", res->theta_over_T.mean);
    kv_num(f, "theta_over_T_err", res->theta_over_T.err);
    kv_num(f, "theta_over_T_drift", res->theta_over_T_drift);
    kv_num(f, "theta_over_T_theory", rgout_theta_over_T_theory(&c->p));
    kv_num(f, "Lambda", res->Lambda.mean);
    kv_num(f, "Lambda_err", res->Lambda.err);
    kv_num(f, "T_xx", res->Txx.mean);
    kv_num(f, "T_yy", res->Tyy.mean);
    kv_num(f, "T_zz", res->Tzz.mean);
    kv_num(f, "T_xy", res->Txy.mean);
    kv_num(f, "T_xy_err", res->Txy.err);
    static const char *ax = "xyz";
    for (int i = 0; i < 3; i++)
        for (int j = i; j < 3; j++) {
            char key[16];
            snprintf(key, sizeof key, "P_%c%c", ax[i], ax[j]);
            kv_num(f, key, 0.5 * (res->P[i][j] + res->P[j][i]));
            snprintf(key, sizeof key, "P_%c%c_err", ax[i], ax[j]);
            kv_num(f, key, res->P_err[i][j]);
        }
    double Lb[3];
    rgs_box_cells(sim, Lb); /* the engine's box, as the pressure's */
    double n = c->p.N / (Lb[0] * Lb[1] * Lb[2]);
    kv_num(f, "P", res->Pmean.mean);
    kv_num(f, "P_err", res->Pmean.err);
    kv_num(f, "Z", res->Pmean.mean / (n * res->T.mean));
    kv_num(f, "collision_rate", res->collision_rate);
    kv_num(f, "collision_rate_err", res->collision_rate_err);
    kv_num(f, "dissipation_rate", res->dissipation_rate);
    kv_num(f, "dissipation_normal", res->dissipation_normal);
    kv_num(f, "dissipation_tangential", res->dissipation_tangential);
    kv_num(f, "sliding_fraction", res->sliding_fraction);
    json_cells(f, &res->cells);
    kv_num(f, "profile_slope", res->profile_slope);
    kv_num(f, "profile_rms", res->profile_rms);
    if (c->nspecies > 0) json_species(f, c, sim, res);
    if (res->nclass > 0) json_classes(f, res);
    rgrw_summary(f, run);
    json_parameters(f, c);
    fprintf(f, "\n}\n");
}

rg_status rgout_analysis(const char *dir, const rgout_analysis_info *in,
                   const rgco_summary *cs, char *err, size_t len)
{
    rgd_file a;
    rg_status st = rgd_open(&a, dir, "analysis.json", err, len);
    if (st != RG_OK) return st;
    FILE *f = a.f;
    fprintf(f, "{\n  \"program\": \"roughgas analyse\"");
    kv_str(f, "version", RG_VERSION);
    kv_str(f, "source", in->source);
    fprintf(f, ",\n  \"N\": %d", in->N);
    /* L for a cube, as summary.json has it; the sides always */
    if (in->box[1] == in->box[0] && in->box[2] == in->box[0])
        kv_num(f, "L", in->box[0]);
    rgout_json_box(f, in->box);
    kv_num(f, "shear", in->shear);
    kv_num(f, "kappa", in->kappa);
    fprintf(f, ",\n  \"cell_grid\": %d", in->cells);
    fprintf(f, ",\n  \"configurations\": %zu", in->configurations);
    kv_num(f, "t_first", in->t_first);
    kv_num(f, "t_last", in->t_last);
    json_cells(f, cs);
    if (in->nspecies > 0) {
        fprintf(f, ",\n  \"species\": {");
        for (int s = 0; s < in->nspecies; s++) {
            const char *ind = "      ";
            fprintf(f, "%s\n    ", s ? "," : "");
            json_string(f, in->species_name[s]);
            fprintf(f, ": {\n      \"index\": %d,\n      \"N\": %d", s,
                    in->species_N[s]);
            sub_num(f, ind, 0, "diameter", in->diameter[s]);
            sub_num(f, ind, 0, "mass", in->mass[s]);
            sub_num(f, ind, 0, "kappa", in->species_kappa[s]);
            if (s < cs->nspecies) json_species_cells(f, ind, &cs->species[s]);
            fprintf(f, "\n    }");
        }
        fprintf(f, "\n  }");
    }
    fprintf(f, "\n}\n");
    return rgd_commit(&a, err, len);
}

rg_status rgout_timeseries(const char *dir, const rg_run *run, char *err,
                     size_t len)
{
    rgd_file a;
    rg_status st = rgd_open(&a, dir, "timeseries.tsv", err, len);
    if (st != RG_OK) return st;
    FILE *f = a.f;
    fprintf(f,
            "# roughgas %s time series; units: d = m = 1, time in 1/shear "
            "(or in the initial units when shear = 0), temperatures in m "
            "(shear d)^2\n"
            "t\tcpp\tmeasuring\tT\ttheta\tLambda\tT_xx\tT_yy\tT_zz\tT_xy\t"
            "energy_per_particle\tmean_spin_z\n",
            RG_VERSION);
    size_t n;
    const rg_sample *s = rgrun_samples(run, &n);
    int N = rgs_N(rgrun_sim(run));
    for (size_t k = 0; k < n; k++) {
        const rg_obs *o = &s[k].o;
        fprintf(f,
                "%.10g\t%.8g\t%d\t%.10g\t%.10g\t%.8g\t%.10g\t%.10g\t%.10g\t"
                "%.10g\t%.10g\t%.8g\n",
                s[k].t, s[k].cpp, s[k].measuring, o->T, o->theta, o->Lambda,
                o->Txx, o->Tyy, o->Tzz, o->Txy, o->energy / N,
                o->mean_spin.z);
    }
    return rgd_commit(&a, err, len);
}

rg_status rgout_profile(const char *dir, const rg_run *run, char *err, size_t len)
{
    rgd_file a;
    rg_status st = rgd_open(&a, dir, "profile.tsv", err, len);
    if (st != RG_OK) return st;
    int nb = rgrun_config(run)->profile_bins;
    double *y = malloc((size_t)nb * sizeof *y), *vx = malloc((size_t)nb * sizeof *vx);
    if (!y || !vx) {
        free(y);
        free(vx);
        rgd_abort(&a);
        snprintf(err, len, "out of memory");
        return RG_ERR_NOMEM;
    }
    rgrun_profile(run, y, vx);
    fprintf(a.f, "# mean flow profile over the measurement\ny\tv_x\n");
    for (int b = 0; b < nb; b++) fprintf(a.f, "%.10g\t%.10g\n", y[b], vx[b]);
    free(y);
    free(vx);
    st = rgd_commit(&a, err, len);
    if (st != RG_OK) return st;
    return rgrw_profile(dir, run, err, len); /* walled gases */
}

/* The run's parameters the comment line of an XYZ file does not already
 * hold (Time, shear, e, beta, kappa, mu, N), as KEY=VALUE from the registry,
 * '-' in a name written '_' (keys as ASE and OVITO read them), for a frame
 * at time t in a box of side L along x: moving bumps' offset
 * (wall-bump-shift) as it is at t, so that a run --from the frame finds
 * them there. */
static void xyz_parameters(const rg_run_config *c, double t, double L,
                           char *buf, size_t len)
{
    static const char *const on_line[] = {"N", "e", "beta", "kappa", "mu",
                                          "shear"};
    size_t at = 0;
    buf[0] = '\0';
    for (size_t k = 0; k < rg_param_count(); k++) {
        const rg_param *p = rg_param_at(k);
        int skip = 0;
        for (size_t j = 0; j < sizeof on_line / sizeof on_line[0]; j++)
            skip |= strcmp(p->name, on_line[j]) == 0;
        if (skip) continue;
        char key[64], v[64];
        snprintf(key, sizeof key, "%s", p->name);
        for (char *q = key; *q; q++)
            if (*q == '-') *q = '_';
        rg_param_format(p, c, v, sizeof v);
        if (strcmp(p->name, "wall-bump-shift") == 0) {
            double x = 0.5 * c->p.wall_speed * t + c->p.wall_bump_shift;
            snprintf(v, sizeof v, "%.17g", x - L * floor(x / L));
        }
        int w = snprintf(buf + at, len - at, "%s%s=%s", at ? " " : "", key, v);
        if (w < 0 || (size_t)w >= len - at) {
            buf[at] = '\0';
            return;
        }
        at += (size_t)w;
    }
}

/* Write the configuration of sim, or of run's true gas when run is given. */
static rg_status xyz_of(const char *dir, const char *name, const rg_sim *sim,
                  const rg_run *run, char *err, size_t len)
{
    int N = rgs_N(sim);
    rg_vec3 *r = malloc((size_t)N * sizeof *r), *v = malloc((size_t)N * sizeof *v),
            *w = malloc((size_t)N * sizeof *w);
    if (!r || !v || !w) {
        free(r);
        free(v);
        free(w);
        snprintf(err, len, "out of memory");
        return RG_ERR_NOMEM;
    }
    double t = rgs_time(sim);
    if (run) rgrun_state(run, r, v, w, &t);
    else rgs_state(sim, r, v, w);
    const rg_params *p = rgs_params(sim);
    rgxw_frame x;
    memset(&x, 0, sizeof x); /* one species unless set below */
    x.N = N, x.r = r, x.v = v, x.w = w, x.time = t;
    rgs_box_cells(sim, x.box);
    x.shear = p->shear, x.shear_offset = rgs_shear_offset(sim);
    x.e = p->e, x.beta = p->beta, x.kappa = p->kappa, x.mu = p->mu;
    x.walled = p->walls != RG_WALLS_NONE;
    int *spec = NULL;
    if (run) rgrun_species_frame(run, &x);
    else if (rgs_mixture(sim)) { /* the engine alone: species s0, s1, ... */
        const rg_mixture *m = rgs_mixture(sim);
        static const char *const nm[RGXW_SPECIES_MAX] = {"s0", "s1", "s2", "s3",
                                                         "s4", "s5", "s6", "s7"};
        spec = malloc((size_t)N * sizeof *spec);
        if (spec) {
            for (int i = 0; i < N; i++) spec[i] = rgs_species(sim, i);
            x.nspecies = m->n;
            x.species = spec;
            for (int k = 0; k < m->n; k++) {
                x.name[k] = nm[k];
                x.diameter[k] = m->sp[k].diameter;
                x.mass[k] = m->sp[k].mass;
            }
        }
    }
    char extra[1024] = "";
    if (run) xyz_parameters(rgrun_config(run), x.time, x.box[0], extra,
                            sizeof extra);
    rg_status st = rgxw_frame_write_extra(dir, name, &x, extra, err, len);
    free(spec);
    free(r);
    free(v);
    free(w);
    return st;
}

rg_status rgout_xyz(const char *dir, const char *name, const rg_sim *sim,
              char *err, size_t len)
{
    return xyz_of(dir, name, sim, NULL, err, len);
}

rg_status rgout_run_xyz(const char *dir, const char *name, const rg_run *run,
                  char *err, size_t len)
{
    return xyz_of(dir, name, rgrun_sim(run), run, err, len);
}

rg_status rgout_snapshot_dir(const char *dir, const rg_run *run, int fresh,
                             char *path, size_t plen, char *err, size_t len)
{
    path[0] = '\0';
    if (rgrun_config(run)->snapshot_every == 0) {
        /* no snapshots: only those of an earlier run, if any, go */
        char old[RGD_PATH + 16];
        snprintf(old, sizeof old, "%s/%s", dir, RGXW_SNAPSHOTS);
        struct stat sb;
        if (!fresh || stat(old, &sb) != 0) return RG_OK;
    }
    return rgxw_snapshot_dir(dir, fresh, path, plen, err, len);
}

rg_status rgout_snapshots(const char *snapdir, const rg_run *run, char *err,
                          size_t len)
{
    size_t due = rgrun_snapshots_due(run);
    size_t every = (size_t)rgrun_config(run)->snapshot_every;
    for (size_t k = 0; k < due; k++) {
        rgxw_frame x;
        size_t num, sample;
        rgrun_snapshot_when(run, k, &sample, NULL);
        if (every == 0 || sample % every != 0) continue; /* a trajectory's */
        rgrun_snapshot(run, k, &x, &num);
        char name[64];
        snprintf(name, sizeof name, "snap-%06zu.xyz", num);
        char extra[1024];
        xyz_parameters(rgrun_config(run), x.time, x.box[0], extra,
                       sizeof extra);
        rg_status st = rgxw_frame_write_extra(snapdir, name, &x, extra, err,
                                              len);
        if (st != RG_OK) return st;
    }
    return RG_OK;
}

rg_status rgout_trajectory_open(const char *path, const rg_run *run, int fresh,
                                const char *author, rgh5 **h, char *err,
                                size_t len)
{
    const rg_run_config *c = rgrun_config(run);
    const rg_sim *sim = rgrun_sim(run);
    rgxw_frame x;
    memset(&x, 0, sizeof x);
    x.N = rgs_N(sim);
    rgs_box_cells(sim, x.box);
    x.walled = c->p.walls != RG_WALLS_NONE;
    rgrun_species_frame(run, &x);
    rgh5_info info;
    memset(&info, 0, sizeof info);
    info.creator_version = RG_VERSION;
    info.author = author;
    for (size_t k = 0; k < rg_param_count() && k < RGH5_PARAMS_MAX; k++) {
        const rg_param *p = rg_param_at(k);
        info.param_name[info.nparam] = p->name;
        info.param_value[info.nparam++] = rg_param_value(p, c);
    }
    info.walled = x.walled;
    info.floor_y = rgs_floor_y(sim);
    info.ceiling_y = rgs_floor_y(sim) + rgs_LY(sim);
    size_t K = (size_t)c->trajectory_every;
    size_t keep = K ? (rgrun_measured(run) + K - 1) / K : 0;
    return rgh5_open(path, &x, &info, fresh, fresh ? 0 : keep, h, err, len);
}

rg_status rgout_trajectory(rgh5 *h, const rg_run *run, char *err, size_t len)
{
    size_t due = rgrun_snapshots_due(run);
    size_t every = (size_t)rgrun_config(run)->trajectory_every;
    for (size_t k = 0; h && every && k < due; k++) {
        size_t sample;
        uint64_t coll;
        rgrun_snapshot_when(run, k, &sample, &coll);
        if (sample % every != 0) continue; /* a snapshot's alone */
        rgxw_frame x;
        rgrun_snapshot(run, k, &x, NULL);
        rg_status st = rgh5_append(h, &x, (int64_t)coll, err, len);
        if (st != RG_OK) return st;
    }
    return RG_OK;
}

/* The absolute form of path, its directory resolved (the file itself may
 * not exist yet); 0, or -1. */
static int absolute_path(const char *path, char *out, size_t len)
{
    char dir[RGD_PATH], real[RGD_PATH];
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    if (!slash) snprintf(dir, sizeof dir, ".");
    else if (slash == path) snprintf(dir, sizeof dir, "/");
    else snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    if (!realpath(dir, real) || base[0] == '\0') return -1;
    int n = snprintf(out, len, "%s/%s", strcmp(real, "/") ? real : "", base);
    return n < 0 || (size_t)n >= len ? -1 : 0;
}

rg_status rgout_trajectory_ref_write(const char *dir, const char *path,
                                     char *err, size_t len)
{
    char abs[RGD_PATH], real[RGD_PATH], ref[RGD_PATH + 1];
    if (absolute_path(path, abs, sizeof abs) != 0 || !realpath(dir, real)) {
        snprintf(err, len, "trajectory %s: its directory cannot be resolved",
                 path);
        return RG_ERR_IO;
    }
    size_t n = strlen(real);
    const char *rec = abs;
    if (strncmp(abs, real, n) == 0 && abs[n] == '/') rec = abs + n + 1;
    snprintf(ref, sizeof ref, "%s\n", rec);
    char file[RGD_PATH + 32];
    snprintf(file, sizeof file, "%s/%s", dir, RGOUT_TRAJECTORY_REF);
    return rgd_write(file, ref, strlen(ref), err, len);
}

rg_status rgout_trajectory_ref_read(const char *dir, char *path, size_t plen,
                                    char *err, size_t len)
{
    char file[RGD_PATH + 32], *text = NULL;
    size_t n;
    snprintf(file, sizeof file, "%s/%s", dir, RGOUT_TRAJECTORY_REF);
    struct stat sb;
    if (stat(file, &sb) != 0) return RG_ERR_MISSING;
    rg_status st = rgd_read(file, RGD_PATH, &text, &n, err, len);
    if (st != RG_OK) return st;
    while (n > 0 && (text[n - 1] == '\n' || text[n - 1] == '\r')) n--;
    int w = n == 0 ? -1
            : text[0] == '/' ? snprintf(path, plen, "%.*s", (int)n, text)
                             : snprintf(path, plen, "%s/%.*s", dir, (int)n, text);
    free(text);
    if (w < 0 || (size_t)w >= plen) {
        snprintf(err, len, "%s: not a trajectory path", file);
        return RG_ERR_FORMAT;
    }
    return RG_OK;
}

/*
 * cmd_run.c - `roughgas run` and `roughgas run --resume DIR`.
 *
 * `run` parses options (cli_opts.c), validates them all before any work
 * starts, runs with progress on stderr, checkpoints every so many minutes,
 * on SIGINT/SIGTERM and at the end, writes the snapshots the run hands
 * back as they fall due, and writes the run directory; `run --resume DIR`
 * continues from DIR's checkpoint. A run directory is locked while a run
 * uses it. Exit status: 0 success, 1 a failure while running or writing, 2
 * bad input, 128 + signal when stopped by SIGINT or SIGTERM after writing a
 * checkpoint.
 */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

#include "checkpoint.h"
#include "cli.h"
#include "cli_opts.h"
#include "durable.h"
#include "init.h"
#include "output.h"
#include "run.h"
#include "version.h"
#include "xyzread.h"

/* ------------------------------------------------------------------ */
/* the run directory                                                   */

static int has_checkpoint(const char *dir)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, RGCK_FILE);
    return access(path, F_OK) == 0;
}

/* A fresh or (with --force) existing directory for a new run; *out set. */
static int prepare_out(const cli_run_opts *o, const char **out, char *buf,
                       size_t len)
{
    char err[600];
    if (!o->out) {
        if (rgd_mkdir_p("roughgas-runs", err, sizeof err) != RG_OK) {
            cli_error("%s", err);
            return -1;
        }
        for (int k = 1; k < 100000; k++) {
            snprintf(buf, len, "roughgas-runs/run-%03d", k);
            if (mkdir(buf, 0777) == 0) {
                *out = buf;
                return 0;
            }
            if (errno != EEXIST) break;
        }
        cli_error("cannot create a run directory under roughgas-runs: %s",
                  strerror(errno));
        return -1;
    }
    *out = o->out;
    struct stat st;
    if (stat(o->out, &st) == 0) {
        if (!S_ISDIR(st.st_mode)) {
            cli_error("output %s exists and is not a directory", o->out);
            return -1;
        }
        if (!o->force) {
            if (has_checkpoint(o->out))
                cli_error("output directory %s exists and holds a run: "
                          "continue it with roughgas run --resume %s, or "
                          "choose another --out, or pass --force to replace "
                          "it",
                          o->out, o->out);
            else
                cli_error("output directory %s exists: choose another --out "
                          "or pass --force to replace its files",
                          o->out);
            return -1;
        }
        if (access(o->out, W_OK) != 0) {
            cli_error("output directory %s is not writable", o->out);
            return -1;
        }
        return 0;
    }
    if (rgd_mkdir_p(o->out, err, sizeof err) != RG_OK) {
        cli_error("%s", err);
        return -1;
    }
    return 0;
}

/* Lock dir for this process (released at exit): the descriptor, or -1
 * after printing why. */
static int lock_dir(const char *dir)
{
    char path[4200];
    long pid;
    snprintf(path, sizeof path, "%s/.lock", dir);
    int fd = cli_lock_file(path, &pid);
    if (fd >= 0) return fd;
    if (pid > 0)
        cli_error("run directory %s is in use by another roughgas process "
                  "(pid %ld)",
                  dir, pid);
    else
        cli_error("cannot lock %s: %s", path, strerror(errno));
    return -1;
}

/* ------------------------------------------------------------------ */
/* progress                                                            */

/* One run session: the run, its directory, the time spent before. */
typedef struct {
    const char *dir;
    rg_run *run;
    rgck_meta before;     /* timing of earlier sessions (zero for a new run) */
    double wall0, cpu0;   /* this session's start */
    double cpp0;          /* collisions per particle at its start */
    uint64_t coll0;       /* binary collisions at its start */
    double ck_cpp;        /* collisions per particle of the last checkpoint
                             written or read; -1: none */
    int quiet;            /* no progress */
    int progress_every;   /* seconds between plain progress lines */
    int flow_said;        /* the flow watch's warning has been printed */
    int carry_said;       /* and its line that a TC run carries on */
    char snapdir[RGD_PATH + 16]; /* where snapshots go; "": none */
    rgh5 *traj;           /* the open trajectory, NULL: none */
} session;

static rgck_meta meta_now(const session *s)
{
    rgck_meta m = s->before;
    m.wall_seconds += cli_wall_seconds() - s->wall0;
    m.cpu_seconds += cli_cpu_seconds() - s->cpu0;
    snprintf(m.version, sizeof m.version, "%s", RG_VERSION);
    return m;
}

static void show_progress(const session *ss, int tty, int final)
{
    const rg_run *run = ss->run;
    size_t n;
    const rg_sample *s = rgrun_samples(run, &n);
    const rg_obs *o = &s[n - 1].o;
    double cpp = rgrun_cpp(run), total = rgrun_cpp_total(run);
    double wall = cli_wall_seconds() - ss->wall0;
    double cpu = cli_cpu_seconds() - ss->cpu0;
    double rate = cpu > 0 ? (double)(rgs_collisions(rgrun_sim(run)) - ss->coll0) / cpu : 0;
    double frac = total > 0 ? cpp / total : 1;
    if (frac > 1) frac = 1;
    double done_here = total > 0 ? (cpp - ss->cpp0) / total : 0;
    char eta[32];
    cli_format_hms(done_here > 0 ? wall * (1 - frac) / done_here : (double)NAN,
               eta, sizeof eta);
    const char *stage = cpp < rgrun_config(run)->warmup ? "warm-up" : "measure";
    /* free cooling: the shares of the energy in the flow of 2x2x2 and
     * 4x4x4 cells, and their ratios to a homogeneous gas's */
    char flow[64] = "";
    double f2, e2, f4, e4;
    if (rgrun_flow(run, 2, &f2, &e2, NULL, NULL) &&
        rgrun_flow(run, 4, &f4, &e4, NULL, NULL))
        snprintf(flow, sizeof flow, " flow %.2g (x%.0f) %.2g (x%.0f)", f2,
                 f2 / e2, f4, f4 / e4);
    if (tty) {
        char bar[21];
        int fill = (int)(frac * 20);
        for (int k = 0; k < 20; k++) bar[k] = k < fill ? '#' : '.';
        bar[20] = '\0';
        fprintf(stderr,
                "\r[%s] %5.1f%% %s cpp %.0f/%.0f T %.4g theta %.4g Lambda "
                "%.3f%s %.3g coll/s left %s   ",
                bar, 100 * frac, stage, cpp, total, o->T, o->theta, o->Lambda,
                flow, rate, eta);
        if (final) fputc('\n', stderr);
    } else {
        fprintf(stderr,
                "progress: %s cpp %.1f/%.0f (%.1f%%) T %.6g theta %.6g Lambda "
                "%.4f%s coll/s %.4g left %s\n",
                stage, cpp, total, 100 * frac, o->T, o->theta, o->Lambda, flow,
                rate, eta);
    }
    fflush(stderr);
}

/* ------------------------------------------------------------------ */
/* signals                                                             */

static volatile sig_atomic_t got_signal;

static void on_signal(int sig) { got_signal = sig; }

/* SIGINT / SIGTERM ask for a checkpoint and a clean stop; a second one
 * kills at once (the previous checkpoint is still whole). */
static void install_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = (int)(SA_RESETHAND | SA_RESTART);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

/* ------------------------------------------------------------------ */
/* --from: a configuration from extended XYZ                           */

/* Each particle's mass and moment of inertia from c's species table (ids
 * in species order); 0, or -1 out of memory. */
static int mix_arrays(const rg_run_config *c, int N, double **m, double **I)
{
    if (*m) return 0;
    *m = malloc((size_t)N * sizeof **m);
    *I = malloc((size_t)N * sizeof **I);
    if (!*m || !*I) return -1;
    int counts[RG_SPECIES_MAX];
    char err[200];
    if (rgs_mixture_counts(&c->mix, N, counts, err, sizeof err) != 0) return -1;
    int i = 0;
    const double *dp = c->mix.diameter_of, *mp = c->mix.mass_of; /* poly */
    for (int a = 0; a < c->nspecies; a++)
        for (int k = 0; k < counts[a]; k++, i++) {
            const rg_species *sp = &c->mix.sp[a];
            double d = dp ? dp[i] : sp->diameter;
            (*m)[i] = mp ? mp[i] : sp->mass;
            (*I)[i] = dp ? 0.25 * sp->kappa * (*m)[i] * d * d
                         : 0.25 * sp->kappa * sp->mass * sp->diameter *
                               sp->diameter;
        }
    return 0;
}

/* A file of several kinds of particle (radii, masses): the species of a
 * mixture, the kind of radius 0.5 first (diameter 1 is the length unit),
 * the others in the order they first appear, named by the species column
 * (made unique with _K where two kinds share one), masses from the mass
 * column or d^3; the particles reordered by species (a run takes its ids in
 * species order). 0, 1 for one kind of unit spheres (no mixture), or -1
 * after printing the problem. */
static int from_species(cli_run_opts *o, rgx_config *x)
{
    int unit = x->nkind == 1 && x->kind_radius[0] == 0.5 &&
               (isnan(x->kind_mass[0]) || x->kind_mass[0] == 1.0);
    if (o->c.nspecies > 0) {
        cli_error("--from %s: the file's radius, mass and species columns "
                  "make the species; --species, --poly and [species] sections "
                  "cannot "
                  "be given with it",
                  o->from);
        return -1;
    }
    if (unit) return 1;
    int first = -1;
    for (int k = 0; k < x->nkind; k++)
        if (x->kind_radius[k] == 0.5 && first < 0) first = k;
    if (x->poly) first = 0; /* the file's lengths as they are */
    if (first < 0) {
        cli_error("--from %s: no particle of radius 0.5: the first species' "
                  "diameter is the length unit (1), so one kind must have "
                  "radius 0.5 (rescale the file)",
                  o->from);
        return -1;
    }
    int order[RGX_KINDS], rank[RGX_KINDS], ns = 0;
    order[ns++] = first;
    for (int k = 0; k < x->nkind; k++)
        if (k != first) order[ns++] = k;
    for (int a = 0; a < ns; a++) rank[order[a]] = a;
    cli_species list[RG_SPECIES_MAX];
    int count[RGX_KINDS] = {0};
    for (int i = 0; i < x->N; i++) count[x->kind[i]]++;
    for (int a = 0; a < ns; a++) {
        int k = order[a];
        cli_species *sp = &list[a];
        memset(sp, 0, sizeof *sp);
        snprintf(sp->name, sizeof sp->name, "%s", x->kind_name[k]);
        for (int b = 0; b < a; b++)
            if (strcmp(list[b].name, sp->name) == 0) {
                char nm[sizeof sp->name];
                snprintf(nm, sizeof nm, "%.24s_%d", x->kind_name[k], a);
                memcpy(sp->name, nm, sizeof nm);
            }
        sp->count = count[k];
        sp->fraction = (double)NAN;
        sp->diameter = 2.0 * x->kind_radius[k];
        sp->mass = x->kind_mass[k]; /* NaN: d^3 */
        sp->kappa = (double)NAN;
        sp->own_sizes = x->poly; /* the mean diameter and mass */
    }
    char err[600];
    if (cli_species_apply(o, list, ns, err, sizeof err) != RG_OK) {
        cli_error("--from %s: %s", o->from, err);
        return -1;
    }
    /* ids in species order, each species in the file's order */
    size_t n = (size_t)x->N;
    rg_vec3 *buf = malloc(n * sizeof *buf);
    int *pos = malloc(n * sizeof *pos);
    if (!buf || !pos) {
        free(buf);
        free(pos);
        cli_error("out of memory for N = %d", x->N);
        return -1;
    }
    int start[RGX_KINDS + 1] = {0};
    for (int a = 0; a < ns; a++) start[a + 1] = start[a] + count[order[a]];
    for (size_t i = 0; i < n; i++) pos[i] = start[rank[x->kind[i]]]++;
    rg_vec3 *arr[3] = {x->r, x->v, x->w};
    for (int q = 0; q < 3; q++) {
        if (!arr[q]) continue;
        for (size_t i = 0; i < n; i++) buf[pos[i]] = arr[q][i];
        memcpy(arr[q], buf, n * sizeof *buf);
    }
    if (x->poly) {
        /* each particle's own diameter and mass (the mass column, or d^3),
         * in species order, in place of x's radii and masses */
        double *dm = (double *)buf; /* n vectors hold 2 n doubles */
        for (size_t i = 0; i < n; i++) {
            double d = 2.0 * x->radius[i];
            dm[pos[i]] = d;
            dm[n + (size_t)pos[i]] = isnan(x->mass[i]) ? d * d * d : x->mass[i];
        }
        memcpy(x->radius, dm, n * sizeof *dm);
        memcpy(x->mass, dm + n, n * sizeof *dm);
        o->c.mix.diameter_of = x->radius;
        o->c.mix.mass_of = x->mass;
    }
    for (size_t i = 0; i < n; i++) x->kind[i] = 0; /* no longer in order */
    free(buf);
    free(pos);
    return 0;
}

/* The velocities and spins of a --from start: those the file lacks drawn
 * as a Maxwellian at T0 from the seed, else T0 measured from the file
 * (unless given); 0, or -1 after printing (*code the exit status). The
 * mixture's masses and inertias land in *ms, *is (the caller frees). */
static int from_motion(cli_run_opts *o, rgx_config *x, double **ms,
                       double **is, int *code)
{
    rg_params *p = &o->c.p;
    size_t n = (size_t)x->N;
    if (!x->v || !x->w) { /* Maxwellian at T0 from the seed for what is absent */
        rg_vec3 *v = malloc(n * sizeof *v), *w = malloc(n * sizeof *w);
        if (!v || !w) {
            free(v);
            free(w);
            cli_error("out of memory for N = %d", x->N);
            *code = 1;
            return -1;
        }
        rg_rng g;
        rgrng_seed(&g, p->seed);
        if (o->c.nspecies == 0) {
            rgi_velocities(x->N, p->T0, p->kappa, p->shear, x->r, &g, v, w);
        } else if (mix_arrays(&o->c, x->N, ms, is) == 0) {
            rgi_velocities_mix(x->N, p->T0, *ms, *is, p->shear, x->r, &g, v, w);
        } else {
            free(v);
            free(w);
            cli_error("out of memory for N = %d", x->N);
            *code = 1;
            return -1;
        }
        if (!x->v) x->v = v;
        else free(v);
        if (!x->w) x->w = w;
        else free(w);
    } else if (!o->given[cli_find_spec("T0") - cli_spec_at(0)]) {
        rg_obs ob;
        if (o->c.nspecies == 0) {
            rgo_measure(x->N, x->r, x->v, x->w, p->shear, p->kappa, &ob);
        } else if (mix_arrays(&o->c, x->N, ms, is) == 0) {
            rgo_measure_mix(x->N, x->r, x->v, x->w, p->shear, *ms, *is, &ob);
        } else {
            cli_error("out of memory for N = %d", x->N);
            *code = 1;
            return -1;
        }
        if (ob.T > 0.0 && ob.T < 1e12) p->T0 = ob.T;
    }
    return 0;
}

/* Fill the configuration from the file and make the run; 0, or -1 after
 * printing the problem (status in *code). */
static int run_from_file(cli_run_opts *o, rg_run **run, int *code)
{
    char err[600];
    char *text = NULL;
    size_t len = 0;
    *code = 2;
    const cli_spec *sp_N = cli_find_spec("N"), *sp_phi = cli_find_spec("phi");
    if (rgd_read(o->from, (size_t)1 << 36, &text, &len, err, sizeof err) !=
        RG_OK) {
        cli_error("--from: %s", err);
        return -1;
    }
    rgx_config x;
    double *ms = NULL, *is = NULL; /* a mixture's masses and inertias */
    int rc = rgx_parse(text, len, &x, err, sizeof err);
    free(text);
    if (rc != 0) {
        cli_error("--from %s: %s", o->from, err);
        return -1;
    }
    rg_params *p = &o->c.p;
    /* the volume of the spheres: sum (pi/6) d^3 over the particles */
    double vol = 0.0;
    for (int i = 0; i < x.N; i++) {
        double d = 2.0 * x.radius[i]; /* each particle's own */
        vol += (M_PI / 6.0) * d * d * d;
    }
    /* physics the file records, where no flag or config key says
     * otherwise (before phi: a walled box holds the gas in L^2 (L - gap)) */
    static const char *const keys[] = {
        "e", "beta", "kappa", "shear", "mu", "walls", "wall-T", "wall-T-top",
        "wall-speed", "gravity", "gravity-axis", "vibrate-A", "vibrate-F",
        "vibrate-kind", "drive-white", "wall-bump-d", "wall-bump-lattice",
        "wall-bump-shift"};
    const double file_val[] = {x.e, x.beta, x.kappa, x.shear, x.mu,
                               x.walls, x.wall_T, x.wall_T_top, x.wall_speed,
                               x.gravity, x.gravity_axis, x.vibrate_A,
                               x.vibrate_F, x.vibrate_kind, x.drive_white,
                               x.wall_bump_d, x.wall_bump_lattice,
                               x.wall_bump_shift};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        const cli_spec *sp = cli_find_spec(keys[k]);
        if (!o->given[sp - cli_spec_at(0)] && !isnan(file_val[k]))
            rg_param_store(rg_param_find(keys[k]), &o->c, file_val[k]);
    }
    /* a Lattice of three sides is the run's box (between walls its y side
     * holds the gap); a cube's is the cube N and phi make */
    if (rgs_box_given(p)) {
        cli_error("--from %s: the file's Lattice gives the box: leave out "
                  "--box", o->from);
        goto bad;
    }
    int cube = fabs(x.box[1] - x.box[0]) <= 1e-12 * x.box[0] &&
               fabs(x.box[2] - x.box[0]) <= 1e-12 * x.box[0];
    if (!cube) {
        p->box[0] = x.box[0];
        p->box[1] = x.box[1] - rgs_wall_gap_params(p);
        p->box[2] = x.box[2];
    }
    double phi =
        vol / (x.box[0] * x.box[2] * (x.box[1] - rgs_wall_gap_params(p)));
    if (o->given[sp_N - cli_spec_at(0)] && p->N != x.N) {
        cli_error("--from %s holds %d particles, --N says %d", o->from, x.N,
                  p->N);
        goto bad;
    }
    if (o->given[sp_phi - cli_spec_at(0)] &&
        !(fabs(p->phi - phi) <= 1e-9 * phi)) {
        cli_error("--from %s has volume fraction %.10g (N %d, L %.10g), --phi "
                  "says %g",
                  o->from, phi, x.N, x.box[0], p->phi);
        goto bad;
    }
    if (!(phi > 0.0 && phi < 0.74)) {
        cli_error("--from %s: volume fraction %.6g (N %d, L %.6g) is out of "
                  "range: need 0 < phi < 0.74",
                  o->from, phi, x.N, x.box[0]);
        goto bad;
    }
    /* the round value the file was made with, when it gives the same box */
    char txt[32];
    snprintf(txt, sizeof txt, "%.12g", o->given[sp_phi - cli_spec_at(0)] ? p->phi : phi);
    double round = strtod(txt, NULL);
    p->N = x.N;
    int fs = from_species(o, &x);
    if (fs < 0) goto bad;
    p->phi = round;
    if (!cube || fabs(rgs_box_side_params(p) - x.box[0]) > 1e-12 * x.box[0])
        p->phi = phi;
    if (rgrun_config_check(&o->c, err, sizeof err) != RG_OK) {
        cli_error("--from %s: %s", o->from, err);
        goto bad;
    }
    double L[3];
    rgs_box_params(p, L);
    if (!(fabs(L[0] - x.box[0]) <= 1e-12 * x.box[0]) ||
        !(fabs(L[1] - x.box[1]) <= 1e-12 * x.box[1]) ||
        !(fabs(L[2] - x.box[2]) <= 1e-12 * x.box[2])) {
        cli_error("--from %s: box %.17g x %.17g x %.17g cannot be reproduced",
                  o->from, x.box[0], x.box[1], x.box[2]);
        goto bad;
    }
    rgx_fold(&x, L);
    if (from_motion(o, &x, &ms, &is, code) != 0) goto bad;
    /* a sheared state goes on from its own shear offset (the file's
     * shear_offset; 0 if it has none); without shear there is none */
    double delta0 = p->shear > 0.0 && !isnan(x.shear_offset) ? x.shear_offset
                                                              : 0.0;
    rg_status st = rgrun_create_state_at(&o->c, delta0, x.r, x.v, x.w, run,
                                         err, sizeof err);
    if (st != RG_OK) {
        cli_error("--from %s: %s%s", o->from, err,
                  p->shear == 0.0 && x.shear_offset != 0 &&
                          !isnan(x.shear_offset)
                      ? " (without shear the run starts at offset 0, not "
                        "the file's)"
                      : "");
        *code = st == RG_ERR_NOMEM ? 1 : 2;
        goto bad;
    }
    free(ms);
    free(is);
    o->c.mix.diameter_of = o->c.mix.mass_of = NULL; /* x's; the run has its own */
    rgx_free(&x);
    return 0;
bad:
    free(ms);
    free(is);
    o->c.mix.diameter_of = o->c.mix.mass_of = NULL;
    rgx_free(&x);
    return -1;
}

/* ------------------------------------------------------------------ */
/* the end of a run                                                    */

/* Outputs and the report; 0, or 1 when a file could not be written. */
static int write_results(const session *ss, const rgck_meta *m)
{
    const rg_run *run = ss->run;
    const char *dir = ss->dir;
    char err[600];
    rg_result res;
    if (rgrun_result(run, &res) != RG_OK) {
        cli_error("out of memory for the averages of %s", dir);
        return 1;
    }
    rg_timing tm = {m->wall_seconds, m->cpu_seconds};
    int bad = rgout_timeseries(dir, run, err, sizeof err) != 0 ||
              rgout_profile(dir, run, err, sizeof err) != 0 ||
              rgout_run_xyz(dir, "final.xyz", run, err, sizeof err) != 0 ||
              rgco_write(rgrun_cells(run), dir, err, sizeof err) != 0 ||
              rgout_summary(dir, run, &res, &tm, err, sizeof err) != 0;
    if (bad) {
        /* one line, the cause first: a sweep quotes a point's last line */
        cli_error("%s; the results are safe in the final checkpoint: write "
                  "them again with roughgas run --resume %s",
                  err, dir);
        return 1;
    }
    const rg_sim *sim = rgrun_sim(run);
    const rg_params *p = &rgrun_config(run)->p;
    printf("roughgas %s  N %d  phi %g  e %g  beta %g  kappa %g  shear %g  "
           "seed %" PRIu64 "\n",
           RG_VERSION, p->N, p->phi, p->e, p->beta, p->kappa, p->shear,
           p->seed);
    printf("  state          %s%s\n", res.state,
           res.steady ? " (steady)" : " (NOT steady)");
    printf("  why            %s\n", res.reason);
    printf("  T              %.6g +- %.2g\n", res.T.mean, res.T.err);
    printf("  theta          %.6g +- %.2g\n", res.theta.mean, res.theta.err);
    if (p->mu < HUGE_VAL) { /* no closed form with friction */
        printf("  theta/T        %.5g +- %.2g\n", res.theta_over_T.mean,
               res.theta_over_T.err);
        printf("  friction       mu %g (beta0 %g): %.4g of the collisions "
               "slid\n",
               p->mu, p->beta, res.sliding_fraction);
    } else if (rgrun_config(run)->nspecies > 0) /* no closed form either */
        printf("  theta/T        %.5g +- %.2g\n", res.theta_over_T.mean,
               res.theta_over_T.err);
    else if (isnan(rgout_theta_over_T_theory(p)))
        printf("  theta/T        %.5g +- %.2g\n", res.theta_over_T.mean,
               res.theta_over_T.err);
    else
        printf("  theta/T        %.5g +- %.2g   (theory %.5g)\n",
               res.theta_over_T.mean, res.theta_over_T.err,
               rgout_theta_over_T_theory(p));
    printf("  Lambda         %.5g +- %.2g   (global C and Omega; 1/3 "
           "uncorrelated)\n",
           res.Lambda.mean, res.Lambda.err);
    printf("  Lambda (cells) %.5g +- %.2g   (the paper's cell-wise C and "
           "Omega)\n",
           res.cells.Lambda.mean, res.cells.Lambda.err);
    printf("  tail exponents alpha_C %.4g +- %.2g, alpha_Omega %.4g +- %.2g "
           "(2: Gaussian)\n",
           res.cells.alpha_C, res.cells.alpha_C_err, res.cells.alpha_Omega,
           res.cells.alpha_Omega_err);
    printf("  T_xx T_yy T_zz %.5g %.5g %.5g   T_xy %.5g\n", res.Txx.mean,
           res.Tyy.mean, res.Tzz.mean, res.Txy.mean);
    printf("  P_xx P_yy P_zz %.5g %.5g %.5g   P_xy %.5g\n", res.P[0][0],
           res.P[1][1], res.P[2][2], 0.5 * (res.P[0][1] + res.P[1][0]));
    const rg_run_config *rc = rgrun_config(run);
    for (int a = 0; a < res.nspecies; a++) { /* a mixture's species */
        const rg_species_result *q = &res.species[a];
        printf("  species %-6s d %g m %g: T %.5g +- %.2g (T/T_%s %.4g +- %.2g)"
               "  theta %.5g +- %.2g  Lambda %.4g  P %.5g\n",
               rc->species_name[a], rc->mix.sp[a].diameter,
               rc->mix.sp[a].mass, q->T.mean, q->T.err, rc->species_name[0],
               q->T_ratio.mean, q->T_ratio.err, q->theta.mean, q->theta.err,
               q->Lambda.mean, q->Pmean);
    }
    if (res.nspecies > 0) {
        printf("  collisions of each pair (measured):");
        for (int a = 0; a < res.nspecies; a++)
            for (int b = a; b < res.nspecies; b++)
                printf(" %s-%s %" PRIu64, rc->species_name[a],
                       rc->species_name[b], res.pair_collisions[a][b]);
        printf("\n");
    }
    for (int k = 0; k < res.nclass; k++) { /* polydisperse: size quartiles */
        const rg_class_result *q = &res.size_class[k];
        printf("  size class q%d  d %.4g .. %.4g: T %.5g +- %.2g  theta %.5g "
               "+- %.2g\n",
               k + 1, q->d_min, q->d_max, q->T.mean, q->T.err, q->theta.mean,
               q->theta.err);
    }
    printf("  collision rate %.5g per particle per unit time\n",
           res.collision_rate);
    printf("  collisions     %" PRIu64 " (%" PRIu64 " events), %.3g s CPU, "
           "%.4g collisions per CPU second\n",
           rgs_collisions(sim), rgs_events(sim), tm.cpu_seconds,
           tm.cpu_seconds > 0 ? (double)rgs_collisions(sim) / tm.cpu_seconds
                              : (double)NAN);
    printf("  output         %s/{summary.json,timeseries.tsv,profile.tsv,"
           "final.xyz} and the cell-wise data files\n",
           dir);
    if (rgrun_ended_early(run))
        fprintf(stderr,
                "roughgas: warning: the run ended at %.6g of %g collisions "
                "per particle: no event is left (the gas is at rest)\n",
                rgrun_cpp(run), rgrun_cpp_total(run));
    if (!res.steady && p->shear > 0)
        fprintf(stderr, "roughgas: warning: no steady state: %s\n", res.reason);
    return 0;
}

/* ------------------------------------------------------------------ */
/* the trajectory                                                      */

/* The trajectory's path of a new run: --trajectory, else in its directory. */
static void trajectory_path(const cli_run_opts *o, const char *dir, char *buf,
                            size_t len)
{
    if (o->trajectory)
        snprintf(buf, len, "%s", o->trajectory);
    else
        snprintf(buf, len, "%s/%s", dir, RGOUT_TRAJECTORY_DEFAULT);
}

/* Bad input of a new run's trajectory options: 0, or -1 after printing. */
static int trajectory_check(const cli_run_opts *o)
{
    if (o->trajectory && o->c.trajectory_every == 0) {
        cli_error("--trajectory %s needs --trajectory-every K (measured "
                  "samples between frames)",
                  o->trajectory);
        return -1;
    }
    struct stat sb;
    if (o->trajectory && !o->force && stat(o->trajectory, &sb) == 0) {
        cli_error("trajectory %s exists: choose another --trajectory or pass "
                  "--force to replace it",
                  o->trajectory);
        return -1;
    }
    return 0;
}

/* A new run's trajectory: the old file and record go, the record of this
 * one is written, the file created with the frames due at the start.
 * 0, or -1 after printing. */
static int trajectory_start(session *ss, const cli_run_opts *o,
                            const char *dir)
{
    char err[600], path[RGD_PATH + 32], ref[RGD_PATH + 32];
    snprintf(ref, sizeof ref, "%s/%s", dir, RGOUT_TRAJECTORY_REF);
    if (unlink(ref) != 0 && errno != ENOENT) {
        cli_error("cannot remove the old trajectory record %s: %s", ref,
                  strerror(errno));
        return -1;
    }
    if (rgrun_config(ss->run)->trajectory_every == 0) return 0;
    trajectory_path(o, dir, path, sizeof path);
    if (unlink(path) != 0 && errno != ENOENT) { /* --force, checked before */
        cli_error("cannot remove the old trajectory %s: %s", path,
                  strerror(errno));
        return -1;
    }
    if (rgout_trajectory_ref_write(dir, path, err, sizeof err) != RG_OK ||
        rgout_trajectory_open(path, ss->run, 1, getenv("USER"), &ss->traj, err,
                              sizeof err) != RG_OK ||
        rgout_trajectory(ss->traj, ss->run, err, sizeof err) != RG_OK) {
        cli_error("%s", err);
        return -1;
    }
    return 0;
}

/* A resumed run's trajectory, named by its record and trimmed to the
 * checkpoint's frames. 0, or -1 after printing. */
static int trajectory_resume(session *ss, const char *dir)
{
    char err[600], path[RGD_PATH];
    if (rgrun_config(ss->run)->trajectory_every == 0) return 0;
    rg_status st = rgout_trajectory_ref_read(dir, path, sizeof path, err,
                                             sizeof err);
    if (st == RG_ERR_MISSING) {
        cli_error("--resume %s: the run writes a trajectory, but %s/%s, which "
                  "names its file, is missing",
                  dir, dir, RGOUT_TRAJECTORY_REF);
        return -1;
    }
    if (st != RG_OK ||
        rgout_trajectory_open(path, ss->run, 0, NULL, &ss->traj, err,
                              sizeof err) != RG_OK) {
        cli_error("--resume %s: %s", dir, err);
        return -1;
    }
    return 0;
}

/* Close the trajectory (its frames are on disk already). 0, or -1 after
 * printing. */
static int trajectory_close(session *ss)
{
    char err[600];
    rg_status st = rgh5_close(ss->traj, err, sizeof err);
    ss->traj = NULL;
    if (st == RG_OK) return 0;
    cli_error("%s", err);
    return -1;
}

/* The end of a fault's one line: where the last good checkpoint is and how
 * to go on from it. */
static const char *checkpoint_note(const session *ss, char *buf, size_t len)
{
    if (ss->ck_cpp >= 0)
        snprintf(buf, len,
                 "; the last good checkpoint, at %.6g collisions per "
                 "particle, is kept in %s/%s: roughgas run --resume %s "
                 "continues from it",
                 ss->ck_cpp, ss->dir, RGCK_FILE, ss->dir);
    else
        snprintf(buf, len, "; no checkpoint was written");
    return buf;
}

/* The event loop, checkpoints, signals, the end. Returns the exit status. */
static int drive(session *ss, double every_min)
{
    rg_run *run = ss->run;
    char err[600], note[2 * RGD_PATH + 160];
    int tty = isatty(STDERR_FILENO);
    double last = cli_wall_seconds(), last_ck = last;
    double every = tty ? 0.25 : (double)ss->progress_every;
    rg_status st;
    /* test hook: a NaN at a chosen event, to exercise the fault path */
    const char *poison = getenv("ROUGHGAS_DEBUG_NAN_EVENT");
    long long pk;
    if (poison && cli_parse_long(poison, &pk) == 0 && pk > 0)
        rgrun_debug_nan_at(run, (uint64_t)pk);
    for (;;) {
        st = rgrun_advance(run, 1u << 16);
        int snap_bad = ss->snapdir[0] && rgout_snapshots(ss->snapdir, run, err,
                                                         sizeof err) != RG_OK;
        if (snap_bad ||
            rgout_trajectory(ss->traj, run, err, sizeof err) != RG_OK) {
            if (tty && !ss->quiet) fputc('\n', stderr);
            cli_error("the run failed: event %" PRIu64 ": %s%s%s",
                      rgs_events(rgrun_sim(run)), snap_bad ? "snapshot: " : "",
                      err, checkpoint_note(ss, note, sizeof note));
            return 1;
        }
        if (!ss->flow_said && rgrun_flow_warning(run)[0]) {
            if (tty && !ss->quiet) fputc('\n', stderr);
            fprintf(stderr, "roughgas: warning: %s\n", rgrun_flow_warning(run));
            ss->flow_said = 1;
        }
        if (!ss->carry_said && rgrun_flow_carry_note(run)[0]) {
            if (tty && !ss->quiet) fputc('\n', stderr);
            fprintf(stderr, "roughgas: warning: %s\n",
                    rgrun_flow_carry_note(run));
            ss->carry_said = 1;
        }
        if (st != RG_OK) break;
        double now = cli_wall_seconds();
        if (got_signal) {
            int sig = got_signal;
            const char *name = sig == SIGINT ? "SIGINT" : "SIGTERM";
            rgck_meta m = meta_now(ss);
            if (tty && !ss->quiet) fputc('\n', stderr);
            if (rgck_write(ss->dir, run, &m, err, sizeof err) != RG_OK) {
                cli_error("stopped by %s; %s%s", name, err,
                          checkpoint_note(ss, note, sizeof note));
                return 1;
            }
            cli_error("stopped by %s at %.6g of %g collisions per particle; "
                      "checkpoint written: resume with roughgas run --resume "
                      "%s",
                      name, rgrun_cpp(run), rgrun_cpp_total(run), ss->dir);
            return 128 + sig;
        }
        if (every_min > 0 && now - last_ck >= 60.0 * every_min) {
            rgck_meta m = meta_now(ss);
            if (rgck_write(ss->dir, run, &m, err, sizeof err) != RG_OK) {
                if (tty && !ss->quiet) fputc('\n', stderr);
                cli_error("%s%s", err, checkpoint_note(ss, note, sizeof note));
                return 1;
            }
            ss->ck_cpp = rgrun_cpp(run);
            last_ck = cli_wall_seconds();
        }
        if (!ss->quiet && now - last >= every) {
            show_progress(ss, tty, 0);
            last = now;
        }
    }
    if (st != RG_END && rgrun_flow_stopped(run)) {
        /* what was measured up to the stop: the results, no checkpoint
         * (a failed run is never saved) */
        if (tty && !ss->quiet) fputc('\n', stderr);
        rgck_meta m = meta_now(ss);
        int out_bad = write_results(ss, &m);
        cli_error("the run stopped: %s%s%s", rgrun_error(run),
                  out_bad ? "" : "; the results up to here are written",
                  checkpoint_note(ss, note, sizeof note));
        return 1;
    }
    if (st != RG_END) {
        if (tty && !ss->quiet) fputc('\n', stderr);
        cli_error("the run failed: %s%s%s", rgrun_error(run),
                  rgrun_collapsed(run)
                      ? "; remedies: the TC model (a new run with --tc, e.g. "
                        "--tc 1e-4: a collision within tc of a partner's "
                        "previous one is elastic), a larger e, or a lower "
                        "phi; --collapse-factor 0 turns the detector off"
                      : "",
                  checkpoint_note(ss, note, sizeof note));
        return 1;
    }
    if (!ss->quiet) show_progress(ss, tty, 1);
    /* the final checkpoint first: it can always write the results again */
    rgck_meta m = meta_now(ss);
    int ck_bad = rgck_write(ss->dir, run, &m, err, sizeof err) != RG_OK;
    if (ck_bad) cli_error("%s", err);
    int out_bad = write_results(ss, &m);
    return ck_bad || out_bad ? 1 : 0;
}

/* ------------------------------------------------------------------ */
/* roughgas run --resume DIR                                           */

static int cmd_resume(cli_run_opts *o)
{
    char err[600];
    for (size_t k = 0; k < cli_nspecs(); k++) {
        const cli_spec *sp = cli_spec_at(k);
        if (o->given[k] && sp->cls == CLI_NEWRUN) {
            cli_error("--resume %s continues that run in its own directory "
                      "with its own start: --%s cannot be given",
                      o->resume, sp->name);
            return 2;
        }
    }
    struct stat sb;
    if (stat(o->resume, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        cli_error("--resume %s: no such run directory", o->resume);
        return 2;
    }
    int lock = lock_dir(o->resume);
    if (lock < 0) return 2;
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", o->resume, RGCK_FILE);
    session ss;
    memset(&ss, 0, sizeof ss);
    rg_status cs = rgck_read(path, &ss.run, &ss.before, err, sizeof err);
    if (cs == RG_ERR_MISSING) {
        cli_error("--resume %s: no checkpoint (%s) to resume from", o->resume,
                  path);
        return 2;
    }
    if (cs != RG_OK) {
        cli_error("--resume: %s", err);
        return cs == RG_ERR_FORMAT ? 2 : 1;
    }
    /* physics options given again must agree with the checkpoint's */
    cli_run_opts *ck = malloc(sizeof *ck);
    if (!ck) {
        cli_error("out of memory");
        rgrun_destroy(ss.run);
        return 1;
    }
    cli_run_defaults(ck);
    ck->c = *rgrun_config(ss.run);
    for (size_t k = 0; k < cli_nspecs(); k++) {
        const cli_spec *sp = cli_spec_at(k);
        if (!o->given[k] || sp->cls != CLI_PHYSICS) continue;
        if (!cli_same_value(sp, o, ck)) {
            char a[64], b[64];
            cli_format_value(sp, o, a, sizeof a);
            cli_format_value(sp, ck, b, sizeof b);
            cli_error("%s = %s differs from the checkpoint's %s: a resumed "
                      "run keeps its parameters",
                      sp->name, a, b);
            free(ck);
            rgrun_destroy(ss.run);
            return 2;
        }
    }
    free(ck);
    if (o->given[cli_find_spec("collapse-factor") - cli_spec_at(0)]) {
        rg_run_config c = *rgrun_config(ss.run);
        c.collapse_factor = o->c.collapse_factor;
        if (rgrun_config_check(&c, err, sizeof err) != RG_OK) {
            cli_error("%s", err);
            rgrun_destroy(ss.run);
            return 2;
        }
        rgrun_set_collapse_factor(ss.run, o->c.collapse_factor);
    }
    if (o->given[cli_find_spec("flow-stop") - cli_spec_at(0)]) {
        rg_run_config c = *rgrun_config(ss.run);
        c.flow_stop = o->c.flow_stop;
        if (rgrun_config_check(&c, err, sizeof err) != RG_OK) {
            cli_error("%s", err);
            rgrun_destroy(ss.run);
            return 2;
        }
        rgrun_set_flow_stop(ss.run, o->c.flow_stop);
    }
    if (rgout_snapshot_dir(o->resume, ss.run, 0, ss.snapdir,
                           sizeof ss.snapdir, err, sizeof err) != RG_OK) {
        cli_error("%s", err);
        rgrun_destroy(ss.run);
        return 1;
    }
    if (trajectory_resume(&ss, o->resume) != 0) {
        rgrun_destroy(ss.run);
        return 1;
    }
    ss.dir = o->resume;
    ss.wall0 = cli_wall_seconds();
    ss.cpu0 = cli_cpu_seconds();
    ss.cpp0 = rgrun_cpp(ss.run);
    ss.coll0 = rgs_collisions(rgrun_sim(ss.run));
    ss.ck_cpp = ss.cpp0;
    ss.quiet = o->quiet;
    ss.progress_every = o->progress_every;
    ss.before.sessions++;
    int rc;
    if (rgrun_done(ss.run)) {
        /* nothing left to run: the results again, from the checkpoint */
        if (!o->quiet)
            fprintf(stderr,
                    "roughgas: the run in %s is complete; writing its results "
                    "again from the checkpoint\n",
                    ss.dir);
        ss.before.sessions--;
        rc = write_results(&ss, &ss.before);
    } else {
        if (!o->quiet)
            fprintf(stderr,
                    "roughgas %s: resuming %s at %.6g of %g collisions per "
                    "particle (session %" PRIu64 ")\n",
                    RG_VERSION, ss.dir, ss.cpp0, rgrun_cpp_total(ss.run),
                    ss.before.sessions);
        install_signals();
        rc = drive(&ss, o->checkpoint_every);
    }
    if (trajectory_close(&ss) != 0) rc = rc ? rc : 1;
    rgrun_destroy(ss.run);
    close(lock);
    return rc;
}

/* ------------------------------------------------------------------ */
/* roughgas run                                                        */

/* The text of roughgas run --help: the command, then one line per option
 * of the table (cli_opts.h). */
void cli_run_help(FILE *f)
{
    fprintf(f,
            "usage: roughgas run [CONFIG.ini] [--option value ...]\n"
            "       roughgas run --resume DIR\n\n"
            "Simulates N rough inelastic hard spheres (d = m = 1) in uniform "
            "shear flow\n(Lees-Edwards boundaries; flow x, gradient y, "
            "vorticity z) or, with --shear 0,\nfree cooling in a periodic "
            "box. Collisions per particle count each collision\nfor both "
            "partners (2 x binary collisions / N). Options given as flags "
            "override\nthose of CONFIG.ini (keys as the flag names, in no "
            "section or in [run]).\n\n"
            "Mixtures: CONFIG.ini sections [species NAME] (keys fraction or "
            "count, diameter,\nmass, kappa; in the order given; the first "
            "species' diameter is 1, the length\nunit; mass defaults to "
            "diameter^3, kappa to --kappa) and [pair A B] (keys e,\nbeta, mu; "
            "else the flags'); or --species for one-off runs. --phi is then "
            "the\ntotal volume fraction; summary.json has species and pairs "
            "objects\n(docs/mixtures.md). One parameter over that table: "
            "--species.NAME.KEY V (KEY\nfraction, count, diameter, mass, "
            "kappa) and --pair.A-B.KEY V (e, beta, mu),\ne.g. "
            "--species.big.mass 4 (a sweep takes a list of them).\n"
            "Polydisperse species: keys "
            "distribution (uniform, lognormal),\nwidth (std/mean), min, max, "
            "mass_law (volume, equal); or --poly for one species.\n\n"
            "options:\n");
    for (size_t k = 0; k < cli_nspecs(); k++) {
        char help[600];
        cli_spec_help(cli_spec_at(k), help, sizeof help);
        /* one line each (scripts read an option's line whole) */
        fprintf(f, "  --%-17s %s\n", cli_spec_at(k)->name, help);
    }
    fprintf(f,
            "  --help              this text\n\n"
            "Writes into the run directory: summary.json (parameters, counts, "
            "times,\naverages with errors), timeseries.tsv, profile.tsv and "
            "final.xyz (extended\nXYZ), and a checkpoint (.checkpoint) every "
            "--checkpoint-every minutes, on\nSIGINT or SIGTERM and at the end; "
            "with --snapshot-every K, every K-th measured\nsample's "
            "configuration as snapshots/snap-NNNNNN.xyz (roughgas analyse DIR "
            "reads\nthem); with --trajectory-every K, every K-th measured "
            "sample as a frame of\nthe H5MD trajectory DIR/trajectory.h5 (or "
            "--trajectory FILE.h5).\n"
            "Progress goes to stderr. Exit status: 0 done, 1 a failure while "
            "running or\nwriting, 2 bad input, 130 / 143 stopped by SIGINT / "
            "SIGTERM after writing a\ncheckpoint (roughgas run --resume "
            "DIR).\n");
}

int cmd_run(int argc, char **argv)
{
    static cli_run_opts o;
    static char err[8800];
    if (cli_opts_parse(argc, argv, &o, err, sizeof err) != RG_OK) {
        cli_error("%s", err);
        return 2;
    }
    if (o.help) {
        cli_run_help(stdout);
        return 0;
    }
    int rc;
    if (o.resume) return cmd_resume(&o);
    if (trajectory_check(&o) != 0) return 2;
    rg_run *run = NULL;
    double wall0 = cli_wall_seconds(), cpu0 = cli_cpu_seconds();
    if (o.from && o.c.theta0 > 0.0) {
        cli_error("--theta0 does not go with --from (the file's spins are "
                  "the start)");
        return 2;
    }
    if (o.from) {
        int code;
        if (run_from_file(&o, &run, &code) != 0) return code;
    } else {
        if (rgrun_config_check(&o.c, err, sizeof err) != RG_OK) {
            cli_error("%s", err);
            return 2;
        }
        rg_status st = rgrun_create(&o.c, &run, err, sizeof err);
        if (st != RG_OK) {
            cli_error("%s", err);
            return st == RG_ERR_NOMEM ? 1 : 2;
        }
    }
    static char out_buf[4096];
    const char *dir = NULL;
    if (prepare_out(&o, &dir, out_buf, sizeof out_buf) != 0) {
        rgrun_destroy(run);
        return 2;
    }
    int lock = lock_dir(dir);
    if (lock < 0) {
        rgrun_destroy(run);
        return 2;
    }
    session ss;
    memset(&ss, 0, sizeof ss);
    ss.dir = dir;
    ss.run = run;
    ss.wall0 = wall0;
    ss.cpu0 = cpu0;
    ss.ck_cpp = -1;
    ss.quiet = o.quiet;
    ss.progress_every = o.progress_every;
    ss.before.sessions = 1;
    /* a checkpoint of the old run there would resume the wrong run */
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, RGCK_FILE);
    if (unlink(path) != 0 && errno != ENOENT) {
        cli_error("cannot remove the old checkpoint %s: %s", path,
                  strerror(errno));
        rgrun_destroy(run);
        return 1;
    }
    /* the snapshot directory, and a snapshot that fell due at the start */
    if (rgout_snapshot_dir(dir, run, 1, ss.snapdir, sizeof ss.snapdir, err,
                           sizeof err) != RG_OK ||
        (ss.snapdir[0] &&
         rgout_snapshots(ss.snapdir, run, err, sizeof err) != RG_OK)) {
        cli_error("%s", err);
        rgrun_destroy(run);
        return 1;
    }
    if (trajectory_start(&ss, &o, dir) != 0) {
        trajectory_close(&ss);
        rgrun_destroy(run);
        return 1;
    }
    const rg_params *p = &rgrun_config(run)->p;
    if (!o.quiet)
        fprintf(stderr,
                "roughgas %s: N %d phi %g e %g beta %g kappa %g shear %g seed "
                "%" PRIu64 "%s%s | L %.4g, %d^3 cells | warm-up %g + %g "
                "collisions per particle -> %s\n",
                RG_VERSION, p->N, p->phi, p->e, p->beta, p->kappa, p->shear,
                p->seed, o.from ? " from " : "", o.from ? o.from : "",
                rgs_L(rgrun_sim(run)), rgs_cells_per_side(rgrun_sim(run)),
                o.c.warmup, o.c.collisions, dir);
    install_signals();
    if (o.checkpoint_every > 0) { /* a first one: the directory is writable */
        rgck_meta m = meta_now(&ss);
        if (rgck_write(dir, run, &m, err, sizeof err) != RG_OK) {
            cli_error("%s", err);
            trajectory_close(&ss);
            rgrun_destroy(run);
            return 1;
        }
        ss.ck_cpp = rgrun_cpp(run);
    }
    rc = drive(&ss, o.checkpoint_every);
    if (trajectory_close(&ss) != 0) rc = rc ? rc : 1;
    rgrun_destroy(run);
    close(lock);
    return rc;
}

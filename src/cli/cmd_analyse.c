/*
 * cmd_analyse.c - `roughgas analyse DIR`: the cell-wise analysis of a run
 * (cellobs.h) applied to saved configurations.
 *
 * The configurations are the .xyz files of DIR/snapshots in the order of
 * their numbers (roughgas run --snapshot-every), else the frames of the
 * run's H5MD trajectory (--trajectory-every, h5md.h), else DIR/final.xyz,
 * or the XYZ files and every frame of the .h5 trajectories named. Each is parsed (xyzread.h), checked against the first (N, L,
 * shear, kappa) and given to one observer, created with the settings a run
 * of N particles uses (rgrun_cells_config) and announced the number of
 * files: a run's every measured sample, analysed here, gives its own
 * cell-wise results. The observer's data files and analysis.json go into
 * ADIR (default DIR/analysis) through a staging directory renamed into
 * place, so that ADIR is either complete or absent.
 *
 * Exit status: 0 done, 1 a failure while writing, 2 bad input (one line
 * naming the file and the problem; nothing is written).
 */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cellobs.h"
#include "flowshare.h"
#include "tmode.h"
#include "checkpoint.h"
#include "durable.h"
#include "json.h"
#include "cli.h"
#include "output.h"
#include "run.h"
#include "xyzread.h"
#include "h5md.h"

#define MAX_XYZ ((size_t)1 << 36) /* bytes of one configuration file */

static void analyse_help(FILE *f)
{
    fprintf(f,
            "usage: roughgas analyse DIR [--out ADIR] [--cells n] [--shear S] "
            "[--kappa K]\n"
            "                        [--force] [--modes] [FILE.xyz|FILE.h5 "
            "...]\n\n"
            "The cell-wise analysis of roughgas run (Lambda, cell-wise T and "
            "theta, VDFs\nwith tail fits, G_CC and g(r)) applied to saved "
            "configurations: DIR/snapshots/*.xyz\nin order (roughgas run "
            "--snapshot-every K), else the run's H5MD trajectory\n(roughgas "
            "run --trajectory-every K), else DIR/final.xyz, or the extended "
            "XYZ\nfiles and every frame of the trajectories (.h5) given.\n"
            "They must agree in N, box, shear and kappa, and hold velocities "
            "and spins.\nAnalysing every measured sample of a run "
            "(--snapshot-every 1) gives the run's\nown cell-wise results.\n\n"
            "options:\n"
            "  --out ADIR    output directory (default DIR/analysis); "
            "refused if it exists\n"
            "  --force       replace an existing ADIR\n"
            "  --modes       instead: one row per configuration on stdout, "
            "the box's\n"
            "                longest-wavelength modes (tmode.h): T, theta, "
            "theta/T, the mean\n"
            "                of the six transverse and the three "
            "longitudinal mode energies\n"
            "                over T (1 in a homogeneous gas), each "
            "transverse one, the\n"
            "                density modes N |rho_k|^2 and the flow shares "
            "of 2^3 and 4^3\n"
            "                cells (docs/hcs.md); nothing is written to "
            "ADIR\n"
            "  --cells n     cells per side, 1..100 (default as roughgas run: "
            "round((N/8)^(1/3)))\n"
            "  --shear S     shear rate, >= 0, for files whose comment line "
            "has none\n"
            "  --kappa K     4 I / (m d^2), 0 < K <= 2/3, for files whose "
            "comment line has none\n"
            "  --help        this text\n\n"
            "Writes into ADIR: analysis.json (the number of configurations and "
            "the cell-wise\nkeys of summary.json: Lambda_cell, T_cell, "
            "theta_cell, alpha_C, ... with errors),\ncell_series.tsv, "
            "hist_*.tsv, vdf_C.tsv, vdf_Omega.tsv, tailfit.tsv, corr.tsv.\n"
            "Mixtures (species, radius and mass columns): the cell means are "
            "the cells'\ncentre-of-mass velocities, T_cell weighs m C.C and "
            "theta_cell I Omega.Omega, and\nanalysis.json has a species "
            "object with each species' cell-wise values (masses\nand kappas "
            "from DIR/summary.json when it names the species).\n"
            "Exit status: 0 done, 1 a failure while writing, 2 bad input.\n");
}

/* ------------------------------------------------------------------ */
/* the files                                                           */

typedef struct {
    char **path; /* [n] */
    size_t n, cap;
} path_list;

static int list_push(path_list *l, const char *dir, const char *name)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 64;
        char **p = realloc(l->path, cap * sizeof *p);
        if (!p) return -1;
        l->path = p;
        l->cap = cap;
    }
    size_t len = (dir ? strlen(dir) + 1 : 0) + strlen(name) + 1;
    char *s = malloc(len);
    if (!s) return -1;
    if (dir)
        snprintf(s, len, "%s/%s", dir, name);
    else
        snprintf(s, len, "%s", name);
    l->path[l->n++] = s;
    return 0;
}

static void list_free(path_list *l)
{
    for (size_t k = 0; k < l->n; k++) free(l->path[k]);
    free(l->path);
    memset(l, 0, sizeof *l);
}

/* snap-000009.xyz before snap-000010.xyz before snap-1000000.xyz */
static int by_number(const void *a, const void *b)
{
    const char *s = *(const char *const *)a, *t = *(const char *const *)b;
    size_t m = strlen(s), n = strlen(t);
    if (m != n) return m < n ? -1 : 1;
    return strcmp(s, t);
}

static int is_xyz_name(const char *name)
{
    size_t k = strlen(name);
    return name[0] != '.' && k > 4 && strcmp(name + k - 4, ".xyz") == 0;
}

/* The .xyz files of DIR/snapshots in order, else DIR/final.xyz: 0, 1 when there is
 * nothing to analyse, -1 out of memory or an unreadable directory (both
 * after printing). */
static int find_configurations(const char *dir, path_list *l)
{
    char snap[4200];
    snprintf(snap, sizeof snap, "%s/%s", dir, RGXW_SNAPSHOTS);
    DIR *d = opendir(snap);
    if (d) {
        struct dirent *e;
        path_list names = {NULL, 0, 0};
        while ((e = readdir(d)) != NULL)
            if (is_xyz_name(e->d_name) && list_push(&names, NULL, e->d_name)) {
                closedir(d);
                list_free(&names);
                cli_error("out of memory");
                return -1;
            }
        closedir(d);
        if (names.n > 1)
            qsort(names.path, names.n, sizeof *names.path, by_number);
        for (size_t k = 0; k < names.n; k++)
            if (list_push(l, snap, names.path[k]) != 0) {
                list_free(&names);
                cli_error("out of memory");
                return -1;
            }
        list_free(&names);
        if (l->n > 0) return 0;
    } else if (errno != ENOENT) {
        cli_error("cannot read %s: %s", snap, strerror(errno));
        return -1;
    }
    /* the run's trajectory, where its record names one */
    char traj[RGD_PATH], err[600];
    if (rgout_trajectory_ref_read(dir, traj, sizeof traj, err, sizeof err) ==
            RG_OK &&
        access(traj, F_OK) == 0) {
        if (list_push(l, NULL, traj) != 0) {
            cli_error("out of memory");
            return -1;
        }
        return 0;
    }
    char fin[4200];
    snprintf(fin, sizeof fin, "%s/final.xyz", dir);
    if (access(fin, F_OK) != 0) return 1;
    if (list_push(l, NULL, fin) != 0) {
        cli_error("out of memory");
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------ */
/* the output directory                                                */

/* Remove a flat directory of files (the staging or replaced output). */
static void remove_flat(const char *dir)
{
    DIR *d = opendir(dir);
    if (d) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            char p[4400];
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            unlink(p);
        }
        closedir(d);
    }
    rmdir(dir);
}

/* ADIR's sibling named .BASE.TAG-PID, for staging and replacing. */
static int sibling(const char *adir, const char *tag, char *buf, size_t len)
{
    char a[4096];
    snprintf(a, sizeof a, "%s", adir);
    size_t n = strlen(a);
    while (n > 1 && a[n - 1] == '/') a[--n] = '\0';
    char *slash = strrchr(a, '/');
    const char *base = slash ? slash + 1 : a;
    int k;
    if (slash)
        k = snprintf(buf, len, "%.*s/.%s.%s-%ld", (int)(slash - a), a, base,
                     tag, (long)getpid());
    else
        k = snprintf(buf, len, ".%s.%s-%ld", base, tag, (long)getpid());
    return k < 0 || (size_t)k >= len ? -1 : 0;
}

/* ------------------------------------------------------------------ */
/* roughgas analyse                                                    */

typedef struct {
    const char *dir;    /* the run directory */
    const char *out;    /* ADIR, NULL: DIR/analysis */
    int cells;          /* 0: the run's choice */
    double shear, kappa; /* NaN: from the files */
    int force;
    int modes;          /* print the mode table instead of the analysis */
    char **files;       /* given XYZ files, or NULL */
    int nfiles;
} analyse_opts;

/* 0, 1 for --help, -1 after printing the problem */
static int parse_args(int argc, char **argv, analyse_opts *o)
{
    memset(o, 0, sizeof *o);
    o->shear = o->kappa = NAN;
    o->files = calloc((size_t)(argc > 0 ? argc : 1), sizeof *o->files);
    if (!o->files) {
        cli_error("out of memory");
        return -1;
    }
    for (int a = 0; a < argc; a++) {
        const char *arg = argv[a];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) return 1;
        if (arg[0] != '-' || arg[1] == '\0') {
            if (!o->dir)
                o->dir = arg;
            else
                o->files[o->nfiles++] = argv[a];
            continue;
        }
        if (strcmp(arg, "--force") == 0) {
            o->force = 1;
            continue;
        }
        if (strcmp(arg, "--modes") == 0) {
            o->modes = 1;
            continue;
        }
        const char *eq = strchr(arg, '=');
        size_t nlen = eq ? (size_t)(eq - arg) : strlen(arg);
        const char *val = eq ? eq + 1 : a + 1 < argc ? argv[a + 1] : NULL;
        const char *names[] = {"--out", "--cells", "--shear", "--kappa"};
        int which = -1;
        for (int k = 0; k < 4; k++)
            if (strlen(names[k]) == nlen && strncmp(arg, names[k], nlen) == 0)
                which = k;
        if (which < 0) {
            cli_error("unknown option '%.100s' (see roughgas analyse --help)",
                      arg);
            return -1;
        }
        if (!val || !val[0]) {
            cli_error("option '%s' needs a value (see roughgas analyse --help)",
                      names[which]);
            return -1;
        }
        if (!eq) a++;
        long long k;
        double x;
        switch (which) {
        case 0: o->out = val; break;
        case 1:
            if (cli_parse_long(val, &k) != 0 || k < 1 || k > 100) {
                cli_error("--cells: '%.100s' is out of range: need an integer "
                          "1 <= n <= 100",
                          val);
                return -1;
            }
            o->cells = (int)k;
            break;
        case 2:
            if (cli_parse_double(val, &x) != 0 || !(x >= 0)) {
                cli_error("--shear: '%.100s' is out of range: need a number "
                          ">= 0",
                          val);
                return -1;
            }
            o->shear = x;
            break;
        default:
            if (cli_parse_double(val, &x) != 0 || !(x > 0 && x <= 2.0 / 3.0)) {
                cli_error("--kappa: '%.100s' is out of range: need 0 < kappa "
                          "<= 2/3",
                          val);
                return -1;
            }
            o->kappa = x;
            break;
        }
    }
    if (!o->dir) {
        cli_error("usage: roughgas analyse DIR [options] [FILE.xyz ...] (see "
                  "roughgas analyse --help)");
        return -1;
    }
    return 0;
}

/* What every configuration must share with the first. */
typedef struct {
    const char *first; /* its file */
    int N;
    double box[3], shear, kappa; /* box sides LX, LY, LZ */
    double t_first, t_last;
    /* a mixture (nkind 0: one species of radius 0.5 and mass 1) */
    int nkind;
    int *kind;                  /* [N] the first file's kind of each */
    char name[RGX_KINDS][32];
    int count[RGX_KINDS];
    double diameter[RGX_KINDS], mass[RGX_KINDS], kap[RGX_KINDS];
} frame_ref;

/* A member of DIR/summary.json, NaN when absent. */
static double summary_num(const jv_object *j, const char *name,
                          const char *key)
{
    char k[96];
    snprintf(k, sizeof k, "species.%s.%s", name, key);
    const jv_pair *p = j ? jv_get(j, k) : NULL;
    if (!p || p->kind != JV_NUMBER) return NAN;
    return strtod(p->text, NULL);
}

/* The species of the first file: its kinds, with each kind's mass and
 * kappa from the run's summary.json when it names the species (the XYZ
 * file has no kappa per particle, and no mass column when every mass is
 * 1), else the file's mass column (none: d^3, as --from reads it) and its
 * kappa. 0, or 2 after printing. */
static int mixture_of(const analyse_opts *o, const rgx_config *x,
                      double kappa, frame_ref *ref)
{
    int mixed = x->nkind > 1 || x->kind_radius[0] != 0.5 ||
                !(isnan(x->kind_mass[0]) || x->kind_mass[0] == 1.0);
    if (!mixed) return 0;
    jv_object js = {NULL, 0, 0}, *j = NULL;
    char path[4200], err[600], *text = NULL;
    size_t len;
    snprintf(path, sizeof path, "%s/summary.json", o->dir);
    if (access(path, F_OK) == 0 &&
        rgd_read(path, (size_t)1 << 24, &text, &len, err, sizeof err) == RG_OK &&
        jv_parse(text, len, &js, err, sizeof err) == RG_OK)
        j = &js;
    free(text);
    ref->kind = malloc((size_t)x->N * sizeof *ref->kind);
    if (!ref->kind) {
        jv_free(&js);
        cli_error("out of memory");
        return 1;
    }
    memcpy(ref->kind, x->kind, (size_t)x->N * sizeof *ref->kind);
    ref->nkind = x->nkind;
    for (int a = 0; a < x->nkind; a++) {
        snprintf(ref->name[a], sizeof ref->name[a], "%s", x->kind_name[a]);
        double d = 2.0 * x->kind_radius[a];
        double m = summary_num(j, x->kind_name[a], "mass"),
               kp = summary_num(j, x->kind_name[a], "kappa");
        if (isnan(m)) m = isnan(x->kind_mass[a]) ? d * d * d : x->kind_mass[a];
        ref->diameter[a] = d;
        ref->mass[a] = m;
        ref->kap[a] = isnan(kp) ? kappa : kp;
        ref->count[a] = 0;
    }
    for (int i = 0; i < x->N; i++) ref->count[x->kind[i]]++;
    jv_free(&js);
    return 0;
}

static int close_to(double a, double b)
{
    return fabs(a - b) <= 1e-12 * fmax(fabs(a), fabs(b));
}

/* A comment-line value or the option's; NaN for neither. 0, or -1 after
 * printing that the two disagree. */
static int pick(const char *file, const char *name, double in_file,
                double given, double *out)
{
    if (!isnan(in_file) && !isnan(given) && !close_to(in_file, given)) {
        cli_error("%s: %s=%.17g in the comment line, but --%s %.17g", file,
                  name, in_file, name, given);
        return -1;
    }
    *out = isnan(in_file) ? given : in_file;
    return 0;
}


/* A polydisperse file: every particle's own mass (the mass column, else
 * d^3 as --from takes it) and diameter for the observer. 0, or 2 with the
 * error printed. */
static int set_sizes(rgco *obs, const rgx_config *x, const char *file)
{
    char err[300];
    double *m = malloc((size_t)x->N * sizeof *m);
    double *d = malloc((size_t)x->N * sizeof *d);
    int code = 2;
    if (!m || !d) {
        cli_error("%s: out of memory for N = %d", file, x->N);
        goto out;
    }
    for (int i = 0; i < x->N; i++) {
        d[i] = 2.0 * x->radius[i];
        m[i] = isnan(x->mass[i]) ? d[i] * d[i] * d[i] : x->mass[i];
    }
    if (rgco_set_sizes(obs, m, d, err, sizeof err) != RG_OK)
        cli_error("%s: %s", file, err);
    else
        code = 0;
out:
    free(m);
    free(d);
    return code;
}

/* The shear rate and kappa of configuration x (its comment line's, else
 * the options'), which must have velocities and spins, and a shear offset
 * under shear. 0, or -1 after printing. */
static int frame_params(const analyse_opts *o, const rgx_config *x,
                        const char *file, double *shear, double *kappa)
{
    if (!x->v || !x->w) {
        cli_error("%s: no %s column: the analysis needs velocities and spins "
                  "(Properties velo:R:3 and omega:R:3)",
                  file, !x->v ? "velo:R:3" : "omega:R:3");
        return -1;
    }
    if (pick(file, "shear", x->shear, o->shear, shear) != 0 ||
        pick(file, "kappa", x->kappa, o->kappa, kappa) != 0)
        return -1;
    if (isnan(*shear)) {
        cli_error("%s: no shear in the comment line: give --shear", file);
        return -1;
    }
    if (isnan(*kappa)) {
        cli_error("%s: no kappa in the comment line: give --kappa", file);
        return -1;
    }
    if (!(*kappa > 0 && *kappa <= 2.0 / 3.0) || !(*shear >= 0)) {
        cli_error("%s: kappa = %g, shear = %g: need 0 < kappa <= 2/3 and "
                  "shear >= 0",
                  file, *kappa, *shear);
        return -1;
    }
    if (*shear > 0 && isnan(x->shear_offset)) {
        cli_error("%s: no shear_offset in the comment line (needed under "
                  "shear)",
                  file);
        return -1;
    }
    return 0;
}

/* Configuration k: the first sets ref, every other must match it (size,
 * box, shear, kappa, species). 0, or the exit status after printing. */
static int match_first(const analyse_opts *o, const rgx_config *x,
                       const char *file, size_t k, double shear, double kappa,
                       frame_ref *ref)
{
    if (k == 0) {
        ref->first = file;
        ref->N = x->N;
        for (int a = 0; a < 3; a++) ref->box[a] = x->box[a];
        ref->shear = shear;
        ref->kappa = kappa;
        return mixture_of(o, x, kappa, ref);
    }
    const double *b = ref->box, *c = x->box;
    if (x->N != ref->N || !close_to(c[0], b[0]) || !close_to(c[1], b[1]) ||
        !close_to(c[2], b[2]) || !close_to(shear, ref->shear) ||
        !close_to(kappa, ref->kappa)) {
        cli_error("%s does not match %s: N %d, box %.17g %.17g %.17g, shear "
                  "%.17g, kappa %.17g there, N %d, box %.17g %.17g %.17g, "
                  "shear %.17g, kappa %.17g here",
                  file, ref->first, ref->N, b[0], b[1], b[2], ref->shear,
                  ref->kappa, x->N, c[0], c[1], c[2], shear, kappa);
        return 2;
    }
    int same = x->nkind == (ref->nkind ? ref->nkind : 1);
    for (int a = 0; same && ref->nkind && a < x->nkind; a++)
        same = 2.0 * x->kind_radius[a] == ref->diameter[a] &&
               strcmp(x->kind_name[a], ref->name[a]) == 0;
    for (int i = 0; same && ref->nkind && i < x->N; i++)
        same = x->kind[i] == ref->kind[i];
    if (!same) {
        cli_error("%s does not match %s: the particles' species (or "
                  "radii) differ",
                  file, ref->first);
        return 2;
    }
    return 0;
}

/* x folded into the box [-box[a]/2, box[a]/2) of sides ref->box; 0, or -1
 * after printing the first particle outside. */
static int fold_into_box(rgx_config *x, const frame_ref *ref, const char *file)
{
    rgx_fold(x, ref->box);
    double hx = 0.5 * ref->box[0], hy = 0.5 * ref->box[1];
    double hz = 0.5 * ref->box[2];
    for (int i = 0; i < x->N; i++) {
        rg_vec3 r = x->r[i];
        if (!(r.x >= -hx && r.x < hx && r.y >= -hy && r.y < hy &&
              r.z >= -hz && r.z < hz)) {
            cli_error("%s: line %d: particle %d at (%g, %g, %g) is outside "
                      "the box [-L/2, L/2) of sides %g %g %g",
                      file, i + 3, i, r.x, r.y, r.z, ref->box[0],
                      ref->box[1], ref->box[2]);
            return -1;
        }
    }
    return 0;
}

/* The observer of nfile configurations like the first, x; its species and
 * a polydisperse file's sizes. 0, or the exit status after printing. */
static int create_observer(const analyse_opts *o, const rgx_config *x,
                           const char *file, size_t nfile,
                           const frame_ref *ref, rgco **obs)
{
    char err[4600];
    rgco_config cc;
    rgrun_cells_config(x->N, &cc);
    if (o->cells) cc.cells = o->cells;
    if (rgco_create(&cc, x->N, ref->box, ref->shear, ref->kappa, nfile, obs,
                    err, sizeof err) != 0) {
        cli_error("%s", err);
        return 1;
    }
    if (ref->nkind > 0 &&
        rgco_set_species(*obs, ref->nkind, ref->kind, ref->mass,
                         ref->diameter, ref->kap, err, sizeof err) != 0) {
        cli_error("%s: %s", file, err);
        return 2;
    }
    if (ref->nkind > 0 && x->poly && set_sizes(*obs, x, file) != 0) return 2;
    return 0;
}

static int add_config(const analyse_opts *o, rgx_config *xp, const char *file,
                      size_t k, size_t nfile, frame_ref *ref, rgco **obs);

/* Parse file k, check it against ref (set from the first) and add it to
 * the observer (created at the first). Returns 0, or the exit status after
 * printing the problem. */
static int add_file(const analyse_opts *o, const char *file, size_t k,
                    size_t nfile, frame_ref *ref, rgco **obs)
{
    char err[4600], *text = NULL;
    size_t len;
    rg_status cs = rgd_read(file, MAX_XYZ, &text, &len, err, sizeof err);
    if (cs != RG_OK) {
        cli_error("%s", err);
        return cs == RG_ERR_NOMEM ? 1 : 2;
    }
    rgx_config x;
    int rc = rgx_parse(text, len, &x, err, sizeof err);
    free(text);
    if (rc != 0) {
        cli_error("%s: %s", file, err);
        return 2;
    }
    return add_config(o, &x, file, k, nfile, ref, obs);
}

/* The frames of an H5MD trajectory (h5md.h), from configuration k on:
 * each read as an XYZ file is and given to add_config. Returns 0, or the
 * exit status after printing. */
static int add_trajectory(const analyse_opts *o, const char *file, size_t *k,
                          size_t nfile, frame_ref *ref, rgco **obs)
{
    char err[4600];
    rgh5 *h;
    rg_status st = rgh5_read_open(file, &h, err, sizeof err);
    if (st != RG_OK) {
        cli_error("%s", err);
        return st == RG_ERR_NOMEM ? 1 : 2;
    }
    int code = 0;
    for (size_t f = 0; code == 0 && f < rgh5_frames(h); f++) {
        rgx_config x;
        st = rgh5_read(h, f, &x, err, sizeof err);
        if (st != RG_OK) {
            cli_error("%s", err);
            code = st == RG_ERR_NOMEM ? 1 : 2;
        } else {
            code = add_config(o, &x, file, (*k)++, nfile, ref, obs);
        }
    }
    rgh5_close(h, err, sizeof err);
    return code;
}

/* Frames in an H5MD trajectory: the count, or -1 after printing. */
static long long trajectory_frames(const char *file)
{
    char err[4600];
    rgh5 *h;
    if (rgh5_read_open(file, &h, err, sizeof err) != RG_OK) {
        cli_error("%s", err);
        return -1;
    }
    long long n = (long long)rgh5_frames(h);
    rgh5_close(h, err, sizeof err);
    return n;
}

static int is_h5_name(const char *name)
{
    size_t k = strlen(name);
    return k > 3 && strcmp(name + k - 3, ".h5") == 0;
}

/* The mode table's row of configuration k (x folded into the box): 0, or
 * 2 after printing. The header goes before the first row. */
static int mode_row(const rgx_config *x, const frame_ref *ref,
                    const char *file, size_t k, double t, double kappa)
{
    char err[600];
    double *m = NULL;
    if (ref->nkind > 0) {
        m = malloc((size_t)x->N * sizeof *m);
        if (!m) {
            cli_error("%s: out of memory for N = %d", file, x->N);
            return 1;
        }
        for (int i = 0; i < x->N; i++)
            m[i] = x->poly && !isnan(x->mass[i]) ? x->mass[i]
                                                  : ref->mass[ref->kind[i]];
    }
    rga_tmode_result md;
    rga_flowshare_result f4, f2;
    int code = 2;
    if (rga_tmode(x->N, x->r, x->v, m, ref->box, &md, err, sizeof err) !=
            RG_OK ||
        rga_flowshare(x->N, x->r, x->v, m, ref->box, 4, &f4, &f2, err,
                      sizeof err) != RG_OK) {
        cli_error("%s: %s", file, err);
        goto out;
    }
    /* theta = sum_i I_i |w_i - <w>|^2 / (3 N), I_i = kappa_i m_i d_i^2 / 4 */
    double W[3] = {0, 0, 0}, th = 0.0;
    for (int i = 0; i < x->N; i++) {
        W[0] += x->w[i].x / x->N;
        W[1] += x->w[i].y / x->N;
        W[2] += x->w[i].z / x->N;
    }
    for (int i = 0; i < x->N; i++) {
        int a = ref->nkind > 0 ? ref->kind[i] : 0;
        double mi = m ? m[i] : 1.0, d = 2.0 * x->radius[i];
        double I = (ref->nkind > 0 ? ref->kap[a] : kappa) * mi * d * d / 4;
        double dx = x->w[i].x - W[0], dy = x->w[i].y - W[1],
               dz = x->w[i].z - W[2];
        th += I * (dx * dx + dy * dy + dz * dz);
    }
    th /= 3.0 * x->N;
    if (k == 0)
        printf("# k t T theta theta_over_T E_perp E_long S E_xy E_xz E_yx "
               "E_yz E_zx E_zy S_x S_y S_z flow2 flow4 (N %d, box %.10g "
               "%.10g %.10g: E_ab = M |w_ab|^2 / T of the velocity component "
               "b at k = 2 pi / L_a along a, S_a = N |rho_a|^2)\n",
               x->N, ref->box[0], ref->box[1], ref->box[2]);
    rga_tmode_theory_result tt;
    const double *b = ref->box;
    double phi = x->N * M_PI / 6.0 / (b[0] * b[1] * b[2]);
    /* the theory at the longest side: its modes go unstable first */
    double Lmax = fmax(b[0], fmax(b[1], b[2]));
    if (k == 0 && ref->nkind == 0 && !isnan(x->e) && !isnan(x->beta) &&
        (isnan(x->mu) || isinf(x->mu)) &&
        rga_tmode_theory(x->e, x->beta, kappa, phi, Lmax, &tt, err,
                         sizeof err) == RG_OK)
        printf("# theory: e %g beta %g kappa %g phi %.6g: theta/T %.6g "
               "zeta %.6g h %.6g chi %.6g F %.6g D %.6g kc %.6g Lc %.6g "
               "k %.6g k/kc %.6g s_perp %.6g (E grows at 2 s_perp = %.6g "
               "per collision per particle)\n",
               x->e, x->beta, kappa, phi, tt.theta_over_T, tt.zeta, tt.h,
               tt.chi, tt.F, tt.D, tt.kc, tt.Lc, tt.k, tt.k / tt.kc,
               tt.s_perp, 2 * tt.s_perp);
    printf("%zu %.10g %.10g %.10g %.10g %.8g %.8g %.8g %.8g %.8g %.8g %.8g "
           "%.8g %.8g %.8g %.8g %.8g %.8g %.8g\n",
           k, t, md.T, th, th / md.T, md.perp, md.longi, md.dens, md.E[0][1],
           md.E[0][2], md.E[1][0], md.E[1][2], md.E[2][0], md.E[2][1],
           md.S[0], md.S[1], md.S[2], f2.share, f4.share);
    code = 0;
out:
    free(m);
    return code;
}

/* Configuration x (owned: freed here) of file, the k-th of nfile: checked
 * against ref (set from the first) and added to the observer (created at
 * the first). Returns 0, or the exit status after printing the problem. */
static int add_config(const analyse_opts *o, rgx_config *xp, const char *file,
                      size_t k, size_t nfile, frame_ref *ref, rgco **obs)
{
    char err[4600];
    rgx_config x = *xp;
    int code = 2;
    double shear, kappa;
    if (frame_params(o, &x, file, &shear, &kappa) != 0) goto out;
    double delta = isnan(x.shear_offset) ? 0.0 : x.shear_offset;
    if ((code = match_first(o, &x, file, k, shear, kappa, ref)) != 0) goto out;
    code = 2;
    if (fold_into_box(&x, ref, file) != 0) goto out;
    double t = isnan(x.time) ? (double)k : x.time;
    if (k == 0) ref->t_first = t;
    ref->t_last = t;
    if (o->modes) {
        code = mode_row(&x, ref, file, k, t, kappa);
        goto out;
    }
    if (k == 0 &&
        (code = create_observer(o, &x, file, nfile, ref, obs)) != 0)
        goto out;
    code = 2;
    if (rgco_add(*obs, x.r, x.v, x.w, delta, t, err, sizeof err) != 0) {
        cli_error("%s: %s", file, err);
        goto out;
    }
    code = 0;
out:
    rgx_free(&x);
    return code;
}

/* Write the observer's files and analysis.json into a staging directory,
 * then rename it to adir (replacing an old one with force). 0 or 1. */
static int write_outputs(const analyse_opts *o, const char *adir,
                         const rgco *obs, const rgco_summary *res,
                         const frame_ref *ref, size_t nconf, int cells)
{
    char stage[4400], old[4400], err[4600];
    if (sibling(adir, "tmp", stage, sizeof stage) != 0 ||
        sibling(adir, "old", old, sizeof old) != 0) {
        cli_error("output path too long: %s", adir);
        return 1;
    }
    remove_flat(stage); /* a leftover of this pid, if any */
    if (mkdir(stage, 0777) != 0) {
        cli_error("cannot create %s: %s", stage, strerror(errno));
        return 1;
    }
    rgout_analysis_info info = {o->nfiles ? "files" : o->dir,
                                ref->N,
                                {ref->box[0], ref->box[1], ref->box[2]},
                                ref->shear,
                                ref->kappa,
                                cells,
                                nconf,
                                ref->t_first,
                                ref->t_last,
                                ref->nkind,
                                (const char(*)[32])ref->name,
                                ref->count,
                                ref->diameter,
                                ref->mass,
                                ref->kap};
    if (rgco_write(obs, stage, err, sizeof err) != 0 ||
        rgout_analysis(stage, &info, res, err, sizeof err) != 0) {
        cli_error("%s", err);
        remove_flat(stage);
        return 1;
    }
    struct stat sb;
    int replacing = stat(adir, &sb) == 0;
    if (replacing && rename(adir, old) != 0) {
        cli_error("cannot replace %s: %s", adir, strerror(errno));
        remove_flat(stage);
        return 1;
    }
    char why[600];
    if (rgd_rename(stage, adir, why, sizeof why) != RG_OK) {
        cli_error("%s", why);
        if (replacing) rename(old, adir);
        remove_flat(stage);
        return 1;
    }
    if (replacing) remove_flat(old);
    return 0;
}

int cmd_analyse(int argc, char **argv)
{
    analyse_opts o;
    int rc = parse_args(argc, argv, &o);
    if (rc == 1) {
        analyse_help(stdout);
        free(o.files);
        return 0;
    }
    if (rc != 0) {
        free(o.files);
        return 2;
    }
    path_list files = {NULL, 0, 0};
    rgco *obs = NULL;
    frame_ref ref;
    memset(&ref, 0, sizeof ref);
    char adir[4200];
    struct stat sb;
    int code = 2;
    if (stat(o.dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        cli_error("%s: no such run directory", o.dir);
        goto done;
    }
    if (o.out)
        snprintf(adir, sizeof adir, "%s", o.out);
    else
        snprintf(adir, sizeof adir, "%s/analysis", o.dir);
    if (!o.modes && stat(adir, &sb) == 0) {
        if (!S_ISDIR(sb.st_mode)) {
            cli_error("output %s exists and is not a directory", adir);
            goto done;
        }
        if (!o.force) {
            cli_error("output directory %s exists: choose another --out or "
                      "pass --force to replace it",
                      adir);
            goto done;
        }
    }
    if (o.nfiles > 0) {
        for (int k = 0; k < o.nfiles; k++)
            if (list_push(&files, NULL, o.files[k]) != 0) {
                cli_error("out of memory");
                code = 1;
                goto done;
            }
    } else {
        int f = find_configurations(o.dir, &files);
        if (f < 0) {
            code = 1;
            goto done;
        }
        if (f > 0) {
            cli_error("%s: no configurations to analyse (no %s/*.xyz, no "
                      "trajectory, no final.xyz): run with --snapshot-every K "
                      "or --trajectory-every K",
                      o.dir, RGXW_SNAPSHOTS);
            goto done;
        }
    }
    /* configurations: one an XYZ file, every frame of a trajectory */
    size_t nconf = 0;
    for (size_t k = 0; k < files.n; k++) {
        long long n = is_h5_name(files.path[k])
                          ? trajectory_frames(files.path[k])
                          : 1;
        if (n < 0) goto done;
        nconf += (size_t)n;
    }
    if (nconf == 0) {
        cli_error("%s: no frame to analyse", files.path[0]);
        goto done;
    }
    for (size_t k = 0, at = 0; k < files.n; k++) {
        int c = is_h5_name(files.path[k])
                    ? add_trajectory(&o, files.path[k], &at, nconf, &ref, &obs)
                    : add_file(&o, files.path[k], at++, nconf, &ref, &obs);
        if (c != 0) {
            code = c;
            goto done;
        }
    }
    if (o.modes) {
        code = fflush(stdout) == 0 ? 0 : 1;
        goto done;
    }
    rgco_summary res;
    rgco_result(obs, &res);
    rgco_config cc;
    rgrun_cells_config(ref.N, &cc);
    int cells = o.cells ? o.cells : cc.cells;
    code = write_outputs(&o, adir, obs, &res, &ref, nconf, cells);
    if (code == 0)
        printf("roughgas analyse: %zu configurations of N %d (%d^3 cells) -> "
               "%s\n"
               "  Lambda (cells) %.5g +- %.2g\n"
               "  T_cell %.6g +- %.2g   theta_cell %.6g +- %.2g\n"
               "  alpha_C %.4g +- %.2g   alpha_Omega %.4g +- %.2g\n",
               nconf, ref.N, cells, adir, res.Lambda.mean, res.Lambda.err,
               res.T.mean, res.T.err, res.theta.mean, res.theta.err,
               res.alpha_C, res.alpha_C_err, res.alpha_Omega,
               res.alpha_Omega_err);
    for (int a = 0; code == 0 && a < res.nspecies; a++) {
        const rgco_species_summary *q = &res.species[a];
        printf("  species %s (N %d, d %g, m %g): T_cell %.6g +- %.2g (/ "
               "species 0: %.4g +- %.2g)  theta_cell %.6g +- %.2g  Lambda "
               "%.5g +- %.2g  flatness_C %.4g\n",
               ref.name[a], ref.count[a], ref.diameter[a], ref.mass[a],
               q->T.mean, q->T.err, q->T_ratio.mean, q->T_ratio.err,
               q->theta.mean, q->theta.err, q->Lambda.mean, q->Lambda.err,
               q->flatness_C[3]);
    }
done:
    rgco_destroy(obs);
    free(ref.kind);
    list_free(&files);
    free(o.files);
    return code;
}

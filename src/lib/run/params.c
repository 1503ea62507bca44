/*
 * params.c - the parameter registry (see params.h): the table, and every
 * conversion of a row's value (text, number, range, help) made from the
 * table's numbers alone.
 */
#include "params.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define OFF(field) offsetof(rg_run_config, field)
#define BIG HUGE_VAL /* no upper bound */
#define TRAJ RG_PARAM_TRAJECTORY
#define MEAS RG_PARAM_MEASURE
#define CPP "collisions per particle"
#define TEMP "m (gamma_dot d)^2"

/* name, summary.json top-level key, type, field, default, min, max, range
 * flags, what 0 means, unit, help, flags */
static const rg_param table[] = {
    {"N", "N", RG_PARAM_INT, OFF(p.N), 8000, 2, 1e8, 0, NULL, "1",
     "number of spheres", TRAJ, NULL},
    {"phi", "phi", RG_PARAM_DOUBLE, OFF(p.phi), 0.01, 0, 0.74,
     RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN, NULL, "1",
     "volume fraction N (pi/6) d^3 / L^3 (a mixture: the total, sum "
     "N_s (pi/6) d_s^3 / L^3)",
     TRAJ, NULL},
    {"e", "e", RG_PARAM_DOUBLE, OFF(p.e), 0.9, 0, 1, 0, NULL, "1",
     "normal restitution coefficient", TRAJ, NULL},
    {"beta", "beta", RG_PARAM_DOUBLE, OFF(p.beta), 0, -1, 1, 0, NULL, "1",
     "tangential restitution, -1 smooth .. +1 perfectly rough; with a finite "
     "--mu, beta0: that of a sticking contact",
     TRAJ, NULL},
    {"mu", "mu", RG_PARAM_DOUBLE, OFF(p.mu), HUGE_VAL, 0, BIG, RG_PARAM_INF,
     NULL, "1",
     "Coulomb friction coefficient (Walton's rule: a contact slides when the "
     "sticking impulse exceeds mu times the normal one), a number or inf; "
     "inf: constant beta, 0: smooth",
     TRAJ, NULL},
    {"kappa", "kappa", RG_PARAM_DOUBLE, OFF(p.kappa), 0.4, 0,
     2.0 / 3.0 + 1e-12, RG_PARAM_MIN_OPEN, NULL, "1",
     "reduced moment of inertia 4 I / (m d^2) (0.4: a solid sphere)", TRAJ, NULL},
    {"shear", "shear", RG_PARAM_DOUBLE, OFF(p.shear), 1, 0, 1e6,
     RG_PARAM_MAX_OPEN, NULL, "1/time",
     "shear rate gamma_dot in the chosen time unit; 0: periodic box, free "
     "cooling",
     TRAJ, NULL},
    {"seed", "seed", RG_PARAM_U64, OFF(p.seed), 1, 0, 0, 0, NULL, "1",
     "random seed of the initial state", TRAJ, NULL},
    {"T0", "T0", RG_PARAM_DOUBLE, OFF(p.T0), 1, 0, 1e12,
     RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN, NULL, TEMP,
     "initial temperature (translational, and rotational unless --theta0 "
     "is given), in m (gamma_dot d)^2; with --from, the file's T",
     TRAJ, NULL},
    {"theta0", NULL, RG_PARAM_DOUBLE, OFF(theta0), 0, 0, 1e12,
     RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN | RG_PARAM_ZERO, "T0", TEMP,
     "initial rotational temperature, in m (gamma_dot d)^2: the spins of "
     "the random start rescaled to it (one species, not with --from)",
     TRAJ | RG_PARAM_START, NULL},
    {"warmup", "warmup", RG_PARAM_DOUBLE, OFF(warmup), 200, 0, 1e9, 0, NULL,
     CPP, "collisions per particle discarded before measuring", TRAJ, NULL},
    {"collisions", "collisions_per_particle", RG_PARAM_DOUBLE, OFF(collisions),
     1000, 0, 1e9, RG_PARAM_MIN_OPEN, NULL, CPP,
     "collisions per particle measured", MEAS, NULL},
    {"sample-every", "sample_every", RG_PARAM_DOUBLE, OFF(sample_every), 1, 0,
     BIG, RG_PARAM_MIN_OPEN, NULL, CPP,
     "collisions per particle between samples, at most --collisions", TRAJ, NULL},
    {"rescale", NULL, RG_PARAM_BOOL, OFF(rescale), 1, 0, 1, 0, NULL, "1",
     "free cooling only: rescale v, spins and clock when T < T0/4", TRAJ, NULL},
    {"cell", NULL, RG_PARAM_DOUBLE, OFF(p.cell), 0, 1, 1e6,
     RG_PARAM_MAX_OPEN | RG_PARAM_ZERO, "chooses from phi and N", "d",
     "minimum cell width in d", TRAJ, NULL},
    {"profile-bins", NULL, RG_PARAM_INT, OFF(profile_bins), 10, 2, 10000, 0,
     NULL, "1", "slabs of y for the mean velocity profile", MEAS, NULL},
    {"snapshot-every", NULL, RG_PARAM_INT, OFF(snapshot_every), 0, 1, 1e8,
     RG_PARAM_ZERO, "none", "samples",
     "measured samples between saved configurations, written as "
     "snapshots/snap-NNNNNN.xyz for roughgas analyse",
     0, NULL},
    {"trajectory-every", NULL, RG_PARAM_INT, OFF(trajectory_every), 0, 1, 1e8,
     RG_PARAM_ZERO, "none", "samples",
     "measured samples between the frames of the H5MD trajectory "
     "(--trajectory FILE.h5, else DIR/trajectory.h5) for h5py, ASE, VMD and "
     "roughgas analyse",
     0, NULL},
    {"tc", NULL, RG_PARAM_DOUBLE, OFF(p.tc), 0, 0, 1e6, RG_PARAM_MAX_OPEN,
     NULL, "time",
     "TC model against inelastic collapse: a collision within tc time units "
     "of either partner's previous one is elastic and frictionless; 0: off",
     TRAJ, NULL},
    {"visco", NULL, RG_PARAM_DOUBLE, OFF(p.visco), 0, 0, 1e6,
     RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN | RG_PARAM_ZERO, "off",
     "(velocity)^(-1/5)",
     "viscoelastic spheres (docs/viscoelastic.md): each collision's normal "
     "restitution is e = 1 - 1.1534 b g_n^(1/5) + ... with this dissipative "
     "constant b instead of --e; tangential: constant --beta; one species, "
     "--mu inf, and --rescale 0 in free cooling (e depends on the speed)",
     TRAJ, NULL},
    {"box-x", NULL, RG_PARAM_DOUBLE, OFF(p.box[0]), 0, 0, 1e6,
     RG_PARAM_MIN_OPEN | RG_PARAM_ZERO, "a cube from N and phi", "d",
     "the box's side along x (--box LX,LY,LZ sets all three; with them "
     "--phi fixes N, or --N fixes phi)",
     TRAJ, NULL},
    {"box-y", NULL, RG_PARAM_DOUBLE, OFF(p.box[1]), 0, 0, 1e6,
     RG_PARAM_MIN_OPEN | RG_PARAM_ZERO, "a cube from N and phi", "d",
     "the box's side along y; between walls the floor-to-ceiling height",
     TRAJ, NULL},
    {"box-z", NULL, RG_PARAM_DOUBLE, OFF(p.box[2]), 0, 0, 1e6,
     RG_PARAM_MIN_OPEN | RG_PARAM_ZERO, "a cube from N and phi", "d",
     "the box's side along z", TRAJ, NULL},
    {"walls", NULL, RG_PARAM_INT, OFF(p.walls), 0, 0, 3, 0, NULL, "1",
     "faces normal to y (docs/walls.md): none (periodic, or Lees-Edwards "
     "under shear), flat (planes met by the contact law of --wall-e, "
     "--wall-beta, --wall-mu), thermal (planes that send spheres back "
     "from the Maxwellian at --wall-T) or bumpy (planes carrying a layer "
     "of fixed spheres of --wall-bump-d, met by the flat walls' law; "
     "under gravity with --tc); the gas fills L x (L - 1) x L or the "
     "--box, needs --shear 0",
     TRAJ, "none|flat|thermal|bumpy"},
    {"wall-bump-d", NULL, RG_PARAM_DOUBLE, OFF(p.wall_bump_d), 1, 0, 1e6,
     RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN, NULL, "d",
     "bumpy walls: the bumps' diameter (at least 2 bumps along each side "
     "of the walls: LX / wall-bump-d >= 2 and LZ / wall-bump-d >= 2); "
     "their centres lie in the walls' planes",
     TRAJ, NULL},
    {"wall-bump-lattice", NULL, RG_PARAM_INT, OFF(p.wall_bump_lattice), 0, 0,
     1, 0, NULL, "1",
     "bumpy walls: the bumps' lattice, square (floor(LX / wall-bump-d) "
     "by floor(LZ / wall-bump-d)) or hex (rows along x offset by half a "
     "spacing, an even number of rows at least sqrt(3)/2 spacings apart)",
     TRAJ, "square|hex"},
    {"wall-bump-shift", NULL, RG_PARAM_DOUBLE, OFF(p.wall_bump_shift), 0,
     -1e12, 1e12, RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN, NULL, "d",
     "bumpy walls: the ceiling's bumps' offset along x at time 0, the "
     "floor's its negative (final.xyz and the snapshots record where the "
     "moving bumps are, so that --from finds them there)",
     TRAJ, NULL},
    {"wall-e", NULL, RG_PARAM_DOUBLE, OFF(p.wall_e), NAN, 0, 1, RG_PARAM_UNSET,
     "--e", "1", "flat and bumpy walls' normal restitution", TRAJ, NULL},
    {"wall-beta", NULL, RG_PARAM_DOUBLE, OFF(p.wall_beta), NAN, -1, 1,
     RG_PARAM_UNSET, "--beta", "1",
     "flat and bumpy walls' tangential restitution (beta0 with a finite "
     "--wall-mu)",
     TRAJ, NULL},
    {"wall-mu", NULL, RG_PARAM_DOUBLE, OFF(p.wall_mu), NAN, 0, BIG,
     RG_PARAM_UNSET | RG_PARAM_INF, "--mu", "1",
     "flat and bumpy walls' Coulomb friction coefficient (inf: constant "
     "--wall-beta)",
     TRAJ, NULL},
    {"wall-T", NULL, RG_PARAM_DOUBLE, OFF(p.wall_T), 1, 0, 1e12,
     RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN, NULL, TEMP,
     "thermal walls' temperature (the floor's, and the ceiling's unless "
     "--wall-T-top)",
     TRAJ, NULL},
    {"wall-T-top", NULL, RG_PARAM_DOUBLE, OFF(p.wall_T_top), 0, 0, 1e12,
     RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN | RG_PARAM_ZERO, "--wall-T", TEMP,
     "thermal walls: the ceiling's temperature (Fourier flow)", TRAJ, NULL},
    {"wall-speed", NULL, RG_PARAM_DOUBLE, OFF(p.wall_speed), 0, -1e12, 1e12,
     RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN, NULL, "gamma_dot d",
     "U: the ceiling moves along +x at U/2 and the floor along -x at U/2 "
     "(Couette flow, shear rate U / LY)",
     TRAJ, NULL},
    {"gravity", NULL, RG_PARAM_DOUBLE, OFF(p.gravity), 0, 0, 1e12,
     RG_PARAM_MAX_OPEN, NULL, "d gamma_dot^2",
     "acceleration g along -y, or along the axis --gravity-axis names "
     "(needs walls): free flight is parabolic",
     TRAJ, NULL},
    {"gravity-axis", NULL, RG_PARAM_INT, OFF(p.gravity_axis), 1, 0, 2, 0,
     NULL, "1",
     "the axis gravity pulls along, towards its minus end: y (onto the "
     "floor) or x or z (along the walls, which hold the gas back by "
     "friction: Poiseuille flow); x or z need flat walls with friction or "
     "thermal walls, and no vibrated floor",
     TRAJ, "x|y|z"},
    {"vibrate-A", NULL, RG_PARAM_DOUBLE, OFF(p.vibrate_A), 0, 0, 1e6,
     RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN | RG_PARAM_ZERO, "a floor at rest",
     "d", "vibrated floor (needs walls): its amplitude A", TRAJ, NULL},
    {"vibrate-F", NULL, RG_PARAM_DOUBLE, OFF(p.vibrate_F), 0, 0, 1e12,
     RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN | RG_PARAM_ZERO, "none", "gamma_dot",
     "vibrated floor: its frequency F (y = A sin(2 pi F t))", TRAJ, NULL},
    {"vibrate-kind", NULL, RG_PARAM_INT, OFF(p.vibrate_kind), 0, 0, 1, 0, NULL,
     "1",
     "vibrated floor: sine (it moves as A sin(2 pi F t); contacts found by "
     "steps that cannot pass one) or sawtooth (it stays at y = 0 and strikes "
     "every sphere as if moving up at 2 pi A F)",
     TRAJ, "sine|sawtooth"},
    {"drive-white", NULL, RG_PARAM_DOUBLE, OFF(p.drive_white), 0, 0, 1e12,
     RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN | RG_PARAM_ZERO, "off",
     "T gamma_dot",
     "white-noise driving chi^2 (docs/walls.md): every --drive-dt, "
     "independent Gaussian kicks to every velocity, of variance chi^2 "
     "drive-dt per component whatever the mass, less their mass-weighted "
     "mean (the total momentum stays); needs --shear 0",
     TRAJ, NULL},
    {"drive-dt", NULL, RG_PARAM_DOUBLE, OFF(p.drive_dt), 0, 0, 1e12,
     RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN | RG_PARAM_ZERO,
     "a quarter of the mean free time at T0", "1/gamma_dot",
     "white-noise driving: the interval between kicks", TRAJ, NULL},
    {"drive-spin", NULL, RG_PARAM_BOOL, OFF(p.drive_spin), 0, 0, 1, 0, NULL,
     "1", "white-noise kicks to the spins as well (variance chi^2 drive-dt / I)", TRAJ,
     NULL},
    {"collapse-factor", NULL, RG_PARAM_DOUBLE, OFF(collapse_factor), 1000, 10,
     1e12, RG_PARAM_ZERO, "off", "1",
     "stop as inelastic collapse when N/2 collisions take this many times "
     "less time than the slowest of the 8 windows before",
     RG_PARAM_SESSION, NULL},
    {"flow-stop", NULL, RG_PARAM_DOUBLE, OFF(flow_stop), 0.5, 0, 1,
     RG_PARAM_MIN_OPEN | RG_PARAM_MAX_OPEN | RG_PARAM_ZERO, "off", "1",
     "free cooling: stop when the mean velocities of 2x2x2 or 4x4x4 cells "
     "carry more than this share of the kinetic energy (and 10 times its "
     "homogeneous value): the gas has left the homogeneous cooling state",
     RG_PARAM_SESSION, NULL},
};
#define NPARAM (sizeof table / sizeof table[0])

size_t rg_param_count(void) { return NPARAM; }

const rg_param *rg_param_at(size_t k) { return k < NPARAM ? &table[k] : NULL; }

const rg_param *rg_param_find(const char *name)
{
    for (size_t k = 0; k < NPARAM; k++)
        if (strcmp(table[k].name, name) == 0) return &table[k];
    return NULL;
}

double rg_param_value(const rg_param *p, const rg_run_config *c)
{
    const char *base = (const char *)c + p->offset;
    switch (p->type) {
    case RG_PARAM_DOUBLE: return *(const double *)base;
    case RG_PARAM_INT:
    case RG_PARAM_BOOL: return *(const int *)base;
    case RG_PARAM_U64: return (double)*(const uint64_t *)base;
    }
    return 0.0;
}

void rg_param_store(const rg_param *p, rg_run_config *c, double x)
{
    char *base = (char *)c + p->offset;
    switch (p->type) {
    case RG_PARAM_DOUBLE: *(double *)base = x; break;
    case RG_PARAM_INT:
    case RG_PARAM_BOOL: *(int *)base = (int)x; break;
    case RG_PARAM_U64: *(uint64_t *)base = (uint64_t)x; break;
    }
}

/* A whole number of text (decimal, optional sign); 0 or -1. */
static int parse_integer(const char *s, long long *k)
{
    char *end;
    errno = 0;
    long long x = strtoll(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE) return -1;
    *k = x;
    return 0;
}

/* A finite number (or inf where the row takes it); 0 or -1. */
static int parse_real(const rg_param *p, const char *s, double *x)
{
    if ((p->range & RG_PARAM_UNSET) &&
        (strcmp(s, "same") == 0 || strcmp(s, "nan") == 0)) {
        *x = NAN;
        return 0;
    }
    if ((p->range & RG_PARAM_INF) &&
        (strcmp(s, "inf") == 0 || strcmp(s, "infinity") == 0)) {
        *x = HUGE_VAL;
        return 0;
    }
    char *end;
    errno = 0;
    double y = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(y)) return -1;
    *x = y;
    return 0;
}

/* The index of name s in names ("a|b|c"); 0, or -1 when absent. */
static int name_index(const char *names, const char *s, long long *k)
{
    size_t n = strlen(s);
    long long i = 0;
    for (const char *q = names; *q; i++) {
        const char *bar = strchr(q, '|');
        size_t m = bar ? (size_t)(bar - q) : strlen(q);
        if (m == n && n > 0 && strncmp(q, s, n) == 0) {
            *k = i;
            return 0;
        }
        if (!bar) break;
        q = bar + 1;
    }
    return -1;
}

rg_status rg_param_parse(const rg_param *p, const char *s, rg_run_config *c,
                         char *err, size_t len)
{
    char *base = (char *)c + p->offset;
    char help[600];
    double x;
    long long k;
    switch (p->type) {
    case RG_PARAM_DOUBLE:
        if (parse_real(p, s, &x) != 0) {
            rg_param_help(p, help, sizeof help);
            snprintf(err, len, "%s: '%.200s' is not a number (%s)", p->name, s,
                     help);
            return RG_ERR_PARAM;
        }
        *(double *)base = x;
        return RG_OK;
    case RG_PARAM_INT:
        if (p->names && name_index(p->names, s, &k) == 0) {
            *(int *)base = (int)k;
            return RG_OK;
        }
        if (parse_integer(s, &k) != 0 || k < -2147483647 || k > 2147483647) {
            rg_param_help(p, help, sizeof help);
            snprintf(err, len, "%s: '%.200s' is not an integer (%s)", p->name,
                     s, help);
            return RG_ERR_PARAM;
        }
        *(int *)base = (int)k;
        return RG_OK;
    case RG_PARAM_U64: {
        char *end;
        errno = 0;
        unsigned long long u = s[0] == '-' || s[0] == '\0'
                                   ? 0
                                   : strtoull(s, &end, 10);
        if (s[0] == '-' || s[0] == '\0' || *end != '\0' || errno == ERANGE) {
            snprintf(err, len, "%s: '%.200s' is not an integer in 0..2^64-1",
                     p->name, s);
            return RG_ERR_PARAM;
        }
        *(uint64_t *)base = (uint64_t)u;
        return RG_OK;
    }
    case RG_PARAM_BOOL:
        if (!strcmp(s, "1") || !strcmp(s, "true") || !strcmp(s, "yes"))
            *(int *)base = 1;
        else if (!strcmp(s, "0") || !strcmp(s, "false") || !strcmp(s, "no"))
            *(int *)base = 0;
        else {
            snprintf(err, len, "%s: '%.200s' is not 0 or 1", p->name, s);
            return RG_ERR_PARAM;
        }
        return RG_OK;
    }
    return RG_ERR_PARAM;
}

void rg_param_format(const rg_param *p, const rg_run_config *c, char *buf,
                     size_t len)
{
    const char *base = (const char *)c + p->offset;
    switch (p->type) {
    case RG_PARAM_DOUBLE: { /* the shortest text that reads back the same */
        double x = *(const double *)base;
        if (isnan(x)) {
            snprintf(buf, len, "same");
            return;
        }
        if (isinf(x)) {
            snprintf(buf, len, "%s", x > 0 ? "inf" : "-inf");
            return;
        }
        for (int prec = 6; prec <= 17; prec++) {
            snprintf(buf, len, "%.*g", prec, x);
            if (strtod(buf, NULL) == x) break;
        }
        return;
    }
    case RG_PARAM_INT:
    case RG_PARAM_BOOL: snprintf(buf, len, "%d", *(const int *)base); return;
    case RG_PARAM_U64:
        snprintf(buf, len, "%llu", (unsigned long long)*(const uint64_t *)base);
        return;
    }
}

int rg_param_same(const rg_param *p, const rg_run_config *a,
                  const rg_run_config *b)
{
    const char *x = (const char *)a + p->offset;
    const char *y = (const char *)b + p->offset;
    switch (p->type) {
    case RG_PARAM_DOUBLE: /* two unset values are the same */
        return *(const double *)x == *(const double *)y ||
               ((p->range & RG_PARAM_UNSET) && isnan(*(const double *)x) &&
                isnan(*(const double *)y));
    case RG_PARAM_INT:
    case RG_PARAM_BOOL: return *(const int *)x == *(const int *)y;
    case RG_PARAM_U64: return *(const uint64_t *)x == *(const uint64_t *)y;
    }
    return 0;
}

void rg_param_number_text(double x, char *buf, size_t len)
{
    char t[40];
    if (isinf(x)) {
        snprintf(buf, len, "%s", x > 0 ? "inf" : "-inf");
        return;
    }
    snprintf(t, sizeof t, "%.6g", x);
    if (!(fabs(strtod(t, NULL) - x) <= 1e-12 * fabs(x)))
        for (int d = 2; d <= 9; d++) {
            double k = round(x * d);
            if (fabs(x * d - k) < 1e-9) {
                snprintf(buf, len, "%.0f/%d", k, d);
                return;
            }
        }
    char *e = strchr(t, 'e');
    if (e) { /* 1e+06 -> 1e6, 1e-05 -> 1e-5 */
        char *p = e + 1, *q = e + 1;
        if (*p == '+') p++;
        else if (*p == '-') *q++ = *p++;
        while (*p == '0' && p[1]) p++;
        memmove(q, p, strlen(p) + 1);
    }
    snprintf(buf, len, "%s", t);
}

void rg_param_range_text(const rg_param *p, char *buf, size_t len)
{
    if (p->type == RG_PARAM_BOOL) {
        snprintf(buf, len, "0 or 1");
        return;
    }
    if (p->type == RG_PARAM_U64) {
        snprintf(buf, len, "0 <= %s <= 2^64-1", p->name);
        return;
    }
    if (p->names) {
        char t[160];
        snprintf(t, sizeof t, "%s", p->names);
        for (char *q = t; *q; q++)
            if (*q == '|') *q = ',';
        snprintf(buf, len, "one of %s", t);
        return;
    }
    char lo[40], hi[40], zero[120] = "";
    rg_param_number_text(p->min, lo, sizeof lo);
    rg_param_number_text(p->max, hi, sizeof hi);
    if (p->range & RG_PARAM_ZERO)
        snprintf(zero, sizeof zero, "0 (%s) or ", p->zero);
    if (p->range & RG_PARAM_UNSET)
        snprintf(zero, sizeof zero, "same (as %s) or ", p->zero);
    const char *l = p->range & RG_PARAM_MIN_OPEN ? "<" : "<=";
    const char *h = p->range & RG_PARAM_MAX_OPEN ? "<" : "<=";
    if (isinf(p->max))
        snprintf(buf, len, "%s%s %s %s", zero, p->name,
                 p->range & RG_PARAM_MIN_OPEN ? ">" : ">=", lo);
    else
        snprintf(buf, len, "%s%s %s %s %s %s", zero, lo, l, p->name, h, hi);
}

/* The k-th name of names into buf. */
static void name_of(const char *names, int k, char *buf, size_t len)
{
    const char *q = names;
    for (int i = 0; i < k && q; i++) {
        q = strchr(q, '|');
        if (q) q++;
    }
    if (!q) q = "";
    size_t m = strcspn(q, "|");
    snprintf(buf, len, "%.*s", (int)m, q);
}

void rg_param_help(const rg_param *p, char *buf, size_t len)
{
    char need[160], def[40];
    rg_param_range_text(p, need, sizeof need);
    rg_param_number_text(p->def, def, sizeof def);
    if (isnan(p->def)) snprintf(def, sizeof def, "same");
    if (p->names) name_of(p->names, (int)p->def, def, sizeof def);
    snprintf(buf, len, "%s, %s (default %s)", p->help, need, def);
}

int rg_param_in_range(const rg_param *p, double x)
{
    if (p->type == RG_PARAM_U64) return 1;
    if ((p->range & RG_PARAM_ZERO) && x == 0.0) return 1;
    if ((p->range & RG_PARAM_INF) && x == HUGE_VAL) return 1;
    if ((p->range & RG_PARAM_UNSET) && isnan(x)) return 1;
    int lo = p->range & RG_PARAM_MIN_OPEN ? x > p->min : x >= p->min;
    int hi = p->range & RG_PARAM_MAX_OPEN ? x < p->max : x <= p->max;
    return lo && hi;
}

rg_status rg_param_check(const rg_param *p, const rg_run_config *c,
                         char *err, size_t len)
{
    if (rg_param_in_range(p, rg_param_value(p, c))) return RG_OK;
    char val[64], need[160];
    rg_param_format(p, c, val, sizeof val);
    rg_param_range_text(p, need, sizeof need);
    snprintf(err, len, "%s = %s is out of range: need %s", p->name, val, need);
    return RG_ERR_PARAM;
}

static const rg_param *known(const char *name, char *err, size_t len)
{
    const rg_param *p = name ? rg_param_find(name) : NULL;
    if (!p)
        snprintf(err, len, "unknown parameter '%.100s'", name ? name : "(null)");
    return p;
}

rg_status rg_set(rg_run_config *c, const char *name, double value, char *err,
                 size_t len)
{
    const rg_param *p = known(name, err, len);
    if (!p) return RG_ERR_PARAM;
    if (p->type != RG_PARAM_DOUBLE) {
        double lo = p->type == RG_PARAM_INT ? -2147483647.0 : 0.0;
        double hi = p->type == RG_PARAM_U64 ? 18446744073709549568.0
                                            : 2147483647.0;
        if (!(value == floor(value) && value >= lo && value <= hi)) {
            snprintf(err, len, "%s = %.17g: need %s", p->name, value,
                     p->type == RG_PARAM_U64    ? "an integer in 0..2^64-1"
                     : p->type == RG_PARAM_BOOL ? "0 or 1"
                                                : "an integer");
            return RG_ERR_PARAM;
        }
    }
    if (p->type == RG_PARAM_DOUBLE && isnan(value)) {
        snprintf(err, len, "%s = nan: need a number", p->name);
        return RG_ERR_PARAM;
    }
    rg_run_config t = *c;
    rg_param_store(p, &t, value);
    rg_status st = rg_param_check(p, &t, err, len);
    if (st == RG_OK) rg_param_store(p, c, value);
    return st;
}

rg_status rg_set_text(rg_run_config *c, const char *name, const char *text,
                      char *err, size_t len)
{
    const rg_param *p = known(name, err, len);
    if (!p) return RG_ERR_PARAM;
    rg_run_config t = *c;
    rg_status st = rg_param_parse(p, text ? text : "", &t, err, len);
    if (st == RG_OK) st = rg_param_check(p, &t, err, len);
    if (st == RG_OK) {
        /* the one field alone: c's table pointers stay c's */
        memcpy((char *)c + p->offset, (char *)&t + p->offset,
               p->type == RG_PARAM_DOUBLE ? sizeof(double)
               : p->type == RG_PARAM_U64  ? sizeof(uint64_t)
                                          : sizeof(int));
    }
    return st;
}

rg_status rg_get(const rg_run_config *c, const char *name, double *value,
                 char *err, size_t len)
{
    const rg_param *p = known(name, err, len);
    if (!p) return RG_ERR_PARAM;
    *value = rg_param_value(p, c);
    return RG_OK;
}

rg_status rg_get_text(const rg_run_config *c, const char *name, char *buf,
                      size_t buflen, char *err, size_t len)
{
    const rg_param *p = known(name, err, len);
    if (!p) return RG_ERR_PARAM;
    rg_param_format(p, c, buf, buflen);
    return RG_OK;
}

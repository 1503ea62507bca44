/*
 * cli_opts.c - the options of `roughgas run` and their parsers (see
 * cli_opts.h). The run's parameters are the library's registry (params.h);
 * the command line adds its own rows (the start's files and tables, the
 * run directory, the session) after them. Defaults, range checks and the
 * --help text all come from the rows' numbers. Nothing here prints but
 * the help text: problems are returned as an rg_status with a message.
 */
#include "cli_opts.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "cli.h"
#include "durable.h"

/* ------------------------------------------------------------------ */
/* the table                                                           */

#define OFF(field) offsetof(cli_run_opts, field)
/* The command line's own rows, after the registry's: name, type, offset,
 * class, ini, default, min, max, range flags, what 0 means (CLI_ZERO),
 * help (what it is and its unit: range and default are appended from the
 * numbers), default text (strings only). */
static const cli_spec own_specs[] = {
    {"species", CLI_STRING, OFF(species), CLI_NEWRUN, 1, 0, 0, 0, 0, NULL,
     "a mixture: NAME:FRACTION[:DIAMETER[:MASS[:KAPPA]]] per species, "
     "separated by ',' or '/' (in sweep lists), e.g. small:0.5:1:1,big:0.5:2:8 "
     "(diameter 1, mass "
     "diameter^3, kappa --kappa when left out; the first species' diameter "
     "is the length unit: 1; --phi is the total volume fraction); replaces "
     "the config file's [species NAME] sections, whose [pair A B] sections "
     "(e, beta, mu of a pair) still apply",
     "one species, d = m = 1", NULL},
    {"poly", CLI_STRING, OFF(poly), CLI_NEWRUN, 1, 0, 0, 0, 0, NULL,
     "continuous polydispersity of the one species (named poly): diameters "
     "drawn from lognormal:WIDTH[:MIN:MAX] (mean 1, WIDTH = std/mean, cut "
     "to [MIN, MAX]), uniform:WIDTH or uniform:MIN:MAX (mean 1), mass d^3, "
     "I = kappa m d^2/4 per particle; a mixture's species take "
     "distribution, width, min, max, mass_law in their [species] sections",
     "every sphere d = 1", NULL},
    {"box", CLI_STRING, OFF(box), CLI_NEWRUN, 1, 0, 0, 0, 0, NULL,
     "the box's sides LX,LY,LZ in d (box-x, box-y, box-z at once; between "
     "walls LY is the floor-to-ceiling height); with --phi N follows, with "
     "--N phi follows (one of them, not both; a mixture needs --N); under "
     "shear LX = LY",
     "a cube from N and phi", NULL},
    {"from", CLI_STRING, OFF(from), CLI_NEWRUN, 1, 0, 0, 0, 0, NULL,
     "start from this configuration, extended XYZ (a run's final.xyz); N "
     "and phi come from the file",
     "a random start from the seed", NULL},
    {"trajectory", CLI_STRING, OFF(trajectory), CLI_NEWRUN, 1, 0, 0, 0, 0,
     NULL,
     "the H5MD trajectory (HDF5) of every --trajectory-every K-th measured "
     "sample: positions, velocities, spins, species, diameters, masses, the "
     "box and its shear offset; a resumed run appends to it; --force "
     "replaces an existing one",
     "DIR/trajectory.h5 with --trajectory-every", NULL},
    {"out", CLI_STRING, OFF(out), CLI_NEWRUN, 1, 0, 0, 0, 0, NULL,
     "run directory", "a new roughgas-runs/run-NNN", NULL},
    {"force", CLI_BOOL, OFF(force), CLI_NEWRUN, 1, 0, 0, 1, 0, NULL,
     "write into an existing run directory (--force alone means 1)", NULL,
     NULL},
    {"resume", CLI_STRING, OFF(resume), CLI_SESSION, 0, 0, 0, 0, 0, NULL,
     "continue the run in this directory from its checkpoint, with the "
     "checkpoint's parameters",
     "a new run", NULL},
    {"checkpoint-every", CLI_DOUBLE, OFF(checkpoint_every), CLI_SESSION, 1,
     10, 0.001, 1e6, CLI_ZERO, "only on SIGINT/SIGTERM and at the end",
     "minutes of wall time between checkpoints", NULL, NULL},
    {"quiet", CLI_BOOL, OFF(quiet), CLI_SESSION, 1, 0, 0, 1, 0, NULL,
     "no progress on stderr", NULL, NULL},
    {"progress-every", CLI_INT, OFF(progress_every), CLI_SESSION, 1, 5, 1,
     3600, 0, NULL,
     "seconds between progress lines when stderr is not a terminal", NULL,
     NULL},
};
#define NOWN (sizeof own_specs / sizeof own_specs[0])

/* The whole table: the registry's rows, then the command line's. */
static cli_spec specs[CLI_MAX_OPTS];
static size_t nspec;

static cli_type type_of(rg_param_type t)
{
    switch (t) {
    case RG_PARAM_INT: return CLI_INT;
    case RG_PARAM_U64: return CLI_U64;
    case RG_PARAM_DOUBLE: return CLI_DOUBLE;
    case RG_PARAM_BOOL: return CLI_BOOL;
    }
    return CLI_DOUBLE;
}

static void table_init(void)
{
    if (nspec) return;
    size_t n = rg_param_count();
    assert(n + NOWN <= CLI_MAX_OPTS);
    for (size_t k = 0; k < n; k++) {
        const rg_param *p = rg_param_at(k);
        cli_spec *sp = &specs[nspec++];
        sp->name = p->name;
        sp->type = type_of(p->type);
        sp->offset = OFF(c) + p->offset;
        sp->cls = p->flags & RG_PARAM_SESSION ? CLI_SESSION
                  : p->flags & RG_PARAM_START ? CLI_NEWRUN
                                              : CLI_PHYSICS;
        sp->ini = 1;
        sp->def = p->def;
        sp->min = p->min;
        sp->max = p->max;
        sp->range = p->range;
        sp->zero = p->zero;
        sp->help = p->help;
        sp->defhelp = NULL;
        sp->param = p;
    }
    for (size_t k = 0; k < NOWN; k++) specs[nspec++] = own_specs[k];
}

size_t cli_nspecs(void)
{
    table_init();
    return nspec;
}

const cli_spec *cli_spec_at(size_t k)
{
    table_init();
    return k < nspec ? &specs[k] : NULL;
}

const cli_spec *cli_find_spec(const char *name)
{
    table_init();
    for (size_t k = 0; k < nspec; k++)
        if (strcmp(specs[k].name, name) == 0) return &specs[k];
    return NULL;
}

/* A number of the command line's own rows (strings: 0); the registry's
 * rows: rg_param_value. */
static double get_number(const cli_spec *sp, const cli_run_opts *o)
{
    const char *base = (const char *)o + sp->offset;
    if (sp->param) return rg_param_value(sp->param, &o->c);
    if (sp->type == CLI_DOUBLE) return *(const double *)base;
    return sp->type == CLI_STRING ? 0.0 : *(const int *)base;
}

void cli_run_defaults(cli_run_opts *o)
{
    table_init();
    memset(o, 0, offsetof(cli_run_opts, strings));
    rgrun_config_default(&o->c);
    for (size_t k = 0; k < nspec; k++) {
        const cli_spec *sp = &specs[k];
        char *base = (char *)o + sp->offset;
        /* the registry's default is the library's */
        assert(!sp->param || get_number(sp, o) == sp->def ||
               (isnan(get_number(sp, o)) && isnan(sp->def)));
        if (sp->param || sp->type == CLI_STRING) continue;
        if (sp->type == CLI_DOUBLE) *(double *)base = sp->def;
        else *(int *)base = (int)sp->def;
    }
}

/* A numeric row of the command line's own as a registry row (for its
 * range and help text). */
static rg_param as_param(const cli_spec *sp)
{
    rg_param p = {sp->name, NULL, RG_PARAM_DOUBLE, 0, sp->def, sp->min,
                  sp->max, sp->range, sp->zero, "1", sp->help, 0, NULL};
    p.type = sp->type == CLI_INT    ? RG_PARAM_INT
             : sp->type == CLI_BOOL ? RG_PARAM_BOOL
             : sp->type == CLI_U64  ? RG_PARAM_U64
                                    : RG_PARAM_DOUBLE;
    return p;
}

/* The range of sp as text: "0 < phi < 0.74", "0 (off) or 10 <= ..." */
static void range_text(const cli_spec *sp, char *buf, size_t len)
{
    rg_param p = as_param(sp);
    rg_param_range_text(sp->param ? sp->param : &p, buf, len);
}

/* 1 when the value of sp in o is in its range. */
static int in_range(const cli_spec *sp, const cli_run_opts *o)
{
    if (sp->type == CLI_STRING) return 1;
    rg_param p = as_param(sp);
    return rg_param_in_range(sp->param ? sp->param : &p, get_number(sp, o));
}

/* The range check of every option, or (session_only) only of those the
 * library does not check again (rgrun_config_check). */
static rg_status check_ranges(const cli_run_opts *o, int session_only,
                              char *err, size_t len)
{
    for (size_t k = 0; k < nspec; k++) {
        const cli_spec *sp = &specs[k];
        if (session_only && sp->offset < sizeof o->c) continue;
        if (in_range(sp, o)) continue;
        char val[64], need[160];
        cli_format_value(sp, o, val, sizeof val);
        range_text(sp, need, sizeof need);
        snprintf(err, len, "%s = %s is out of range: need %s", sp->name, val,
                 need);
        return RG_ERR_PARAM;
    }
    return RG_OK;
}

rg_status cli_run_check(const cli_run_opts *o, char *err, size_t len)
{
    return check_ranges(o, 0, err, len);
}

void cli_spec_help(const cli_spec *sp, char *buf, size_t len)
{
    if (sp->type == CLI_STRING) {
        snprintf(buf, len, "%s (default: %s)", sp->help, sp->defhelp);
        return;
    }
    rg_param p = as_param(sp);
    rg_param_help(sp->param ? sp->param : &p, buf, len);
}

/* A number of the command line's own rows from text: 0, or -1 with a
 * message (the registry's rows: rg_param_parse). */
static int own_number(const cli_spec *sp, const char *val, char *base,
                      char *err, size_t len)
{
    char help[600];
    double x;
    long long k;
    cli_spec_help(sp, help, sizeof help);
    if (sp->type == CLI_BOOL) {
        int on = !strcmp(val, "1") || !strcmp(val, "true") || !strcmp(val, "yes");
        if (!on && strcmp(val, "0") && strcmp(val, "false") && strcmp(val, "no")) {
            snprintf(err, len, "%s: '%.200s' is not 0 or 1", sp->name, val);
            return -1;
        }
        *(int *)base = on;
    } else if (sp->type == CLI_INT) {
        if (cli_parse_long(val, &k) != 0 || k < -2147483647 || k > 2147483647) {
            snprintf(err, len, "%s: '%.200s' is not an integer (%s)", sp->name,
                     val, help);
            return -1;
        }
        *(int *)base = (int)k;
    } else {
        if (cli_parse_double(val, &x) != 0) {
            snprintf(err, len, "%s: '%.200s' is not a number (%s)", sp->name,
                     val, help);
            return -1;
        }
        *(double *)base = x;
    }
    return 0;
}

/* Set one option from its text; RG_ERR_PARAM with a message if it is not
 * of its type (ranges: cli_run_check). */
static rg_status set_option(cli_run_opts *o, const cli_spec *sp,
                            const char *val, const char *where, char *err,
                            size_t len)
{
    char *base = (char *)o + sp->offset, why[1400];
    if (sp->type == CLI_STRING) {
        if (val[0] == '\0') {
            snprintf(err, len, "%s%s: empty value", where, sp->name);
            return RG_ERR_PARAM;
        }
        *(const char **)base = val;
    } else if (sp->param ? rg_param_parse(sp->param, val, &o->c, why,
                                          sizeof why) != RG_OK
                         : own_number(sp, val, base, why, sizeof why) != 0) {
        snprintf(err, len, "%s%s", where, why);
        return RG_ERR_PARAM;
    }
    o->given[sp - specs] = 1;
    return RG_OK;
}

/* ------------------------------------------------------------------ */
/* mixtures: [species NAME], [pair A B], --species                     */

/* A name of the section header's words: "species small" -> "small";
 * 0, or -1 when there are not exactly `want` names or one is too long. */
static int section_names(const char *section, int want,
                         char names[2][RGRUN_NAME_MAX])
{
    const char *p = section;
    while (*p && *p != ' ' && *p != '\t') p++; /* the section's kind */
    int n = 0;
    for (;;) {
        while (*p == ' ' || *p == '\t') p++;
        if (!*p) break;
        const char *q = p;
        while (*q && *q != ' ' && *q != '\t') q++;
        if (n == want || (size_t)(q - p) >= RGRUN_NAME_MAX) return -1;
        memcpy(names[n], p, (size_t)(q - p));
        names[n][q - p] = '\0';
        n++;
        p = q;
    }
    return n == want ? 0 : -1;
}

/* One key of a [species NAME] section. */
static rg_status species_key(cli_run_opts *o, const char *name,
                             const char *section, const char *key,
                             const char *val, const char *where, char *err,
                             size_t len)
{
    cli_species *sp = NULL;
    for (int k = 0; k < o->nfile_species; k++)
        if (strcmp(o->file_species[k].name, name) == 0)
            sp = &o->file_species[k];
    if (!sp) {
        if (o->nfile_species == RG_SPECIES_MAX) {
            snprintf(err, len, "%s[%.100s]: at most %d species", where,
                     section, RG_SPECIES_MAX);
            return RG_ERR_PARAM;
        }
        sp = &o->file_species[o->nfile_species++];
        rgms_blank(sp, name);
    }
    char why[512];
    if (rgms_set(sp, key, val, why, sizeof why) != RG_OK) {
        snprintf(err, len, "%s[%.100s] %s", where, section, why);
        return RG_ERR_PARAM;
    }
    return RG_OK;
}

/* One key of a [pair A B] section. */
static rg_status pair_key(cli_run_opts *o, char names[2][RGRUN_NAME_MAX],
                          const char *section, const char *key, double x,
                          const char *where, char *err, size_t len)
{
    cli_pair *pp = NULL;
    for (int k = 0; k < o->npairs; k++) {
        cli_pair *q = &o->pairs[k];
        if ((strcmp(q->a, names[0]) == 0 && strcmp(q->b, names[1]) == 0) ||
            (strcmp(q->a, names[1]) == 0 && strcmp(q->b, names[0]) == 0))
            pp = q;
    }
    if (!pp) {
        if (o->npairs == CLI_MAX_PAIRS) {
            snprintf(err, len, "%s[%.100s]: too many pairs", where, section);
            return RG_ERR_PARAM;
        }
        pp = &o->pairs[o->npairs++];
        snprintf(pp->a, sizeof pp->a, "%.*s", RGRUN_NAME_MAX - 1, names[0]);
        snprintf(pp->b, sizeof pp->b, "%.*s", RGRUN_NAME_MAX - 1, names[1]);
        pp->e = pp->beta = pp->mu = (double)NAN;
    }
    if (strcmp(key, "e") == 0) pp->e = x;
    else if (strcmp(key, "beta") == 0) pp->beta = x;
    else if (strcmp(key, "mu") == 0) pp->mu = x;
    else {
        snprintf(err, len, "%s[%.100s]: unknown key '%.40s' (e, beta, mu)",
                 where, section, key);
        return RG_ERR_PARAM;
    }
    return RG_OK;
}

/* One key of a [species NAME] or [pair A B] section (ranges: the library
 * checks them when the table is made). */
static rg_status mixture_key(cli_run_opts *o, const char *section,
                             const char *key, const char *val,
                             const char *where, char *err, size_t len)
{
    char names[2][RGRUN_NAME_MAX];
    int species = strncmp(section, "species", 7) == 0 &&
                  (section[7] == ' ' || section[7] == '\t' || !section[7]);
    int pair = strncmp(section, "pair", 4) == 0 &&
               (section[4] == ' ' || section[4] == '\t' || !section[4]);
    if (!species && !pair) {
        snprintf(err, len, "%sunknown section [%.100s]", where, section);
        return RG_ERR_PARAM;
    }
    if (section_names(section, species ? 1 : 2, names) != 0) {
        snprintf(err, len, "%s[%.100s]: need %s", where, section,
                 species ? "[species NAME]" : "[pair A B]");
        return RG_ERR_PARAM;
    }
    double x = 0.0;
    int word = species && (strcmp(key, "distribution") == 0 ||
                           strcmp(key, "mass_law") == 0);
    if (!word && rgms_number(key, val, &x) != 0) {
        snprintf(err, len, "%s[%.100s] %.40s: '%.100s' is not a number", where,
                 section, key, val);
        return RG_ERR_PARAM;
    }
    if (species) return species_key(o, names[0], section, key, val, where,
                                    err, len);
    return pair_key(o, names, section, key, x, where, err, len);
}

/* ---- one parameter: --species.NAME.KEY, --pair.A-B.KEY ---- */

/* The parts of a set option's name: 0 and prefix/name/key, or -1. */
static int set_parts(const char *opt, int *pair, char *name, size_t nlen,
                     char *key, size_t klen)
{
    size_t skip;
    if (strncmp(opt, "species.", 8) == 0) {
        *pair = 0;
        skip = 8;
    } else if (strncmp(opt, "pair.", 5) == 0) {
        *pair = 1;
        skip = 5;
    } else {
        return -1;
    }
    const char *dot = strrchr(opt, '.');
    if (!dot || dot < opt + skip + 1 || !dot[1]) return -1;
    size_t n = (size_t)(dot - opt) - skip, k = strlen(dot + 1);
    if (n >= nlen || k >= klen) return -1;
    memcpy(name, opt + skip, n);
    name[n] = '\0';
    memcpy(key, dot + 1, k + 1);
    return 0;
}

int cli_is_set_option(const char *name)
{
    int pair;
    char nm[2 * RGRUN_NAME_MAX + 2], key[16];
    return set_parts(name, &pair, nm, sizeof nm, key, sizeof key) == 0;
}

/* Record --opt=val (opt without "--"). */
static rg_status set_flag(cli_run_opts *o, const char *opt, const char *val,
                          char *err, size_t len)
{
    cli_set *q = &o->sets[o->nsets];
    if (o->nsets == CLI_MAX_SETS) {
        snprintf(err, len, "--%.100s: at most %d --species.NAME.KEY and "
                 "--pair.A-B.KEY options", opt, CLI_MAX_SETS);
        return RG_ERR_PARAM;
    }
    if (strlen(opt) >= sizeof q->opt ||
        set_parts(opt, &q->pair, q->name, sizeof q->name, q->key,
                  sizeof q->key) != 0) {
        snprintf(err, len, "--%.100s: need --species.NAME.KEY or "
                 "--pair.A-B.KEY", opt);
        return RG_ERR_PARAM;
    }
    static const char *skeys[] = {"fraction", "count", "diameter", "mass",
                                  "kappa"};
    static const char *pkeys[] = {"e", "beta", "mu"};
    int known = 0;
    for (size_t k = 0; !q->pair && k < 5; k++) known |= !strcmp(q->key, skeys[k]);
    for (size_t k = 0; q->pair && k < 3; k++) known |= !strcmp(q->key, pkeys[k]);
    if (!known) {
        snprintf(err, len, "--%.100s: unknown key '%s' (%s)", opt, q->key,
                 q->pair ? "e, beta, mu"
                         : "fraction, count, diameter, mass, kappa");
        return RG_ERR_PARAM;
    }
    if (rgms_number(q->key, val, &q->x) != 0) {
        snprintf(err, len, "--%.100s: '%.100s' is not a number", opt, val);
        return RG_ERR_PARAM;
    }
    if (strcmp(q->key, "count") == 0 &&
        (q->x != floor(q->x) || q->x < 1 || q->x > 1e8)) {
        snprintf(err, len, "--%.100s %.100s: need an integer 1 .. 1e8", opt,
                 val);
        return RG_ERR_PARAM;
    }
    for (int k = 0; k < o->nsets; k++)
        if (strcmp(o->sets[k].opt, opt) == 0) {
            snprintf(err, len, "--%.100s is given twice", opt);
            return RG_ERR_PARAM;
        }
    memcpy(q->opt, opt, strlen(opt) + 1); /* shorter: checked above */
    o->nsets++;
    return RG_OK;
}

/* The species of list named name, -1 if none. */
static int species_index(const cli_species *list, int n, const char *name)
{
    for (int a = 0; a < n; a++)
        if (strcmp(list[a].name, name) == 0) return a;
    return -1;
}

/* The --species.NAME.KEY values over list (a copy): a fraction given to
 * one species scales the others' so that they still add up to 1. */
static rg_status sets_species(const cli_run_opts *o, cli_species *list, int n,
                              char *err, size_t len)
{
    for (int k = 0; k < o->nsets; k++) {
        const cli_set *q = &o->sets[k];
        if (n == 0) {
            snprintf(err, len, "--%s: no species (give --species or "
                     "[species NAME] sections)", q->opt);
            return RG_ERR_PARAM;
        }
        if (q->pair) continue;
        int a = species_index(list, n, q->name);
        if (a < 0) {
            snprintf(err, len, "--%s: no species '%s'", q->opt, q->name);
            return RG_ERR_PARAM;
        }
        cli_species *sp = &list[a];
        if (strcmp(q->key, "diameter") == 0) sp->diameter = q->x;
        else if (strcmp(q->key, "mass") == 0) sp->mass = q->x;
        else if (strcmp(q->key, "kappa") == 0) sp->kappa = q->x;
        else if (strcmp(q->key, "count") == 0) {
            if (sp->count == 0) {
                snprintf(err, len, "--%s: the species are given by fractions "
                         "(use --species.%s.fraction)", q->opt, q->name);
                return RG_ERR_PARAM;
            }
            sp->count = (int)q->x;
        } else { /* fraction */
            if (sp->count > 0 || isnan(sp->fraction)) {
                snprintf(err, len, "--%s: the species are given by counts "
                         "(use --species.%s.count)", q->opt, q->name);
                return RG_ERR_PARAM;
            }
            if (!(q->x >= 0.0 && q->x <= 1.0)) {
                snprintf(err, len, "--%s: fraction %g is not in [0, 1]",
                         q->opt, q->x);
                return RG_ERR_PARAM;
            }
            double rest = 0.0;
            for (int b = 0; b < n; b++)
                if (b != a && !isnan(list[b].fraction)) rest += list[b].fraction;
            if (!(rest > 0.0) && q->x < 1.0) {
                snprintf(err, len, "--%s: the other species have no fraction "
                         "to give", q->opt);
                return RG_ERR_PARAM;
            }
            for (int b = 0; b < n; b++)
                if (b != a && !isnan(list[b].fraction) && rest > 0.0)
                    list[b].fraction *= (1.0 - q->x) / rest;
            sp->fraction = q->x;
        }
    }
    return RG_OK;
}

/* The --pair.A-B.KEY values over the table c (names checked). */
static rg_status sets_pairs(const cli_run_opts *o, rg_run_config *c,
                            char *err, size_t len)
{
    for (int k = 0; k < o->nsets; k++) {
        const cli_set *q = &o->sets[k];
        if (!q->pair) continue;
        /* A-B: the one cut at a '-' that names two species */
        int ia = -1, ib = -1, found = 0;
        for (const char *d = strchr(q->name, '-'); d; d = strchr(d + 1, '-')) {
            char a[2 * RGRUN_NAME_MAX + 2];
            size_t na = (size_t)(d - q->name);
            memcpy(a, q->name, na);
            a[na] = '\0';
            int x = -1, y = -1;
            for (int s = 0; s < c->nspecies; s++) {
                if (strcmp(c->species_name[s], a) == 0) x = s;
                if (strcmp(c->species_name[s], d + 1) == 0) y = s;
            }
            if (x >= 0 && y >= 0) {
                found++;
                ia = x;
                ib = y;
            }
        }
        if (found != 1) {
            snprintf(err, len, "--%s: '%s' %s", q->opt, q->name,
                     found ? "names more than one pair" :
                             "is not a pair A-B of the species");
            return RG_ERR_PARAM;
        }
        rg_contact *ct = &c->mix.pair[ia][ib];
        if (strcmp(q->key, "e") == 0) ct->e = q->x;
        else if (strcmp(q->key, "beta") == 0) ct->beta = q->x;
        else ct->mu = q->x;
        c->mix.pair[ib][ia] = *ct;
    }
    return RG_OK;
}

/* The run configuration's species table from --species or the file's
 * sections, the pairs' laws from the [pair] sections and the global e,
 * beta, mu; no species: the configuration of one species as before. */
static rg_status species_finish(cli_run_opts *o, char *err, size_t len)
{
    cli_species flag[RG_SPECIES_MAX];
    const cli_species *list = o->file_species;
    int n = o->nfile_species;
    if (o->species) {
        rg_status st = rgms_parse_species(o->species, flag, &n, err, len);
        if (st != RG_OK) return st;
        list = flag;
    }
    if (o->poly) {
        if (n > 0) {
            snprintf(err, len, "--poly is the distribution of the one "
                               "species: a mixture's species take theirs in "
                               "[species NAME] sections (distribution, "
                               "width, min, max)");
            return RG_ERR_PARAM;
        }
        rg_status st = rgms_parse_poly(o->poly, flag, err, len);
        if (st != RG_OK) return st;
        list = flag;
        n = 1;
    }
    return cli_species_apply(o, list, n, err, len);
}

/* --box LX,LY,LZ into box-x, box-y and box-z; with a box, N from phi or
 * phi from N, whichever was given (phi's default when neither was). */
static rg_status box_finish(cli_run_opts *o, char *err, size_t len)
{
    rg_params *p = &o->c.p;
    int gN = o->given[cli_find_spec("N") - specs];
    int gphi = o->given[cli_find_spec("phi") - specs];
    if (o->box) {
        double b[3];
        char tail;
        if (sscanf(o->box, "%lf,%lf,%lf%c", &b[0], &b[1], &b[2], &tail) != 3 ||
            !(b[0] > 0.0 && b[1] > 0.0 && b[2] > 0.0 && b[0] <= 1e6 &&
              b[1] <= 1e6 && b[2] <= 1e6)) {
            snprintf(err, len, "--box '%.200s': need three sides LX,LY,LZ, "
                     "each > 0 and <= 1e6 d", o->box);
            return RG_ERR_PARAM;
        }
        for (int k = 0; k < 3; k++) p->box[k] = b[k];
    }
    if (!rgs_box_given(p) || o->resume) return RG_OK;
    if (!(p->box[0] > 0.0 && p->box[1] > 0.0 && p->box[2] > 0.0)) {
        snprintf(err, len, "box-x, box-y and box-z: give all three sides (or "
                 "none, for a cube)");
        return RG_ERR_PARAM;
    }
    const double *b = p->box;
    if (gN && gphi) {
        snprintf(err, len, "--box with both --N and --phi: give one of them, "
                 "the other follows from the box");
        return RG_ERR_PARAM;
    }
    if (!gN) {
        if (p->mix) {
            snprintf(err, len, "--box with a mixture or a polydisperse gas: "
                     "give --N (phi follows from the spheres' volume)");
            return RG_ERR_PARAM;
        }
        double n = p->phi * b[0] * b[1] * b[2] / (M_PI / 6.0);
        if (!(n >= 1.5 && n <= 1e8)) {
            snprintf(err, len, "the box %g x %g x %g at phi = %g holds %.3g "
                     "spheres: need 2 <= N <= 1e8", b[0], b[1], b[2], p->phi,
                     n);
            return RG_ERR_PARAM;
        }
        p->N = (int)lround(n);
    }
    double phi = rgs_box_phi(p);
    if (!(phi > 0.0 && phi < 0.74)) {
        snprintf(err, len, "the box %g x %g x %g cannot hold N = %d spheres: "
                 "they would fill phi = %.4g of it (need < 0.74)", b[0], b[1],
                 b[2], p->N, phi);
        return RG_ERR_PARAM;
    }
    p->phi = phi;
    return RG_OK;
}

/* The [pair A B] sections over the table of n species in c. */
static rg_status pair_sections(const cli_run_opts *o, rg_run_config *c, int n,
                               char *err, size_t len)
{
    for (int k = 0; k < o->npairs; k++) {
        const cli_pair *q = &o->pairs[k];
        int ia = -1, ib = -1;
        for (int a = 0; a < n; a++) {
            if (strcmp(c->species_name[a], q->a) == 0) ia = a;
            if (strcmp(c->species_name[a], q->b) == 0) ib = a;
        }
        if (ia < 0 || ib < 0) {
            snprintf(err, len, "[pair %s %s]: no species '%s'", q->a, q->b,
                     ia < 0 ? q->a : q->b);
            return RG_ERR_PARAM;
        }
        rg_contact *ct = &c->mix.pair[ia][ib];
        if (!isnan(q->e)) ct->e = q->e;
        if (!isnan(q->beta)) ct->beta = q->beta;
        if (!isnan(q->mu)) ct->mu = q->mu;
        c->mix.pair[ib][ia] = *ct;
    }
    return RG_OK;
}

rg_status cli_species_apply(cli_run_opts *o, const cli_species *given, int n,
                            char *err, size_t len)
{
    rg_run_config *c = &o->c;
    c->nspecies = 0;
    c->p.mix = NULL;
    cli_species list[RG_SPECIES_MAX];
    if (n > RG_SPECIES_MAX) n = RG_SPECIES_MAX;
    if (n > 0) memcpy(list, given, (size_t)n * sizeof *list);
    rg_status sst = sets_species(o, list, n, err, len);
    if (sst != RG_OK) return sst;
    if (n == 0) {
        if (o->npairs > 0) {
            snprintf(err, len, "[pair %s %s] without [species] sections",
                     o->pairs[0].a, o->pairs[0].b);
            return RG_ERR_PARAM;
        }
        return RG_OK;
    }
    const cli_spec *spN = cli_find_spec("N");
    sst = rgms_apply(c, list, n, o->given[spN - specs], err, len);
    if (sst != RG_OK) return sst;
    if (pair_sections(o, c, n, err, len) != RG_OK) {
        c->nspecies = 0;
        c->p.mix = NULL;
        return RG_ERR_PARAM;
    }
    return sets_pairs(o, c, err, len);
}

/* ------------------------------------------------------------------ */
/* config files                                                        */

typedef struct {
    cli_run_opts *o;
    const char *file;
    int failed;
    char *err;
    size_t len;
} ini_ctx;

static int config_handler(void *user, const char *section, const char *name,
                          const char *value)
{
    ini_ctx *ctx = user;
    char where[4200];
    snprintf(where, sizeof where, "%.4000s: ", ctx->file);
    if (ctx->failed) return 0;
    if (strncmp(section, "species", 7) == 0 || strncmp(section, "pair", 4) == 0) {
        if (mixture_key(ctx->o, section, name, value, where, ctx->err,
                        ctx->len) != RG_OK) {
            ctx->failed = 1;
            return 0;
        }
        return 1;
    }
    if (section[0] != '\0' && strcmp(section, "run") != 0) {
        snprintf(ctx->err, ctx->len,
                 "%sunknown section [%.100s] (only [run], [species NAME] and "
                 "[pair A B] are read)",
                 where, section);
        ctx->failed = 1;
        return 0;
    }
    const cli_spec *sp = cli_find_spec(name);
    if (!sp) {
        snprintf(ctx->err, ctx->len,
                 "%sunknown key '%.100s' (see roughgas run --help)", where,
                 name);
        ctx->failed = 1;
        return 0;
    }
    if (!sp->ini) {
        snprintf(ctx->err, ctx->len,
                 "%s%s is a command-line option only, not a config key", where,
                 sp->name);
        ctx->failed = 1;
        return 0;
    }
    if (sp->type == CLI_STRING) {
        /* string values must outlive the parser */
        char *keep = ctx->o->strings[sp - specs];
        snprintf(keep, CLI_MAX_STRING, "%s", value);
        value = keep;
    }
    if (set_option(ctx->o, sp, value, where, ctx->err, ctx->len) != RG_OK) {
        ctx->failed = 1;
        return 0;
    }
    return 1;
}

rg_status cli_run_ini(const char *text, const char *name, cli_run_opts *o,
                      char *err, size_t len)
{
    ini_ctx ctx = {o, name, 0, err, len};
    int rc = ini_parse_string(text, config_handler, &ctx);
    if (ctx.failed) return RG_ERR_PARAM;
    if (rc != 0) {
        snprintf(err, len, "%.4000s:%d: malformed line", name, rc);
        return RG_ERR_FORMAT;
    }
    return RG_OK;
}

/* ------------------------------------------------------------------ */
/* the command line                                                    */

/* The option named by arg ("--name" or "--name=value"); NULL with a
 * message. */
static const cli_spec *flag_spec(const char *arg, const char **eq, char *err,
                                 size_t len)
{
    char name[64];
    *eq = strchr(arg + 2, '=');
    size_t nlen = *eq ? (size_t)(*eq - arg - 2) : strlen(arg + 2);
    if (nlen >= sizeof name) nlen = sizeof name - 1;
    memcpy(name, arg + 2, nlen);
    name[nlen] = '\0';
    const cli_spec *sp = cli_find_spec(name);
    if (!sp)
        snprintf(err, len, "unknown option '--%s' (see roughgas run --help)",
                 name);
    return sp;
}

/* "--species.NAME.KEY[=V]" or "--pair.A-B.KEY[=V]" */
static int is_set_arg(const char *arg)
{
    return strncmp(arg, "--species.", 10) == 0 ||
           strncmp(arg, "--pair.", 7) == 0;
}

static int takes_next(const cli_spec *sp, int a, int argc, char **argv)
{
    return !(sp->type == CLI_BOOL && (a + 1 >= argc || argv[a + 1][0] == '-'));
}

/* The parser; session_only: see check_ranges. */
static rg_status parse(int argc, char **argv, cli_run_opts *o,
                       int session_only, char *err, size_t len)
{
    cli_run_defaults(o);
    /* first pass: --help, unknown options, the config file */
    for (int a = 0; a < argc; a++) {
        const char *arg = argv[a];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            o->help = 1;
            return RG_OK;
        }
        if (arg[0] == '-' && arg[1] == '-' && is_set_arg(arg)) {
            if (!strchr(arg, '=')) a++; /* its value */
            continue;
        }
        if (arg[0] == '-' && arg[1] == '-') {
            const char *eq;
            const cli_spec *sp = flag_spec(arg, &eq, err, len);
            if (!sp) return RG_ERR_PARAM;
            if (!eq && takes_next(sp, a, argc, argv)) a++; /* its value */
            continue;
        }
        if (arg[0] == '-' && arg[1] != '\0') {
            snprintf(err, len, "unknown option '%.100s' (see roughgas run --help)",
                     arg);
            return RG_ERR_PARAM;
        }
        if (o->config) {
            snprintf(err, len,
                     "unexpected argument '%.200s' (one config file at most)",
                     arg);
            return RG_ERR_PARAM;
        }
        o->config = arg;
    }
    if (o->config) {
        char *text = NULL, why[4400];
        size_t n;
        rg_status st = rgd_read(o->config, 1 << 20, &text, &n, why, sizeof why);
        if (st != RG_OK) {
            snprintf(err, len, "config file: %s", why);
            return st;
        }
        if (memchr(text, '\0', n)) {
            snprintf(err, len, "config file %.4000s is not text (a NUL byte)",
                     o->config);
            free(text);
            return RG_ERR_FORMAT;
        }
        st = cli_run_ini(text, o->config, o, err, len);
        free(text);
        if (st != RG_OK) return st;
    }
    for (int a = 0; a < argc; a++) {
        const char *arg = argv[a];
        if (!(arg[0] == '-' && arg[1] == '-')) continue; /* the config file */
        if (is_set_arg(arg)) {
            char name[128];
            const char *e = strchr(arg, '=');
            size_t nl = e ? (size_t)(e - arg - 2) : strlen(arg + 2);
            if (nl >= sizeof name) nl = sizeof name - 1;
            memcpy(name, arg + 2, nl);
            name[nl] = '\0';
            const char *v = e ? e + 1 : a + 1 < argc ? argv[++a] : NULL;
            if (!v) {
                snprintf(err, len, "option '--%s' needs a value", name);
                return RG_ERR_PARAM;
            }
            rg_status sst = set_flag(o, name, v, err, len);
            if (sst != RG_OK) return sst;
            continue;
        }
        const char *eq, *val;
        const cli_spec *sp = flag_spec(arg, &eq, err, len);
        if (!sp) return RG_ERR_PARAM;
        if (eq)
            val = eq + 1;
        else if (!takes_next(sp, a, argc, argv))
            val = "1"; /* a bare switch */
        else if (a + 1 < argc)
            val = argv[++a];
        else {
            char help[600];
            cli_spec_help(sp, help, sizeof help);
            snprintf(err, len, "option '--%s' needs a value (%s)", sp->name,
                     help);
            return RG_ERR_PARAM;
        }
        rg_status st = set_option(o, sp, val, "--", err, len);
        if (st != RG_OK) return st;
    }
    if (o->resume && o->nsets > 0) {
        snprintf(err, len, "--%s is a new-run option: --resume takes the "
                 "species table from the checkpoint", o->sets[0].opt);
        return RG_ERR_PARAM;
    }
    rg_status st = species_finish(o, err, len);
    if (st == RG_OK) st = box_finish(o, err, len);
    if (st != RG_OK) return st;
    return check_ranges(o, session_only, err, len);
}

rg_status cli_opts_parse(int argc, char **argv, cli_run_opts *o, char *err,
                         size_t len)
{
    return parse(argc, argv, o, 0, err, len);
}

rg_status cli_opts_parse_point(int argc, char **argv, cli_run_opts *o,
                               char *err, size_t len)
{
    return parse(argc, argv, o, 1, err, len);
}

void cli_format_value(const cli_spec *sp, const cli_run_opts *o, char *buf,
                      size_t len)
{
    const char *base = (const char *)o + sp->offset;
    if (sp->param) {
        rg_param_format(sp->param, &o->c, buf, len);
    } else if (sp->type == CLI_STRING) {
        const char *s = *(const char *const *)base;
        snprintf(buf, len, "%s", s ? s : "(none)");
    } else {
        rg_param_number_text(get_number(sp, o), buf, len);
    }
}

int cli_same_value(const cli_spec *sp, const cli_run_opts *a,
                   const cli_run_opts *b)
{
    if (sp->param) return rg_param_same(sp->param, &a->c, &b->c);
    if (sp->type != CLI_STRING) return get_number(sp, a) == get_number(sp, b);
    const char *s = *(const char *const *)((const char *)a + sp->offset);
    const char *t = *(const char *const *)((const char *)b + sp->offset);
    return (!s && !t) || (s && t && strcmp(s, t) == 0);
}

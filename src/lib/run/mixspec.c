/*
 * mixspec.c - species tables from what a user states (mixspec.h): the
 * texts of --species and --poly, and the table of a run configuration.
 */
#include "mixspec.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A finite number and nothing after it (as the command line reads one);
 * 0 or -1. errno is left as the caller had it. */
static int parse_double(const char *s, double *out)
{
    char *end;
    int saved = errno;
    errno = 0;
    double x = strtod(s, &end);
    int range = errno == ERANGE;
    errno = saved;
    if (end == s || *end != '\0' || range || !isfinite(x)) return -1;
    *out = x;
    return 0;
}

void rgms_blank(rgms_species *sp, const char *name)
{
    memset(sp, 0, sizeof *sp);
    snprintf(sp->name, sizeof sp->name, "%s", name);
    sp->fraction = sp->diameter = sp->mass = sp->kappa = (double)NAN;
}

/* A number of a species or pair key ("inf" for mu); 0 or -1. */
int rgms_number(const char *key, const char *val, double *x)
{
    if (strcmp(key, "mu") == 0 &&
        (strcmp(val, "inf") == 0 || strcmp(val, "infinity") == 0)) {
        *x = HUGE_VAL;
        return 0;
    }
    return parse_double(val, x) != 0 || !isfinite(*x) ? -1 : 0;
}

/* RG_DIST_* of a distribution's name, -1 if none */
int rgms_dist_word(const char *w)
{
    return strcmp(w, "uniform") == 0     ? RG_DIST_UNIFORM
           : strcmp(w, "lognormal") == 0 ? RG_DIST_LOGNORMAL
           : strcmp(w, "none") == 0      ? RG_DIST_NONE
                                         : -1;
}

/* --poly KIND:ARGS, the one species "poly" of fraction 1 */
rg_status rgms_parse_poly(const char *text, rgms_species *sp, char *err,
                           size_t len)
{
    char item[256], *field[5];
    int nf = 0;
    if (strlen(text) >= sizeof item) {
        snprintf(err, len, "--poly: overlong '%.60s...'", text);
        return RG_ERR_PARAM;
    }
    snprintf(item, sizeof item, "%s", text);
    for (char *q = item;; q++) {
        if (nf < 5) field[nf] = q;
        nf++;
        q = strchr(q, ':');
        if (!q) break;
        *q = '\0';
    }
    rgms_blank(sp, "poly");
    sp->fraction = 1.0;
    int kind = nf <= 5 ? rgms_dist_word(field[0]) : -1;
    double x[4] = {0, 0, 0, 0};
    for (int k = 1; k < nf && k < 5; k++)
        if (rgms_number("x", field[k], &x[k - 1]) != 0 || !(x[k - 1] > 0.0)) {
            snprintf(err, len, "--poly %.200s: '%.60s' is not a number > 0",
                     text, field[k]);
            return RG_ERR_PARAM;
        }
    if (kind == RG_DIST_LOGNORMAL && (nf == 2 || nf == 4)) {
        sp->width = x[0];
        if (nf == 4) sp->dmin = x[1], sp->dmax = x[2];
    } else if (kind == RG_DIST_UNIFORM && nf == 2) {
        sp->width = x[0];
    } else if (kind == RG_DIST_UNIFORM && nf == 3) {
        sp->dmin = x[0], sp->dmax = x[1];
    } else {
        snprintf(err, len, "--poly: '%.200s' is not lognormal:WIDTH[:MIN:MAX], "
                           "uniform:WIDTH or uniform:MIN:MAX",
                 text);
        return RG_ERR_PARAM;
    }
    sp->dist = kind;
    return RG_OK;
}

/* --species NAME:FRACTION[:DIAMETER[:MASS[:KAPPA]]],... into list. */
rg_status rgms_parse_species(const char *text, rgms_species *list, int *n,
                              char *err, size_t len)
{
    *n = 0;
    const char *p = text;
    for (;;) {
        /* ',' or '/' between species ('/' inside a sweep's comma list) */
        const char *end = strpbrk(p, ",/");
        size_t l = end ? (size_t)(end - p) : strlen(p);
        char item[256];
        if (l == 0 || l >= sizeof item) {
            snprintf(err, len, "--species: an empty or overlong entry in "
                               "'%.200s' (NAME:FRACTION[:DIAMETER[:MASS[:KAPPA]]],...)",
                     text);
            return RG_ERR_PARAM;
        }
        if (*n == RG_SPECIES_MAX) {
            snprintf(err, len, "--species: at most %d species", RG_SPECIES_MAX);
            return RG_ERR_PARAM;
        }
        memcpy(item, p, l);
        item[l] = '\0';
        char *field[6];
        int nf = 0;
        for (char *q = item;; q++) {
            if (nf < 6) field[nf] = q;
            nf++;
            q = strchr(q, ':');
            if (!q) break;
            *q = '\0';
        }
        if (nf < 2 || nf > 5 || field[0][0] == '\0' ||
            strlen(field[0]) >= RGRUN_NAME_MAX) {
            snprintf(err, len, "--species: '%.200s' is not "
                               "NAME:FRACTION[:DIAMETER[:MASS[:KAPPA]]]",
                     p);
            return RG_ERR_PARAM;
        }
        rgms_species *sp = &list[(*n)++];
        rgms_blank(sp, field[0]);
        double *dst[4] = {&sp->fraction, &sp->diameter, &sp->mass, &sp->kappa};
        for (int k = 1; k < nf; k++)
            if (rgms_number("x", field[k], dst[k - 1]) != 0) {
                snprintf(err, len, "--species %s: '%.100s' is not a number",
                         sp->name, field[k]);
                return RG_ERR_PARAM;
            }
        if (!end) break;
        p = end + 1;
    }
    return RG_OK;
}

rg_status rgms_set(rgms_species *sp, const char *key, const char *text,
                   char *err, size_t len)
{
    if (strcmp(key, "distribution") == 0) {
        int d = rgms_dist_word(text);
        if (d < 0) {
            snprintf(err, len, "distribution = %.100s: need uniform, "
                               "lognormal or none",
                     text);
            return RG_ERR_PARAM;
        }
        sp->dist = d;
        return RG_OK;
    }
    if (strcmp(key, "mass_law") == 0) {
        int m = strcmp(text, "volume") == 0  ? RG_MASS_VOLUME
                : strcmp(text, "equal") == 0 ? RG_MASS_EQUAL
                                             : -1;
        if (m < 0) {
            snprintf(err, len, "mass_law = %.100s: need volume (m ~ d^3) "
                               "or equal",
                     text);
            return RG_ERR_PARAM;
        }
        sp->mass_law = m;
        return RG_OK;
    }
    static const char *const keys[] = {"fraction", "diameter", "mass",
                                       "kappa", "width", "min", "max",
                                       "count"};
    size_t k = 0;
    while (k < sizeof keys / sizeof keys[0] && strcmp(key, keys[k]) != 0) k++;
    if (k == sizeof keys / sizeof keys[0]) {
        snprintf(err, len, "unknown key '%.40s' (fraction or count, "
                           "diameter, mass, kappa, distribution, width, min, "
                           "max, mass_law)",
                 key);
        return RG_ERR_PARAM;
    }
    double x;
    if (rgms_number(key, text, &x) != 0) {
        snprintf(err, len, "%s: '%.100s' is not a number", key, text);
        return RG_ERR_PARAM;
    }
    if (k >= 4 && k <= 6 && !(x > 0.0)) {
        snprintf(err, len, "%s = %.100s: need > 0", key, text);
        return RG_ERR_PARAM;
    }
    if (k == 7 && (x != floor(x) || x < 1 || x > 1e8)) {
        snprintf(err, len, "count = %.100s: need an integer 1 .. 1e8", text);
        return RG_ERR_PARAM;
    }
    double *dst[] = {&sp->fraction, &sp->diameter, &sp->mass, &sp->kappa,
                     &sp->width, &sp->dmin, &sp->dmax};
    if (k == 7) sp->count = (int)x;
    else *dst[k] = x;
    return RG_OK;
}

/* A species' distribution from its keys into sp (diameter set: the mean);
 * RG_OK or RG_ERR_PARAM naming the problem. */
static rg_status species_dist(const rgms_species *s, rg_species *sp,
                              int diameter_given, char *err, size_t len)
{
    sp->mass_law = s->mass_law;
    if (s->dist == RG_DIST_NONE) {
        if (s->width > 0.0 || s->dmin > 0.0 || s->dmax > 0.0) {
            snprintf(err, len, "species '%s': width, min and max need a "
                               "distribution (uniform or lognormal)",
                     s->name);
            return RG_ERR_PARAM;
        }
        return RG_OK;
    }
    sp->dist = s->dist;
    if (s->dist == RG_DIST_UNIFORM && !(s->width > 0.0)) {
        /* uniform on [min, max]: its mean and relative width */
        if (!(s->dmin > 0.0 && s->dmax > s->dmin)) {
            snprintf(err, len, "species '%s': a uniform distribution needs "
                               "a width, or 0 < min < max (given %g, %g)",
                     s->name, s->dmin, s->dmax);
            return RG_ERR_PARAM;
        }
        double mean = 0.5 * (s->dmin + s->dmax);
        if (diameter_given && sp->diameter != mean) {
            snprintf(err, len, "species '%s': diameter %g is not the mean %g "
                               "of min and max",
                     s->name, sp->diameter, mean);
            return RG_ERR_PARAM;
        }
        sp->diameter = mean;
        sp->width = (s->dmax - s->dmin) / (2.0 * sqrt(3.0) * mean);
        return RG_OK;
    }
    if (!(s->width > 0.0)) {
        snprintf(err, len, "species '%s': the %s distribution needs a width "
                           "(std / mean)",
                 s->name, s->dist == RG_DIST_UNIFORM ? "uniform" : "lognormal");
        return RG_ERR_PARAM;
    }
    sp->width = s->width;
    sp->dmin = s->dmin;
    sp->dmax = s->dmax;
    return RG_OK;
}

rg_status rgms_apply(rg_run_config *c, const rgms_species *list, int n,
                     int N_given, char *err, size_t len)
{
    c->nspecies = 0;
    c->p.mix = NULL;
    if (n > RG_SPECIES_MAX) n = RG_SPECIES_MAX;
    if (n <= 0) return RG_OK;
    rgs_mixture_init(&c->mix, n, &c->p);
    int ncount = 0;
    long total = 0;
    double fsum = 0.0;
    for (int a = 0; a < n; a++) {
        const rgms_species *s = &list[a];
        for (int b = 0; b < a; b++)
            if (strcmp(list[b].name, s->name) == 0) {
                snprintf(err, len, "species '%s' is given twice", s->name);
                return RG_ERR_PARAM;
            }
        _Static_assert(sizeof c->species_name[a] == sizeof s->name, "names");
        memcpy(c->species_name[a], s->name, sizeof s->name);
        rg_species *sp = &c->mix.sp[a];
        sp->diameter = isnan(s->diameter) ? 1.0 : s->diameter;
        if (species_dist(s, sp, !isnan(s->diameter), err, len) != RG_OK)
            return RG_ERR_PARAM;
        if (a == 0 && sp->diameter != 1.0 && !s->own_sizes) {
            snprintf(err, len,
                     "species '%s': the first species' %sdiameter is the "
                     "length unit, 1 (given %g): divide every diameter by it",
                     s->name, sp->dist != RG_DIST_NONE ? "mean " : "",
                     sp->diameter);
            return RG_ERR_PARAM;
        }
        sp->mass = isnan(s->mass) ? sp->diameter * sp->diameter * sp->diameter
                                  : s->mass;
        if (!isnan(s->kappa)) sp->kappa = s->kappa;
        if (s->count > 0 && !isnan(s->fraction)) {
            snprintf(err, len, "species '%s': a fraction or a count, not both",
                     s->name);
            return RG_ERR_PARAM;
        }
        if (s->count > 0) {
            ncount++;
            total += s->count;
            sp->count = s->count;
            sp->fraction = 0.0;
        } else if (isnan(s->fraction)) {
            snprintf(err, len, "species '%s': no fraction (or count) given",
                     s->name);
            return RG_ERR_PARAM;
        } else {
            if (!(s->fraction >= 0.0 && s->fraction <= 1.0)) {
                snprintf(err, len, "species '%s': fraction %g is not in [0, 1]",
                         s->name, s->fraction);
                return RG_ERR_PARAM;
            }
            sp->count = 0;
            sp->fraction = s->fraction;
            fsum += s->fraction;
        }
    }
    if (ncount != 0 && ncount != n) {
        snprintf(err, len, "species: counts for every species or fractions for "
                           "every species, not both");
        return RG_ERR_PARAM;
    }
    if (ncount) {
        if (N_given && total != c->p.N) {
            snprintf(err, len, "the species' counts add up to %ld, --N says %d",
                     total, c->p.N);
            return RG_ERR_PARAM;
        }
        if (total > 100000000) {
            snprintf(err, len, "the species' counts add up to %ld (at most 1e8)",
                     total);
            return RG_ERR_PARAM;
        }
        c->p.N = (int)total;
    } else if (!(fabs(fsum - 1.0) <= 1e-9)) {
        snprintf(err, len, "the species' fractions add up to %.12g, not 1", fsum);
        return RG_ERR_PARAM;
    }
    c->nspecies = n;
    c->p.mix = &c->mix;
    return RG_OK;
}

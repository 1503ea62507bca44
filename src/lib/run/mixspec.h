/*
 * mixspec.h - a run's species table as its user states it (prefix rgms_):
 * the text of --species and --poly, and the table of a run configuration
 * (rg_run_config's nspecies, mix and species names) made from a list of
 * stated species.
 *
 * A stated species leaves out what it does not give (NAN, or 0 for the
 * distribution's keys); rgms_apply fills it in as documented for
 * `roughgas run`: diameter 1, mass diameter^3, kappa the run's, and checks
 * that the list adds up (fractions to 1, or counts for every species; the
 * first species' (mean) diameter is the length unit, 1). The command line,
 * config files and the C API (capi.h) all build their tables here.
 */
#ifndef RG_MIXSPEC_H
#define RG_MIXSPEC_H

#include <stddef.h>

#include "runtypes.h"
#include "status.h"

/* A species as the config file, --species or a caller states it. */
typedef struct {
    char name[RGRUN_NAME_MAX];
    int count;       /* particles; 0: from the fraction */
    double fraction; /* number fraction; NAN: not given */
    double diameter; /* NAN: not given (1) */
    double mass;     /* NAN: not given (diameter^3) */
    double kappa;    /* NAN: not given (the run's kappa) */
    /* polydispersity (0 where not given): the distribution (RG_DIST_*),
     * its relative width, its cut or (uniform, without width) its range,
     * the mass law (RG_MASS_*); own_sizes: the particles bring their own
     * (an XYZ file's), the diameter is their mean */
    int dist;
    double width, dmin, dmax;
    int mass_law, own_sizes;
} rgms_species;

/* A species named name with nothing stated. */
void rgms_blank(rgms_species *sp, const char *name);

/* A number of a species or pair key: finite, or "inf"/"infinity" for key
 * "mu"; 0, or -1 when text is not one. */
int rgms_number(const char *key, const char *text, double *x);

/* RG_DIST_* of "uniform", "lognormal", "none"; -1 for another word. */
int rgms_dist_word(const char *w);

/* One key of a species as a [species NAME] section states it: fraction or
 * count, diameter, mass, kappa (numbers), distribution (uniform,
 * lognormal, none), width, min, max (numbers > 0), mass_law (volume,
 * equal). RG_ERR_PARAM with a message "KEY = TEXT: need ..." (no name of
 * the species: the caller says where). */
rg_status rgms_set(rgms_species *sp, const char *key, const char *text,
                   char *err, size_t len);

/* --species NAME:FRACTION[:DIAMETER[:MASS[:KAPPA]]], species separated by
 * ',' or '/', into list[RG_SPECIES_MAX] (*n of them). */
rg_status rgms_parse_species(const char *text, rgms_species *list, int *n,
                             char *err, size_t len);

/* --poly lognormal:WIDTH[:MIN:MAX], uniform:WIDTH or uniform:MIN:MAX: the
 * one species "poly" of fraction 1. */
rg_status rgms_parse_poly(const char *text, rgms_species *sp, char *err,
                          size_t len);

/* c's species table from the n stated species (n 0: one species, p.mix
 * NULL), each pair's law from c->p's e, beta and mu; with counts c->p.N
 * becomes their sum, which N_given (1: c->p.N was stated) requires to be
 * c->p.N already. RG_ERR_PARAM with a message for a list that does not add
 * up (c's table is then unset). */
rg_status rgms_apply(rg_run_config *c, const rgms_species *list, int n,
                     int N_given, char *err, size_t len);

#endif

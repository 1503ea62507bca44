/*
 * run_walls.h - what the run's outputs take from a walled or driven gas's
 * measurement (run_walls.c, prefix rgrw_): its part of summary.json, its
 * profile_y.tsv and its profiles.
 */
#ifndef RG_RUN_WALLS_H
#define RG_RUN_WALLS_H

#include <stddef.h>
#include <stdio.h>

#include "run.h"
#include "status.h"
#include "yprofile.h"

/* ",\n  \"walls\": {...}" (with walls), then energy_input and its parts
 * (walls or driving); nothing otherwise. */
void rgrw_summary(FILE *f, const rg_run *r);

/* profile_y.tsv in dir, written under a temporary name and renamed (RG_OK
 * without walls). */
rg_status rgrw_profile(const char *dir, const rg_run *r, char *err, size_t len);

/* The profiles across the gas (NULL without walls). */
const rgyp *rgrw_profiles(const rg_run *r);

#endif

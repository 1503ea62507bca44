/*
 * xyzwrite.c - extended XYZ files and the snapshot directory (see
 * xyzwrite.h).
 */
#include "xyzwrite.h"

#include <math.h>

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "durable.h"

rg_status rgxw_frame_write(const char *dir, const char *name, const rgxw_frame *x,
                    char *err, size_t len)
{
    return rgxw_frame_write_extra(dir, name, x, NULL, err, len);
}

rg_status rgxw_frame_write_extra(const char *dir, const char *name,
                                 const rgxw_frame *x, const char *extra,
                                 char *err, size_t len)
{
    rgd_file a;
    rg_status st = rgd_open(&a, dir, name, err, len);
    if (st != RG_OK) return st;
    const double *b = x->box;
    int with_mass = 0;
    /* a mass column unless every mass is 1 and every diameter 1 (--from
     * takes d^3 without the column, so unit masses of other sizes need it) */
    for (int k = 0; k < x->nspecies; k++)
        with_mass |= x->mass[k] != 1.0 || x->diameter[k] != 1.0;
    if (x->nspecies > 0 && x->mass_of) with_mass = 1;
    fprintf(a.f, "%d\n", x->N);
    fprintf(a.f,
            "Lattice=\"%.17g 0 0 0 %.17g 0 0 0 %.17g\" Origin=\"%.17g %.17g "
            "%.17g\" Properties=type:S:1:pos:R:3:velo:R:3:omega:R:3:"
            "radius:R:1%s:momenta:R:3 pbc=\"T %s T\" Time=%.17g shear=%.17g "
            "shear_offset=%.17g e=%.17g beta=%.17g kappa=%.17g ",
            b[0], b[1], b[2], -0.5 * b[0], -0.5 * b[1], -0.5 * b[2],
            with_mass ? ":masses:R:1" : "", x->walled ? "F" : "T", x->time,
            x->shear, x->shear_offset,
            x->e, x->beta, x->kappa);
    /* constant beta (mu = inf) has no mu key: rgx_parse reads none as
     * constant beta, as in files written without friction */
    if (isfinite(x->mu)) fprintf(a.f, "mu=%.17g ", x->mu);
    if (extra && extra[0]) fprintf(a.f, "%s ", extra);
    fprintf(a.f, "N=%d\n", x->N);
    const rg_vec3 *r = x->r, *v = x->v, *w = x->w;
    for (int i = 0; x->nspecies > 0 && i < x->N; i++) {
        int k = x->species[i];
        double m = x->mass_of ? x->mass_of[i] : x->mass[k];
        fprintf(a.f,
                "%s %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g "
                "%.17g",
                x->name[k], r[i].x, r[i].y, r[i].z, v[i].x, v[i].y, v[i].z,
                w[i].x, w[i].y, w[i].z,
                0.5 * (x->diameter_of ? x->diameter_of[i] : x->diameter[k]));
        if (with_mass) fprintf(a.f, " %.17g", m);
        fprintf(a.f, " %.17g %.17g %.17g\n", m * v[i].x, m * v[i].y,
                m * v[i].z);
    }
    for (int i = 0; x->nspecies == 0 && i < x->N; i++)
        fprintf(a.f,
                "S %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g 0.5 "
                "%.17g %.17g %.17g\n",
                r[i].x, r[i].y, r[i].z, v[i].x, v[i].y, v[i].z, w[i].x,
                w[i].y, w[i].z, v[i].x, v[i].y, v[i].z);
    return rgd_commit(&a, err, len);
}

rg_status rgxw_snapshot_dir(const char *dir, int clear, char *path, size_t plen,
                       char *err, size_t len)
{
    int n = snprintf(path, plen, "%s/%s", dir, RGXW_SNAPSHOTS);
    if (n < 0 || (size_t)n >= plen) {
        snprintf(err, len, "output path too long: %s/%s", dir, RGXW_SNAPSHOTS);
        return RG_ERR_IO;
    }
    struct stat sb;
    if (mkdir(path, 0777) != 0 &&
        (errno != EEXIST || stat(path, &sb) != 0 || !S_ISDIR(sb.st_mode))) {
        snprintf(err, len, "cannot create the snapshot directory %s: %s",
                 path, errno == EEXIST ? "it exists and is not a directory"
                                       : strerror(errno));
        return RG_ERR_IO;
    }
    DIR *d = opendir(path);
    if (!d) {
        snprintf(err, len, "cannot read %s: %s", path, strerror(errno));
        return RG_ERR_IO;
    }
    struct dirent *e;
    int bad = 0;
    while (!bad && (e = readdir(d)) != NULL) {
        size_t k = strlen(e->d_name);
        /* a snapshot (clear), or the temporary file of a writer that was
           killed (durable.h names them .snap-*.tmp) */
        int snap = clear && strncmp(e->d_name, "snap-", 5) == 0 && k >= 9 &&
                   strcmp(e->d_name + k - 4, ".xyz") == 0;
        int stale = strncmp(e->d_name, ".snap-", 6) == 0 && k >= 10 &&
                    strcmp(e->d_name + k - 4, ".tmp") == 0;
        if (!snap && !stale) continue;
        char f[4400];
        snprintf(f, sizeof f, "%s/%s", path, e->d_name);
        if (unlink(f) != 0 && errno != ENOENT) {
            snprintf(err, len, "cannot remove the old snapshot %s: %s", f,
                     strerror(errno));
            bad = 1;
        }
    }
    closedir(d);
    return bad ? RG_ERR_IO : RG_OK;
}

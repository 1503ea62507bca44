/*
 * h5md.h - a run's trajectory as one H5MD 1.1 file (prefix rgh5_), HDF5
 * for molecular data (https://www.nongnu.org/h5md/), as VMD's, MDAnalysis'
 * and h5py's readers take it; read back as the configurations xyzread.h
 * gives.
 *
 * Layout (docs/formats.md, "Trajectory"):
 *   h5md                      version [1, 1]; author (name), creator (name,
 *                             version)
 *   particles/all/box         dimension 3, boundary ("periodic" x 3, or
 *                             "none" in y between walls), edges [3]:
 *                             the sides LX, LY, LZ
 *   particles/all/position    step [F] (binary collisions), time [F], value
 *                             [F][N][3] (velocity, spin alike; step and time
 *                             one pair of datasets, hard-linked)
 *   particles/all/species     [N] int; attribute names (the species' names)
 *   particles/all/diameter, mass        [N] double
 *   observables/lees_edwards_offset     step, time, value [F]: the shear
 *                             offset delta of each frame
 *   parameters/roughgas       one double attribute per run parameter; with
 *                             walls also floor_y, ceiling_y
 * The frame-sized datasets are chunked (one frame, at most 2^16 particles,
 * a chunk) and compressed (shuffle and deflate).
 *
 * Invariant: after rgh5_append returns RG_OK, the file on disk (flushed)
 * holds every frame appended, each dataset the same number F of them; a
 * writer killed while appending may leave one more frame in some datasets,
 * which rgh5_open(..., keep) trims away with any frame past keep.
 *
 * HDF5's own error printing is switched off inside these calls: a failure
 * is an rg_status and one line, as everywhere in the library.
 */
#ifndef RG_H5MD_H
#define RG_H5MD_H

#include <stddef.h>
#include <stdint.h>

#include "status.h"
#include "xyzread.h"
#include "xyzwrite.h"

#define RGH5_PARAMS_MAX 64 /* run parameters stored as attributes */

/* What is fixed over a run, written once when the file is created. */
typedef struct {
    const char *creator_version; /* the program's version */
    const char *author;          /* h5md/author's name; NULL: "unknown" */
    int nparam;                  /* run parameters, at most RGH5_PARAMS_MAX */
    const char *param_name[RGH5_PARAMS_MAX];
    double param_value[RGH5_PARAMS_MAX];
    int walled;                  /* 1: walls normal to y */
    double floor_y, ceiling_y;   /* with walls: their public y (at rest) */
} rgh5_info;

typedef struct rgh5 rgh5; /* an open trajectory, written or read */

/* Open path for appending frames of N particles. fresh: create it (it must
 * not exist), its layout from info and the particles of first (species,
 * diameters, masses, box sides); no frame is written. Else: open the
 * existing file of the same run (creator roughgas, N first->N), which must
 * hold at least keep frames, and trim it back to keep (the frames a
 * checkpoint has seen). RG_ERR_IO with a line naming the file. */
rg_status rgh5_open(const char *path, const rgxw_frame *first,
                    const rgh5_info *info, int fresh, size_t keep, rgh5 **out,
                    char *err, size_t len);
/* Append one frame (positions, velocities, spins, time, shear offset) at
 * step (binary collisions since the start) and flush the file. */
rg_status rgh5_append(rgh5 *h, const rgxw_frame *f, int64_t step, char *err,
                      size_t len);
/* Frames in the file. */
size_t rgh5_frames(const rgh5 *h);
/* Close (flushing); NULL is a no-op. RG_ERR_IO when the last flush fails. */
rg_status rgh5_close(rgh5 *h, char *err, size_t len);

/* Open an H5MD file of roughgas for reading: RG_ERR_MISSING when there is
 * none, RG_ERR_FORMAT when it is not one (a line naming what is missing). */
rg_status rgh5_read_open(const char *path, rgh5 **out, char *err, size_t len);
/* Frame k < rgh5_frames as xyzread.h's configuration (every field the XYZ
 * file of the same frame gives; caller frees with rgx_free). */
rg_status rgh5_read(rgh5 *h, size_t k, rgx_config *x, char *err, size_t len);

#endif

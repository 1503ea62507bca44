/*
 * checkpoint.h - checkpoint files of a run (prefix rgck_).
 *
 * Invariant: a checkpoint file on disk is always complete. It is written
 * with rgd_write (durable.h): under a temporary name in the same directory,
 * fsync'ed, renamed over the previous one and the directory fsync'ed; a
 * failure at any step removes the temporary file and leaves the previous
 * checkpoint as it was. Functions return an rg_status (status.h).
 *
 * Layout (native byte order; the engine's part is a memory image, so a
 * checkpoint moves only between machines of the same kind):
 *
 *   offset  size  field
 *        0     8  magic "RGCKPT\n\032"
 *        8     4  format version (RGCK_VERSION)
 *       12     4  byte-order mark 0x01020304
 *       16     8  payload length P
 *       24     8  FNV-1a 64 checksum of bytes 0..23 and of the payload
 *       32     P  payload: wall seconds, CPU seconds (f64), sessions (u64),
 *                 program version (16 bytes, NUL padded), run blob length
 *                 (u64), the run blob of rgrun_raw_write
 *
 * Reading refuses, with one line naming the file and the problem: a short
 * file, another magic, byte order or version, a wrong length, a checksum
 * mismatch, and any run blob rgrun_raw_read refuses.
 */
#ifndef RG_CHECKPOINT_H
#define RG_CHECKPOINT_H

#include <stddef.h>
#include <stdint.h>

#include "run.h"
#include "status.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

#define RGCK_VERSION 2u        /* 2: friction (mu, sliding counts, split
                                  dissipation); run blob format 3 */
#define RGCK_VERSION_OLDEST 1u /* 1: before friction, still read (mu = inf) */
#define RGCK_FILE ".checkpoint" /* its name inside a run directory */
#define RGCK_HEADER 32          /* bytes before the payload */

/* What the command line keeps beside the run. */
typedef struct {
    double wall_seconds; /* wall time of every session so far */
    double cpu_seconds;  /* CPU time of every session so far */
    uint64_t sessions;   /* sessions that ran it: 1 + resumes */
    char version[16];    /* program version that wrote it */
    uint32_t format;     /* format version of the file read (rgck_decode;
                            ignored by rgck_encode, which writes
                            RGCK_VERSION) */
} rgck_meta;

/* FNV-1a 64 of n bytes, continuing from h (start: RGCK_FNV_OFFSET). */
#define RGCK_FNV_OFFSET 0xcbf29ce484222325ULL
uint64_t rgck_fnv1a(const void *p, size_t n, uint64_t h);

/* The whole file image in memory: rgck_encode_size bytes. */
size_t rgck_encode_size(const rg_run *run);
void rgck_encode(const rg_run *run, const rgck_meta *meta, void *buf);

/* Decode a file image; on success *run is a new run (caller destroys).
 * RG_ERR_FORMAT: truncated, corrupt, another version, inconsistent;
 * RG_ERR_NOMEM. */
rg_status rgck_decode(const void *buf, size_t len, const char *name,
                      rg_run **run, rgck_meta *meta, char *err,
                      size_t errlen);

/* Write dir/RGCK_FILE atomically (see above). */
rg_status rgck_write(const char *dir, const rg_run *run,
                     const rgck_meta *meta, char *err, size_t errlen);

/* Read (rgd_read) and decode a checkpoint file (a path, not a
 * directory): RG_ERR_MISSING when there is none, RG_ERR_IO, or as
 * rgck_decode. */
rg_status rgck_read(const char *path, rg_run **run, rgck_meta *meta,
                    char *err, size_t errlen);

RG_END_DECLS

#endif

/*
 * durable.h - files that are either whole or absent (prefix rgd_).
 *
 * Every file the library writes goes through here: it is written under a
 * temporary name in the same directory (named after host and pid, so that
 * processes sharing a directory never collide), flushed and fsynced, renamed
 * into place, and the directory is fsynced so that the rename itself
 * survives a crash. A failure at any step removes the temporary file and
 * leaves the old file untouched.
 */
#ifndef RG_DURABLE_H
#define RG_DURABLE_H

#include <stddef.h>
#include <stdio.h>

#include "status.h"

#define RGD_PATH 4096 /* longest path, with its NUL */

/* A file being written: f is open on tmp until rgd_commit or rgd_abort. */
typedef struct {
    FILE *f;             /* open on tmp */
    char tmp[RGD_PATH];  /* temporary path, in the final file's directory */
    char path[RGD_PATH]; /* final path */
} rgd_file;

/* Open dir/name (dir NULL: name is the whole path) for writing under a
 * temporary name. */
rg_status rgd_open(rgd_file *a, const char *dir, const char *name, char *err,
                   size_t len);
/* Flush, fsync, rename into place and fsync the directory. */
rg_status rgd_commit(rgd_file *a, char *err, size_t len);
/* Give up: close and remove the temporary file (safe to call twice). */
void rgd_abort(rgd_file *a);

/* n bytes of data as the whole of path, durably. */
rg_status rgd_write(const char *path, const void *data, size_t n, char *err,
                    size_t len);

/* Put a file (or directory) another program wrote at tmp into place as
 * path, durably: fsync it, rename, fsync the directory. On failure tmp is
 * left for the caller to remove. */
rg_status rgd_rename(const char *tmp, const char *path, char *err,
                     size_t len);

/* fsync a directory, so that a rename inside it reaches the disk (file
 * systems that refuse to sync a directory are not an error). */
rg_status rgd_sync_dir(const char *dir, char *err, size_t len);

/* Create path and its missing parents; an existing directory is fine. */
rg_status rgd_mkdir_p(const char *path, char *err, size_t len);

/* The whole regular file into *text (NUL-terminated; the caller frees it)
 * and *n: RG_ERR_MISSING if absent, RG_ERR_FORMAT if longer than max bytes,
 * RG_ERR_IO or RG_ERR_NOMEM. */
rg_status rgd_read(const char *path, size_t max, char **text, size_t *n,
                   char *err, size_t len);

#endif

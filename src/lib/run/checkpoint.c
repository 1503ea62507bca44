/*
 * checkpoint.c - checkpoint files: container and checksum around the run's
 * blob (run_raw.c), written and read whole through durable.h (see
 * checkpoint.h). The previous checkpoint is never touched until the new one
 * is complete on disk.
 */
#include "checkpoint.h"

#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "durable.h"
#include "wire.h"

static const unsigned char magic[8] = {'R', 'G', 'C', 'K', 'P', 'T', '\n', 032};
#define BOM 0x01020304u
#define META_BYTES (8 + 8 + 8 + 16 + 8)

uint64_t rgck_fnv1a(const void *p, size_t n, uint64_t h)
{
    const unsigned char *b = p;
    for (size_t k = 0; k < n; k++) {
        h ^= b[k];
        h *= 0x100000001b3ULL;
    }
    return h;
}

size_t rgck_encode_size(const rg_run *run)
{
    return RGCK_HEADER + META_BYTES + rgrun_raw_size(run);
}

void rgck_encode(const rg_run *run, const rgck_meta *meta, void *buf)
{
    unsigned char *b = buf;
    size_t rlen = rgrun_raw_size(run);
    uint64_t plen = META_BYTES + rlen;
    rgw_out w = {b, 0};
    rgw_put(&w, magic, sizeof magic);
    uint32_t v = RGCK_VERSION, bom = BOM;
    rgw_put(&w, &v, sizeof v);
    rgw_put(&w, &bom, sizeof bom);
    rgw_u64(&w, plen);
    rgw_u64(&w, 0); /* the checksum, below */
    rgw_f64(&w, meta->wall_seconds);
    rgw_f64(&w, meta->cpu_seconds);
    rgw_u64(&w, meta->sessions);
    char ver[16] = {0};
    memcpy(ver, meta->version, strnlen(meta->version, sizeof ver - 1));
    rgw_put(&w, ver, sizeof ver);
    rgw_u64(&w, rlen);
    rgrun_raw_write(run, b + w.pos);
    uint64_t h = rgck_fnv1a(b, 24, RGCK_FNV_OFFSET);
    h = rgck_fnv1a(b + RGCK_HEADER, (size_t)plen, h);
    memcpy(b + 24, &h, sizeof h);
}

rg_status rgck_decode(const void *buf, size_t len, const char *name,
                        rg_run **run, rgck_meta *meta, char *err,
                        size_t errlen)
{
    const unsigned char *b = buf;
    if (len < RGCK_HEADER) {
        snprintf(err, errlen,
                 "%s is truncated: %zu bytes, a checkpoint header has %d", name,
                 len, RGCK_HEADER);
        return RG_ERR_FORMAT;
    }
    if (memcmp(b, magic, sizeof magic) != 0) {
        snprintf(err, errlen, "%s is not a roughgas checkpoint (bad magic)",
                 name);
        return RG_ERR_FORMAT;
    }
    rgw_in in = {b, len, sizeof magic, 0};
    uint32_t v, bom;
    memcpy(&v, rgw_take(&in, 4), 4);
    memcpy(&bom, rgw_take(&in, 4), 4);
    uint64_t plen = rgw_get_u64(&in), sum = rgw_get_u64(&in);
    if (bom != BOM) {
        snprintf(err, errlen,
                 "%s was written on a machine of another byte order", name);
        return RG_ERR_FORMAT;
    }
    /* version 1 (before friction) holds a run blob of format 2, which
     * rgrun_raw_read still reads (as mu = inf) */
    if (v != RGCK_VERSION && v != RGCK_VERSION_OLDEST) {
        snprintf(err, errlen,
                 "%s has checkpoint format version %" PRIu32
                 "; this roughgas reads versions %u to %u",
                 name, v, RGCK_VERSION_OLDEST, RGCK_VERSION);
        return RG_ERR_FORMAT;
    }
    if (plen != len - RGCK_HEADER) {
        snprintf(err, errlen,
                 "%s is %s: %zu bytes, its header says %" PRIu64, name,
                 plen > len - RGCK_HEADER ? "truncated" : "corrupt (too long)",
                 len, plen + (uint64_t)RGCK_HEADER);
        return RG_ERR_FORMAT;
    }
    uint64_t h = rgck_fnv1a(b, 24, RGCK_FNV_OFFSET);
    h = rgck_fnv1a(b + RGCK_HEADER, (size_t)plen, h);
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
    if (h != sum) {
        snprintf(err, errlen,
                 "%s is corrupt: checksum %016" PRIx64 ", stored %016" PRIx64,
                 name, h, sum);
        return RG_ERR_FORMAT;
    }
#else
    (void)sum;
#endif
    rgck_meta m;
    memset(&m, 0, sizeof m);
    m.wall_seconds = rgw_get_f64(&in);
    m.cpu_seconds = rgw_get_f64(&in);
    m.sessions = rgw_get_u64(&in);
    m.format = v;
    const void *ver = rgw_take(&in, 16);
    uint64_t rlen = rgw_get_u64(&in);
    if (in.bad || rlen != len - in.pos) {
        snprintf(err, errlen, "%s is corrupt: inconsistent lengths", name);
        return RG_ERR_FORMAT;
    }
    memcpy(m.version, ver, 15);
    m.version[15] = '\0';
    char why[400];
    rg_status st = rgrun_raw_read(b + in.pos, (size_t)rlen, run, why, sizeof why);
    if (st != RG_OK) {
        snprintf(err, errlen, "%s: %s", name, why);
        return st == RG_ERR_NOMEM ? RG_ERR_NOMEM : RG_ERR_FORMAT;
    }
    if (meta) *meta = m;
    return RG_OK;
}

rg_status rgck_write(const char *dir, const rg_run *run,
                     const rgck_meta *meta, char *err, size_t errlen)
{
    char path[RGD_PATH];
    int n = snprintf(path, sizeof path, "%s/%s", dir, RGCK_FILE);
    if (n < 0 || (size_t)n >= sizeof path) {
        snprintf(err, errlen, "checkpoint path too long: %s", dir);
        return RG_ERR_IO;
    }
    size_t len = rgck_encode_size(run);
    unsigned char *buf = malloc(len);
    if (!buf) {
        snprintf(err, errlen, "out of memory for a checkpoint of %zu bytes",
                 len);
        return RG_ERR_NOMEM;
    }
    rgck_encode(run, meta, buf);
    rg_status st = rgd_write(path, buf, len, err, errlen);
    free(buf);
    return st;
}

rg_status rgck_read(const char *path, rg_run **run, rgck_meta *meta,
                    char *err, size_t errlen)
{
    char *buf = NULL;
    size_t len = 0;
    rg_status st = rgd_read(path, SIZE_MAX - 1, &buf, &len, err, errlen);
    if (st != RG_OK) return st;
    st = rgck_decode(buf, len, path, run, meta, err, errlen);
    free(buf);
    return st;
}

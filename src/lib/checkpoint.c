/*
 * checkpoint.c - checkpoint files: container, checksum, atomic write (see
 * checkpoint.h). The previous checkpoint is never touched until the new one
 * is complete on disk.
 */
#include "checkpoint.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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

rgck_status rgck_decode(const void *buf, size_t len, const char *name,
                        rg_run **run, rgck_meta *meta, char *err,
                        size_t errlen)
{
    const unsigned char *b = buf;
    if (len < RGCK_HEADER) {
        snprintf(err, errlen,
                 "%s is truncated: %zu bytes, a checkpoint header has %d", name,
                 len, RGCK_HEADER);
        return RGCK_ERR_FORMAT;
    }
    if (memcmp(b, magic, sizeof magic) != 0) {
        snprintf(err, errlen, "%s is not a roughgas checkpoint (bad magic)",
                 name);
        return RGCK_ERR_FORMAT;
    }
    rgw_in in = {b, len, sizeof magic, 0};
    uint32_t v, bom;
    memcpy(&v, rgw_take(&in, 4), 4);
    memcpy(&bom, rgw_take(&in, 4), 4);
    uint64_t plen = rgw_get_u64(&in), sum = rgw_get_u64(&in);
    if (bom != BOM) {
        snprintf(err, errlen,
                 "%s was written on a machine of another byte order", name);
        return RGCK_ERR_FORMAT;
    }
    /* version 1 (before friction) holds a run blob of format 2, which
     * rgrun_raw_read still reads (as mu = inf) */
    if (v != RGCK_VERSION && v != RGCK_VERSION_OLDEST) {
        snprintf(err, errlen,
                 "%s has checkpoint format version %" PRIu32
                 "; this roughgas reads versions %u to %u",
                 name, v, RGCK_VERSION_OLDEST, RGCK_VERSION);
        return RGCK_ERR_FORMAT;
    }
    if (plen != len - RGCK_HEADER) {
        snprintf(err, errlen,
                 "%s is %s: %zu bytes, its header says %" PRIu64, name,
                 plen > len - RGCK_HEADER ? "truncated" : "corrupt (too long)",
                 len, plen + (uint64_t)RGCK_HEADER);
        return RGCK_ERR_FORMAT;
    }
    uint64_t h = rgck_fnv1a(b, 24, RGCK_FNV_OFFSET);
    h = rgck_fnv1a(b + RGCK_HEADER, (size_t)plen, h);
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
    if (h != sum) {
        snprintf(err, errlen,
                 "%s is corrupt: checksum %016" PRIx64 ", stored %016" PRIx64,
                 name, h, sum);
        return RGCK_ERR_FORMAT;
    }
#else
    (void)sum;
#endif
    rgck_meta m;
    memset(&m, 0, sizeof m);
    m.wall_seconds = rgw_get_f64(&in);
    m.cpu_seconds = rgw_get_f64(&in);
    m.sessions = rgw_get_u64(&in);
    const void *ver = rgw_take(&in, 16);
    uint64_t rlen = rgw_get_u64(&in);
    if (in.bad || rlen != len - in.pos) {
        snprintf(err, errlen, "%s is corrupt: inconsistent lengths", name);
        return RGCK_ERR_FORMAT;
    }
    memcpy(m.version, ver, 15);
    m.version[15] = '\0';
    char why[400];
    rg_status st = rgrun_raw_read(b + in.pos, (size_t)rlen, run, why, sizeof why);
    if (st != RG_OK) {
        snprintf(err, errlen, "%s: %s", name, why);
        return st == RG_ERR_NOMEM ? RGCK_ERR_NOMEM : RGCK_ERR_FORMAT;
    }
    if (meta) *meta = m;
    return RGCK_OK;
}

/* write all of buf to fd; 0, or -1 with errno */
static int write_all(int fd, const unsigned char *buf, size_t n)
{
    while (n > 0) {
        ssize_t k = write(fd, buf, n);
        if (k < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        if (k == 0) {
            errno = EIO;
            return -1;
        }
        buf += k;
        n -= (size_t)k;
    }
    return 0;
}

rgck_status rgck_write(const char *dir, const rg_run *run,
                       const rgck_meta *meta, char *err, size_t errlen)
{
    char path[4096], tmp[4096];
    int n1 = snprintf(path, sizeof path, "%s/%s", dir, RGCK_FILE);
    int n2 = snprintf(tmp, sizeof tmp, "%s/%s.tmp", dir, RGCK_FILE);
    if (n1 < 0 || n2 < 0 || (size_t)n2 >= sizeof tmp) {
        snprintf(err, errlen, "checkpoint path too long: %s", dir);
        return RGCK_ERR_IO;
    }
    size_t len = rgck_encode_size(run);
    unsigned char *buf = malloc(len);
    if (!buf) {
        snprintf(err, errlen, "out of memory for a checkpoint of %zu bytes",
                 len);
        return RGCK_ERR_NOMEM;
    }
    rgck_encode(run, meta, buf);
    const char *step = "create";
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) goto fail;
    step = "write";
    if (write_all(fd, buf, len) != 0) goto fail_fd;
    step = "sync";
    if (fsync(fd) != 0) goto fail_fd;
    step = "close";
    if (close(fd) != 0) {
        fd = -1;
        goto fail;
    }
    fd = -1;
    step = "rename";
    if (rename(tmp, path) != 0) goto fail;
    free(buf);
    /* the rename itself must reach the disk; some file systems refuse */
    int dfd = open(dir, O_RDONLY);
    if (dfd >= 0) {
        if (fsync(dfd) != 0 && errno != EINVAL && errno != EROFS) {
            int e = errno;
            close(dfd);
            snprintf(err, errlen, "cannot sync directory %s: %s", dir,
                     strerror(e));
            return RGCK_ERR_IO;
        }
        close(dfd);
    }
    return RGCK_OK;
fail_fd: {
    int e = errno;
    close(fd);
    errno = e;
}
fail: {
    int e = errno;
    unlink(tmp);
    free(buf);
    snprintf(err, errlen, "cannot %s checkpoint %s: %s", step,
             step[0] == 'r' ? path : tmp, strerror(e));
    return RGCK_ERR_IO;
}
}

rgck_status rgck_slurp(const char *path, size_t max, char **out, size_t *len,
                       char *err, size_t errlen)
{
    int fd = open(path, O_RDONLY);
    if (fd < 0) {
        int e = errno;
        snprintf(err, errlen, "cannot read %s: %s", path, strerror(e));
        return e == ENOENT ? RGCK_ERR_MISSING : RGCK_ERR_IO;
    }
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        snprintf(err, errlen, "cannot read %s: not a regular file", path);
        return RGCK_ERR_IO;
    }
    if ((uintmax_t)st.st_size > (uintmax_t)max) {
        close(fd);
        snprintf(err, errlen, "%s is too large (%jd bytes, at most %zu)", path,
                 (intmax_t)st.st_size, max);
        return RGCK_ERR_FORMAT;
    }
    size_t n = (size_t)st.st_size, got = 0;
    char *buf = malloc(n + 1);
    if (!buf) {
        close(fd);
        snprintf(err, errlen, "out of memory reading %s (%zu bytes)", path, n);
        return RGCK_ERR_NOMEM;
    }
    while (got < n) {
        ssize_t k = read(fd, buf + got, n - got);
        if (k < 0 && errno == EINTR) continue;
        if (k < 0) {
            int e = errno;
            close(fd);
            free(buf);
            snprintf(err, errlen, "cannot read %s: %s", path, strerror(e));
            return RGCK_ERR_IO;
        }
        if (k == 0) break; /* shrank while reading: take what is there */
        got += (size_t)k;
    }
    close(fd);
    buf[got] = '\0';
    *out = buf;
    *len = got;
    return RGCK_OK;
}

rgck_status rgck_read(const char *path, rg_run **run, rgck_meta *meta,
                      char *err, size_t errlen)
{
    char *buf = NULL;
    size_t len = 0;
    rgck_status st = rgck_slurp(path, SIZE_MAX - 1, &buf, &len, err, errlen);
    if (st != RGCK_OK) return st;
    st = rgck_decode(buf, len, path, run, meta, err, errlen);
    free(buf);
    return st;
}

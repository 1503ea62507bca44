/*
 * durable.c - whole-or-absent files (see durable.h).
 */
#include "durable.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The temporary name of path: .<base>.<host>.<pid>.tmp beside it. */
static int tmp_name(const char *path, char *tmp, size_t n)
{
    char host[64] = "host";
    if (gethostname(host, sizeof host) != 0) strcpy(host, "host");
    host[sizeof host - 1] = '\0';
    for (char *h = host; *h; h++)
        if (*h == '/') *h = '-';
    const char *slash = strrchr(path, '/');
    int dl = slash ? (int)(slash - path + 1) : 0;
    int k = snprintf(tmp, n, "%.*s.%s.%s.%ld.tmp", dl, path,
                     slash ? slash + 1 : path, host, (long)getpid());
    return k < 0 || (size_t)k >= n ? -1 : 0;
}

/* The directory part of path ("." when there is none). */
static void dir_of(const char *path, char *dir, size_t n)
{
    const char *slash = strrchr(path, '/');
    if (!slash) snprintf(dir, n, ".");
    else if (slash == path) snprintf(dir, n, "/");
    else snprintf(dir, n, "%.*s", (int)(slash - path), path);
}

rg_status rgd_sync_dir(const char *dir, char *err, size_t len)
{
    int dfd = open(dir, O_RDONLY | O_CLOEXEC);
    if (dfd < 0) return RG_OK; /* nothing to sync through */
    if (fsync(dfd) != 0 && errno != EINVAL && errno != EROFS &&
        errno != EBADF) {
        int e = errno;
        close(dfd);
        snprintf(err, len, "cannot sync directory %s: %s", dir, strerror(e));
        return RG_ERR_IO;
    }
    close(dfd);
    return RG_OK;
}

rg_status rgd_rename(const char *tmp, const char *path, char *err,
                     size_t len)
{
    int fd = open(tmp, O_RDONLY | O_CLOEXEC);
    if (fd < 0 || (fsync(fd) != 0 && errno != EINVAL)) {
        int e = errno;
        if (fd >= 0) close(fd);
        snprintf(err, len, "cannot sync %s: %s", tmp, strerror(e));
        return RG_ERR_IO;
    }
    close(fd);
    if (rename(tmp, path) != 0) {
        snprintf(err, len, "cannot rename %s to %s: %s", tmp, path,
                 strerror(errno));
        return RG_ERR_IO;
    }
    char dir[RGD_PATH];
    dir_of(path, dir, sizeof dir);
    return rgd_sync_dir(dir, err, len);
}

rg_status rgd_open(rgd_file *a, const char *dir, const char *name, char *err,
                   size_t len)
{
    a->f = NULL;
    a->tmp[0] = '\0';
    int n1 = dir ? snprintf(a->path, sizeof a->path, "%s/%s", dir, name)
                 : snprintf(a->path, sizeof a->path, "%s", name);
    if (n1 < 0 || (size_t)n1 >= sizeof a->path ||
        tmp_name(a->path, a->tmp, sizeof a->tmp) != 0) {
        snprintf(err, len, "output path too long: %.200s/%.200s",
                 dir ? dir : ".", name);
        return RG_ERR_IO;
    }
    a->f = fopen(a->tmp, "w");
    if (!a->f) {
        snprintf(err, len, "cannot write %s: %s", a->tmp, strerror(errno));
        return RG_ERR_IO;
    }
    return RG_OK;
}

void rgd_abort(rgd_file *a)
{
    if (a->f) fclose(a->f);
    a->f = NULL;
    if (a->tmp[0]) remove(a->tmp);
    a->tmp[0] = '\0';
}

rg_status rgd_commit(rgd_file *a, char *err, size_t len)
{
    int bad = ferror(a->f) || fflush(a->f) != 0 || fsync(fileno(a->f)) != 0;
    /* a stream's error left errno as its failed write set it; should code
     * in between have cleared it, the cause is at least named as I/O */
    int saved = errno ? errno : EIO;
    if (fclose(a->f) != 0 && !bad) {
        bad = 1;
        saved = errno;
    }
    a->f = NULL;
    if (bad) {
        remove(a->tmp);
        snprintf(err, len, "cannot write %s: %s", a->path, strerror(saved));
        return RG_ERR_IO;
    }
    if (rename(a->tmp, a->path) != 0) {
        saved = errno;
        remove(a->tmp);
        snprintf(err, len, "cannot rename into %s: %s", a->path,
                 strerror(saved));
        return RG_ERR_IO;
    }
    a->tmp[0] = '\0';
    char dir[RGD_PATH];
    dir_of(a->path, dir, sizeof dir);
    return rgd_sync_dir(dir, err, len);
}

rg_status rgd_write(const char *path, const void *data, size_t n, char *err,
                    size_t len)
{
    char tmp[RGD_PATH];
    if (tmp_name(path, tmp, sizeof tmp) != 0) {
        snprintf(err, len, "path too long: %.200s", path);
        return RG_ERR_IO;
    }
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        snprintf(err, len, "cannot write %s: %s", tmp, strerror(errno));
        return RG_ERR_IO;
    }
    const char *p = data;
    size_t off = 0;
    while (off < n) {
        ssize_t w = write(fd, p + off, n - off);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) goto bad;
        off += (size_t)w;
    }
    if (fsync(fd) != 0) goto bad;
    if (close(fd) != 0) {
        fd = -1;
        goto bad;
    }
    fd = -1;
    if (rename(tmp, path) != 0) goto bad;
    char dir[RGD_PATH];
    dir_of(path, dir, sizeof dir);
    return rgd_sync_dir(dir, err, len);
bad : {
    int saved = errno ? errno : EIO;
    if (fd >= 0) close(fd);
    unlink(tmp);
    snprintf(err, len, "cannot write %s: %s", path, strerror(saved));
    return RG_ERR_IO;
}
}

static int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

rg_status rgd_mkdir_p(const char *path, char *err, size_t len)
{
    char buf[RGD_PATH];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) {
        snprintf(err, len, "path too long: %.200s", path);
        return RG_ERR_IO;
    }
    for (char *p = buf + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) goto bad;
            *p = '/';
        }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) goto bad;
    if (is_dir(path)) return RG_OK;
    snprintf(err, len, "cannot create directory %s: it exists and is not a "
                       "directory", path);
    return RG_ERR_IO;
bad:
    snprintf(err, len, "cannot create directory %s: %s", buf, strerror(errno));
    return RG_ERR_IO;
}

rg_status rgd_read(const char *path, size_t max, char **text, size_t *n,
                   char *err, size_t len)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        int e = errno;
        snprintf(err, len, "cannot read %s: %s", path, strerror(e));
        return e == ENOENT ? RG_ERR_MISSING : RG_ERR_IO;
    }
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        snprintf(err, len, "cannot read %s: not a regular file", path);
        return RG_ERR_IO;
    }
    if ((uintmax_t)st.st_size > (uintmax_t)max) {
        close(fd);
        snprintf(err, len, "%s is too large (%jd bytes, at most %zu)", path,
                 (intmax_t)st.st_size, max);
        return RG_ERR_FORMAT;
    }
    size_t want = (size_t)st.st_size, got = 0;
    char *buf = malloc(want + 1);
    if (!buf) {
        close(fd);
        snprintf(err, len, "out of memory reading %s (%zu bytes)", path, want);
        return RG_ERR_NOMEM;
    }
    while (got < want) {
        ssize_t k = read(fd, buf + got, want - got);
        if (k < 0 && errno == EINTR) continue;
        if (k < 0) {
            int e = errno;
            close(fd);
            free(buf);
            snprintf(err, len, "cannot read %s: %s", path, strerror(e));
            return RG_ERR_IO;
        }
        if (k == 0) break; /* shrank while reading: take what is there */
        got += (size_t)k;
    }
    close(fd);
    buf[got] = '\0';
    *text = buf;
    *n = got;
    return RG_OK;
}

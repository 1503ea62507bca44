/*
 * faultshim.c - an LD_PRELOAD library that counts the calls through which a
 * program makes files (open/openat/creat/fopen for writing or creating,
 * write, fsync, fdatasync, rename/renameat/renameat2), can fail the k-th
 * call of one kind with a chosen errno, and can log every counted call with
 * its path, in order.
 *
 *   RG_FAULT_CALL   open | write | fsync | fdatasync | rename | any: the
 *                   kind whose k-th call fails (unset: nothing fails)
 *   RG_FAULT_K      k, from 1
 *   RG_FAULT_ERRNO  ENOSPC (default), EIO, EROFS, EDQUOT or a number
 *   RG_FAULT_LOG    a file to which each counted call appends one line:
 *                   "open PATH", "write PATH", "fsync PATH",
 *                   "fsync-dir DIR", "fdatasync PATH", "rename FROM TO",
 *                   and "FAULT <kind> ..." for the call made to fail
 *   RG_FAULT_COUNTER a file holding the counters, shared by every process
 *                   that loads the shim with it (a sweep's points run in
 *                   child processes): k then counts across all of them
 *   RG_FAULT_EXE    the program whose calls count (default "roughgas"):
 *                   others that inherit LD_PRELOAD (gnuplot, sh) are left
 *                   alone, since their failures are not the program's
 *
 * write counts only writes to regular files (not to a terminal or pipe),
 * fsync those to regular files and directories. glibc's stdio writes
 * through internal calls that LD_PRELOAD cannot reach, so a FILE opened for
 * writing by fopen is made with fopencookie over a descriptor: its data
 * then leaves through the counted write, and a failed write sets the
 * stream's error flag as the kernel's would; fileno gives the descriptor.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

enum { K_OPEN, K_WRITE, K_FSYNC, K_FDATASYNC, K_RENAME, K_N };
static const char *const kind_name[K_N] = {"open", "write", "fsync",
                                           "fdatasync", "rename"};

/* counters: [K_N] per kind, [K_N] all kinds, [K_N + 1] faults done */
static long local_counts[K_N + 2];
static long *counts = local_counts;
static int active = -1; /* -1: not yet decided */
static int fault_kind = -2; /* -2: none, -1: any */
static long fault_k;
static int fault_errno = ENOSPC;
static const char *log_path;

static ssize_t (*real_write)(int, const void *, size_t);
static int (*real_fsync)(int);
static int (*real_fdatasync)(int);
static int (*real_rename)(const char *, const char *);
static int (*real_renameat)(int, const char *, int, const char *);
static int (*real_renameat2)(int, const char *, int, const char *,
                             unsigned);
static int (*real_open)(const char *, int, ...);
static int (*real_openat)(int, const char *, int, ...);
static int (*real_fclose)(FILE *);
static int (*real_fileno)(FILE *);

static void *sym(const char *name)
{
    return dlsym(RTLD_NEXT, name);
}

static void resolve(void)
{
    if (real_write) return;
    real_write = (ssize_t(*)(int, const void *, size_t))sym("write");
    real_fsync = (int (*)(int))sym("fsync");
    real_fdatasync = (int (*)(int))sym("fdatasync");
    real_rename = (int (*)(const char *, const char *))sym("rename");
    real_renameat =
        (int (*)(int, const char *, int, const char *))sym("renameat");
    real_renameat2 = (int (*)(int, const char *, int, const char *,
                              unsigned))sym("renameat2");
    real_open = (int (*)(const char *, int, ...))sym("open");
    real_openat = (int (*)(int, const char *, int, ...))sym("openat");
    real_fclose = (int (*)(FILE *))sym("fclose");
    real_fileno = (int (*)(FILE *))sym("fileno");
}

static int errno_of(const char *s)
{
    if (!s || !*s) return ENOSPC;
    if (!strcmp(s, "ENOSPC")) return ENOSPC;
    if (!strcmp(s, "EIO")) return EIO;
    if (!strcmp(s, "EROFS")) return EROFS;
    if (!strcmp(s, "EDQUOT")) return EDQUOT;
    if (!strcmp(s, "EACCES")) return EACCES;
    int e = atoi(s);
    return e > 0 ? e : ENOSPC;
}

/* Decides once whether this process counts, and reads the settings. */
static void setup(void)
{
    if (active >= 0) return;
    resolve();
    const char *want = getenv("RG_FAULT_EXE");
    if (!want || !*want) want = "roughgas";
    char exe[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    exe[n > 0 ? n : 0] = '\0';
    const char *base = strrchr(exe, '/');
    base = base ? base + 1 : exe;
    active = strcmp(base, want) == 0;
    if (!active) return;
    const char *c = getenv("RG_FAULT_CALL");
    if (c && *c) {
        if (!strcmp(c, "any")) fault_kind = -1;
        for (int k = 0; k < K_N; k++)
            if (!strcmp(c, kind_name[k])) fault_kind = k;
    }
    const char *k = getenv("RG_FAULT_K");
    fault_k = k ? atol(k) : 0;
    fault_errno = errno_of(getenv("RG_FAULT_ERRNO"));
    log_path = getenv("RG_FAULT_LOG");
    if (log_path && !*log_path) log_path = NULL;
    const char *cf = getenv("RG_FAULT_COUNTER");
    if (cf && *cf) {
        size_t sz = sizeof local_counts;
        int fd = real_open(cf, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd >= 0 && ftruncate(fd, (off_t)sz) == 0) {
            void *m = mmap(NULL, sz, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
            if (m != MAP_FAILED) counts = m;
        }
        if (fd >= 0) close(fd);
    }
}

static void log_line(const char *kind, const char *a, const char *b,
                     int faulted)
{
    if (!log_path) return;
    char line[2 * PATH_MAX + 64];
    int n = snprintf(line, sizeof line, "%ld %s%s %s%s%s\n", (long)getpid(),
                     faulted ? "FAULT " : "", kind, a, b ? " " : "",
                     b ? b : "");
    if (n <= 0) return;
    if ((size_t)n > sizeof line) n = (int)sizeof line;
    int fd = real_open(log_path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC,
                       0644);
    if (fd < 0) return;
    /* one write of one line with O_APPEND: lines of processes never mix */
    if (real_write(fd, line, (size_t)n) < 0) {
    }
    close(fd);
}

/* Counts a call of kind k; 1 if it is the one to fail. */
static int count(int k)
{
    long mine = __atomic_add_fetch(&counts[k], 1, __ATOMIC_SEQ_CST);
    long all = __atomic_add_fetch(&counts[K_N], 1, __ATOMIC_SEQ_CST);
    if (fault_kind == -2 || fault_k <= 0) return 0;
    long at = fault_kind == -1 ? all : fault_kind == k ? mine : 0;
    if (at != fault_k) return 0;
    __atomic_add_fetch(&counts[K_N + 1], 1, __ATOMIC_SEQ_CST);
    return 1;
}

static void fd_path(int fd, char *buf, size_t n)
{
    char link[64];
    snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
    ssize_t k = readlink(link, buf, n - 1);
    if (k < 0) snprintf(buf, n, "fd:%d", fd);
    else buf[k] = '\0';
}

/* the absolute form of path relative to dirfd, for the log */
static void abs_path(int dirfd, const char *path, char *buf, size_t n)
{
    if (path[0] == '/') {
        snprintf(buf, n, "%s", path);
        return;
    }
    char dir[PATH_MAX / 2];
    if (dirfd == AT_FDCWD) {
        if (!getcwd(dir, sizeof dir)) snprintf(dir, sizeof dir, ".");
    } else {
        fd_path(dirfd, dir, sizeof dir);
    }
    snprintf(buf, n, "%s/%s", dir, path);
}

static int writes_or_creates(int flags)
{
    return (flags & (O_WRONLY | O_RDWR | O_CREAT | O_TRUNC)) != 0;
}

static int do_openat(int dirfd, const char *path, int flags, mode_t mode)
{
    setup();
    if (active && writes_or_creates(flags)) {
        int f = count(K_OPEN);
        char p[PATH_MAX];
        abs_path(dirfd, path, p, sizeof p);
        log_line("open", p, NULL, f);
        if (f) {
            errno = fault_errno;
            return -1;
        }
    }
    return real_openat(dirfd, path, flags, mode);
}

int open(const char *path, int flags, ...)
{
    mode_t mode = 0;
    if (flags & (O_CREAT | O_TMPFILE)) {
        va_list ap;
        va_start(ap, flags);
        mode = (mode_t)va_arg(ap, int);
        va_end(ap);
    }
    return do_openat(AT_FDCWD, path, flags, mode);
}
int open64(const char *path, int flags, ...) __attribute__((alias("open")));

int openat(int dirfd, const char *path, int flags, ...)
{
    mode_t mode = 0;
    if (flags & (O_CREAT | O_TMPFILE)) {
        va_list ap;
        va_start(ap, flags);
        mode = (mode_t)va_arg(ap, int);
        va_end(ap);
    }
    return do_openat(dirfd, path, flags, mode);
}
int openat64(int dirfd, const char *path, int flags, ...)
    __attribute__((alias("openat")));

int creat(const char *path, mode_t mode)
{
    return do_openat(AT_FDCWD, path, O_WRONLY | O_CREAT | O_TRUNC, mode);
}
int creat64(const char *path, mode_t mode) __attribute__((alias("creat")));

static int is_reg(int fd, int *dir)
{
    struct stat st;
    if (fstat(fd, &st) != 0) return 0;
    *dir = S_ISDIR(st.st_mode);
    return S_ISREG(st.st_mode) || *dir;
}

ssize_t write(int fd, const void *buf, size_t n)
{
    setup();
    int dir = 0;
    if (active && is_reg(fd, &dir) && !dir) {
        int f = count(K_WRITE);
        if (log_path) {
            char p[PATH_MAX];
            fd_path(fd, p, sizeof p);
            log_line("write", p, NULL, f);
        }
        if (f) {
            errno = fault_errno;
            return -1;
        }
    }
    return real_write(fd, buf, n);
}

static int sync_call(int k, int fd)
{
    setup();
    int dir = 0;
    if (active && is_reg(fd, &dir)) {
        int f = count(k);
        if (log_path) {
            char p[PATH_MAX];
            fd_path(fd, p, sizeof p);
            log_line(k == K_FSYNC ? (dir ? "fsync-dir" : "fsync")
                                  : (dir ? "fdatasync-dir" : "fdatasync"),
                     p, NULL, f);
        }
        if (f) {
            errno = fault_errno;
            return -1;
        }
    }
    return k == K_FSYNC ? real_fsync(fd) : real_fdatasync(fd);
}

int fsync(int fd)
{
    return sync_call(K_FSYNC, fd);
}

int fdatasync(int fd)
{
    return sync_call(K_FDATASYNC, fd);
}

static int rename_call(int olddir, const char *from, int newdir,
                       const char *to)
{
    setup();
    if (active) {
        int f = count(K_RENAME);
        if (log_path) {
            char a[PATH_MAX], b[PATH_MAX];
            abs_path(olddir, from, a, sizeof a);
            abs_path(newdir, to, b, sizeof b);
            log_line("rename", a, b, f);
        }
        if (f) {
            errno = fault_errno;
            return -1;
        }
    }
    return 0;
}

int rename(const char *from, const char *to)
{
    if (rename_call(AT_FDCWD, from, AT_FDCWD, to) != 0) return -1;
    return real_rename(from, to);
}

int renameat(int olddir, const char *from, int newdir, const char *to)
{
    if (rename_call(olddir, from, newdir, to) != 0) return -1;
    return real_renameat(olddir, from, newdir, to);
}

int renameat2(int olddir, const char *from, int newdir, const char *to,
              unsigned flags)
{
    if (rename_call(olddir, from, newdir, to) != 0) return -1;
    return real_renameat2(olddir, from, newdir, to, flags);
}

/* ---- stdio: FILEs opened for writing go through the counted write ---- */

typedef struct {
    int fd;
} cookie_t;

#define MAXF 256
static FILE *cookie_file[MAXF];
static int cookie_fd[MAXF];

static ssize_t ck_read(void *c, char *buf, size_t n)
{
    return read(((cookie_t *)c)->fd, buf, n);
}
static ssize_t ck_write(void *c, const char *buf, size_t n)
{
    size_t off = 0;
    while (off < n) {
        ssize_t w = write(((cookie_t *)c)->fd, buf + off, n - off);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return off ? (ssize_t)off : -1;
        off += (size_t)w;
    }
    return (ssize_t)n;
}
static int ck_seek(void *c, off64_t *pos, int whence)
{
    off_t r = lseek(((cookie_t *)c)->fd, (off_t)*pos, whence);
    if (r < 0) return -1;
    *pos = r;
    return 0;
}
static int ck_close(void *c)
{
    int fd = ((cookie_t *)c)->fd;
    free(c);
    return close(fd);
}

static FILE *do_fopen(const char *path, const char *mode, int big)
{
    setup();
    int wr = strchr(mode, 'w') || strchr(mode, 'a') || strchr(mode, '+');
    if (!active || !wr) {
        FILE *(*real)(const char *, const char *) =
            (FILE * (*)(const char *, const char *))
                sym(big ? "fopen64" : "fopen");
        return real(path, mode);
    }
    int flags = strchr(mode, '+') ? O_RDWR : O_WRONLY;
    if (strchr(mode, 'w')) flags |= O_CREAT | O_TRUNC;
    if (strchr(mode, 'a')) flags |= O_CREAT | O_APPEND;
    if (strchr(mode, 'r')) flags &= ~(O_CREAT | O_TRUNC);
    if (strchr(mode, 'e')) flags |= O_CLOEXEC;
    if (strchr(mode, 'x')) flags |= O_EXCL;
    int fd = do_openat(AT_FDCWD, path, flags, 0666);
    if (fd < 0) return NULL;
    cookie_t *c = malloc(sizeof *c);
    if (!c) {
        close(fd);
        errno = ENOMEM;
        return NULL;
    }
    c->fd = fd;
    cookie_io_functions_t io = {ck_read, ck_write, ck_seek, ck_close};
    FILE *f = fopencookie(c, mode, io);
    if (!f) {
        free(c);
        close(fd);
        return NULL;
    }
    for (int i = 0; i < MAXF; i++)
        if (!cookie_file[i]) {
            cookie_file[i] = f;
            cookie_fd[i] = fd;
            break;
        }
    return f;
}

FILE *fopen(const char *path, const char *mode)
{
    return do_fopen(path, mode, 0);
}
FILE *fopen64(const char *path, const char *mode)
{
    return do_fopen(path, mode, 1);
}

int fileno(FILE *f)
{
    resolve();
    for (int i = 0; i < MAXF; i++)
        if (cookie_file[i] == f) return cookie_fd[i];
    return real_fileno(f);
}

int fclose(FILE *f)
{
    resolve();
    for (int i = 0; i < MAXF; i++)
        if (cookie_file[i] == f) cookie_file[i] = NULL;
    return real_fclose(f);
}

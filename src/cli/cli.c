/*
 * cli.c - the helpers every command shares (see cli.h): clocks, number
 * parsers, durations, the lock of a run directory, the error printer and
 * the count of usable cores.
 */
#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */
#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <sched.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

double cli_cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double cli_wall_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cli_lock_file(const char *path, long *holder)
{
    *holder = 0;
    int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return -1;
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    if (fcntl(fd, F_SETLK, &fl) == 0) return fd;
    int e = errno;
    struct flock who = fl;
    if (fcntl(fd, F_GETLK, &who) == 0 && who.l_type != F_UNLCK)
        *holder = (long)who.l_pid;
    close(fd);
    errno = e;
    return -1;
}

void cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("roughgas: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

int cli_parse_double(const char *s, double *out)
{
    char *end;
    int saved = errno; /* left as the caller had it (see rgtsv_num) */
    errno = 0;
    double x = strtod(s, &end);
    int range = errno == ERANGE;
    errno = saved;
    if (end == s || *end != '\0' || range || !isfinite(x)) return -1;
    *out = x;
    return 0;
}

void cli_format_hms(double s, char *buf, size_t len)
{
    if (!isfinite(s) || s < 0) {
        snprintf(buf, len, "?");
        return;
    }
    long t = (long)(s + 0.5);
    if (t >= 3600)
        snprintf(buf, len, "%ldh%02ldm", t / 3600, (t / 60) % 60);
    else
        snprintf(buf, len, "%ld:%02ld", t / 60, t % 60);
}

int cli_parse_long(const char *s, long long *out)
{
    char *end;
    int saved = errno;
    errno = 0;
    long long x = strtoll(s, &end, 10);
    int range = errno == ERANGE;
    errno = saved;
    if (end == s || *end != '\0' || range) return -1;
    *out = x;
    return 0;
}

int cli_cores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
#ifdef CPU_COUNT
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0) {
        long a = CPU_COUNT(&set);
        if (a > 0 && (n < 1 || a < n)) n = a;
    }
#endif
    return n < 1 ? 1 : n > 4096 ? 4096 : (int)n;
}

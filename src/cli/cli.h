/*
 * cli.h - shared pieces of the roughgas command line (prefix cli_).
 *
 * The command line is the only layer that prints, exits or reads the clock;
 * everything it runs comes from the library.
 */
#ifndef RG_CLI_H
#define RG_CLI_H

#include <stddef.h>

/* Seconds of process CPU time and of wall time. */
double cli_cpu_seconds(void);
double cli_wall_seconds(void);

/* Parse a whole string as a finite double / an integer; 0 on success. */
int cli_parse_double(const char *s, double *out);
int cli_parse_long(const char *s, long long *out);

/* A duration in seconds as "m:ss" or "XhYYm" ("?" when unknown). */
void cli_format_hms(double s, char *buf, size_t len);

/* Create path if needed and take an exclusive fcntl lock on it for this
 * process (released when it exits or closes the descriptor): the
 * descriptor, or -1 with errno set and *holder the pid of the process that
 * holds it (0 when unknown, e.g. the file could not be opened). */
int cli_lock_file(const char *path, long *holder);

/* Print "roughgas: <message>" on stderr. */
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* The number of CPUs this process may use (its affinity mask), 1..4096. */
int cli_cores(void);

/* The commands (main.c's table), each in its cmd_<name>.c: argv without
 * "roughgas <name>"; the exit status. */
int cmd_run(int argc, char **argv);     /* roughgas run, run --resume */
int cmd_check(int argc, char **argv);   /* roughgas check DIR */
int cmd_bench(int argc, char **argv);   /* roughgas bench */
int cmd_analyse(int argc, char **argv); /* roughgas analyse DIR */
int cmd_plot(int argc, char **argv);    /* roughgas plot DIR */

#endif

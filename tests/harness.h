/*
 * harness.h - the smallest test harness that can fail.
 *
 * A test is a function void t(void); CHECK records a failure with file, line
 * and a message but lets the test go on. rgt_main runs the listed tests (or
 * only those named on the command line) and ends with the line
 * "N passed, N failed", returning non-zero when anything failed.
 */
#ifndef RG_HARNESS_H
#define RG_HARNESS_H

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct {
    const char *name;
    void (*fn)(void);
} rgt_case;

static int rgt_failures_in_case;

#define CHECK(cond, ...)                                                     \
    do {                                                                     \
        if (!(cond)) {                                                       \
            rgt_failures_in_case++;                                          \
            fprintf(stderr, "  FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);\
            fprintf(stderr, __VA_ARGS__);                                    \
            fputc('\n', stderr);                                             \
        }                                                                    \
    } while (0)

/* |a - b| <= tol, printing both values when it fails */
#define CHECK_NEAR(a, b, tol, what)                                          \
    do {                                                                     \
        double rgt_a_ = (a), rgt_b_ = (b), rgt_t_ = (tol);                   \
        CHECK(fabs(rgt_a_ - rgt_b_) <= rgt_t_, "%s: %.17g vs %.17g (tol %g)",\
              (what), rgt_a_, rgt_b_, rgt_t_);                               \
    } while (0)

static inline int rgt_main(int argc, char **argv, const rgt_case *cases,
                           int ncase)
{
    int passed = 0, failed = 0;
    for (int k = 0; k < ncase; k++) {
        if (argc > 1) {
            int wanted = 0;
            for (int a = 1; a < argc; a++)
                if (strcmp(argv[a], cases[k].name) == 0) wanted = 1;
            if (!wanted) continue;
        }
        rgt_failures_in_case = 0;
        fprintf(stderr, "%s ...\n", cases[k].name);
        cases[k].fn();
        if (rgt_failures_in_case == 0) {
            passed++;
            printf("ok   %s\n", cases[k].name);
        } else {
            failed++;
            printf("FAIL %s\n", cases[k].name);
        }
        fflush(stdout);
    }
    printf("%d passed, %d failed\n", passed, failed);
    return failed != 0;
}

#endif

/*
 * polycost.c - the engine's cost per collision of a polydisperse gas
 * against one size (docs/mixtures.md, "The cost of polydispersity").
 *
 * N 8000, phi 0.3, e 0.9, beta 0, shear 1 (bench case d), one species
 * whose diameters are log-normal of mean 1 and relative width W, cut to
 * [MIN, MAX] when given; W 0: one size. Runs 5 collisions per particle,
 * then C more. Instructions per collision are the difference of two
 * callgrind counts over the difference of C:
 *
 *   cc -O2 -std=c11 -D_XOPEN_SOURCE=700 -ffp-contract=off -fno-math-errno \
 *      -Isrc/lib/base -Isrc/lib/engine tools/polycost.c build/libroughgas.a -lm -o build/polycost
 *   for c in 100000 300000; do
 *     valgrind --tool=callgrind --callgrind-out-file=/dev/null \
 *       build/polycost 0.2 $c 2>&1 | grep Collected; done
 *
 *   usage: polycost W C [MIN MAX]
 */
#include <stdio.h>
#include <stdlib.h>

#include "sim.h"

int main(int argc, char **argv)
{
    if (argc != 3 && argc != 5) {
        fprintf(stderr, "usage: polycost W C [MIN MAX]\n");
        return 2;
    }
    double w = atof(argv[1]);
    long ncoll = atol(argv[2]);
    rg_params p;
    rgs_params_default(&p);
    p.N = 8000, p.phi = 0.3, p.e = 0.9, p.beta = 0.0, p.shear = 1.0;
    rg_mixture m;
    if (w > 0.0) {
        rgs_mixture_init(&m, 1, &p);
        m.sp[0].dist = RG_DIST_LOGNORMAL;
        m.sp[0].width = w;
        if (argc == 5) m.sp[0].dmin = atof(argv[3]), m.sp[0].dmax = atof(argv[4]);
        p.mix = &m;
    }
    rg_sim *s;
    char err[256];
    if (rgs_create(&p, &s, err, sizeof err) != RG_OK) {
        fprintf(stderr, "polycost: %s\n", err);
        return 1;
    }
    uint64_t end = 5 * (uint64_t)p.N + (uint64_t)ncoll;
    while (rgs_collisions(s) < end)
        if (rgs_step(s, NULL) != RG_OK) break;
    double dmax = 0.0;
    for (int i = 0; i < p.N; i++)
        if (rgs_diameter(s, i) > dmax) dmax = rgs_diameter(s, i);
    printf("width %g: %llu collisions, %llu events, d_max %.3f, %d cells of "
           "%.3f a side\n",
           w, (unsigned long long)rgs_collisions(s),
           (unsigned long long)rgs_events(s), dmax, rgs_cells_per_side(s),
           rgs_L(s) / rgs_cells_per_side(s));
    rgs_destroy(s);
    return 0;
}

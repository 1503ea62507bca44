/*
 * sim_sort.c - spatial re-sorting (prefix rgsi_): the particles renumbered
 * in the order of their cells, every array indexed by slot permuted alike
 * and the cell lists rebuilt, so that neighbours lie near each other in
 * memory; public ids stay in orig[].
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim_impl.h"

/* Particles are renumbered in cell order every sort_every collisions, so
 * that the particles of neighbouring cells sit close in memory; public ids
 * are kept in orig[]. It happens at fixed collision counts, so runs stay
 * deterministic. The interval is the number of collisions per particle in
 * which a particle flies about one cell width, w / lambda (Enskog mean free
 * path lambda, docs/physics.md), and at least one: in a dense gas the particles
 * hardly move between collisions, and sorting every collision per particle
 * would take much of the time (docs/bench.md). */
#ifndef RG_SORT_EVERY
#define RG_SORT_EVERY 1.0 /* multiplies the interval */
#endif

uint64_t rgsi_sort_interval(const rg_sim *s)
{
    double phi = s->p.phi, n = phi * 6.0 / M_PI;
    double chi = (1.0 - 0.5 * phi) / ((1.0 - phi) * (1.0 - phi) * (1.0 - phi));
    double lambda = 1.0 / (sqrt(2.0) * M_PI * n * chi);
    double cpp = s->w[0] / lambda; /* collisions per particle */
    if (!(cpp > 1.0)) cpp = 1.0;
    if (cpp > 100.0) cpp = 100.0;
    return (uint64_t)(RG_SORT_EVERY * cpp * s->N / 2) + 1;
}

/* The particles of the cells in the block of side size at (x0, y0, z0)
 * (a power of two), in Morton order, appended to perm from k on; returns
 * the new k. Blocks beyond the box's cells are skipped whole. */
static int morton_walk(const rg_sim *s, int x0, int y0, int z0, int size,
                       int *perm, int k)
{
    if (x0 >= s->nc[0] || y0 >= s->nc[1] || z0 >= s->nc[2]) return k;
    if (size == 1) {
        for (int i = s->head[cell_of(x0, y0, z0, s->nc)]; i >= 0;
             i = s->next[i])
            if (k++ < s->N) perm[k - 1] = i; /* counted past N: a broken state */
        return k;
    }
    int h = size / 2;
    for (int o = 0; o < 8; o++)
        k = morton_walk(s, x0 + (o & 1) * h, y0 + (o >> 1 & 1) * h,
                        z0 + (o >> 2) * h, h, perm, k);
    return k;
}

/* Renumber the particles in the order of their cells, so that neighbours
 * lie near each other in memory; lists 0: the neighbour lists are not yet
 * built. Below RG_LARGE_N the cells go in their index order (x fastest);
 * from it on along a Morton curve, which keeps a cell's 26 neighbours
 * closer in memory than the rows and planes of the index order
 * (docs/bench.md). */
void rgsi_sort_particles(rg_sim *s, int lists)
{
    int N = s->N;
    int *perm = s->prev, *inv = s->next; /* the lists are rebuilt below */
    int k = 0;
    if (N >= RG_LARGE_N) {
        int size = 1;
        int ncmax = s->nc[0] > s->nc[1] ? s->nc[0] : s->nc[1];
        if (s->nc[2] > ncmax) ncmax = s->nc[2];
        while (size < ncmax) size *= 2;
        k = morton_walk(s, 0, 0, 0, size, perm, 0);
    } else {
        for (int c = 0; c < s->ncell; c++)
            for (int i = s->head[c]; i >= 0; i = s->next[i])
                if (k++ < N) perm[k - 1] = i;
    }
    if (k != N) { /* the cells do not hold every particle once: leave all */
        if (s->error[0] == '\0')
            snprintf(s->error, sizeof s->error,
                     "event %llu: the cells hold %d particles, not %d",
                     (unsigned long long)s->nevent, k, N);
        return;
    }
    for (k = 0; k < N; k++) inv[perm[k]] = k;
    for (int i = 0; i < N; i++)
        if (s->ev[i].partner >= 0) s->ev[i].partner = inv[s->ev[i].partner];
    unsigned char tmp[64];
    if (s->nl) rgsi_nl_permute(s, perm, inv, lists);
    permute(s->pt, sizeof *s->pt, perm, N, s->seen, tmp);
    permute(s->spin, sizeof *s->spin, perm, N, s->seen, tmp);
    permute(s->last_coll, sizeof *s->last_coll, perm, N, s->seen, tmp);
    permute(s->orig, sizeof *s->orig, perm, N, s->seen, tmp);
    permute(s->ev, sizeof *s->ev, perm, N, s->seen, tmp);
    if (s->mixed) {
        permute(s->spc, sizeof *s->spc, perm, N, s->seen, tmp);
        permute(s->rad, sizeof *s->rad, perm, N, s->seen, tmp);
        if (s->poly)
            permute(s->pbody, sizeof *s->pbody, perm, N, s->seen, tmp);
    }
    rgq_permute(s->q, perm, N);
    /* rebuild the lists in the new order (backwards: heads come first) */
    for (int c = 0; c < s->ncell; c++) s->head[c] = -1;
    for (int i = N - 1; i >= 0; i--) {
        int idx[3];
        cell_coords(&s->pt[i], idx);
        cell_insert(s, i, idx[0], idx[1], idx[2]);
    }
}


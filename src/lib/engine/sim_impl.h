/*
 * sim_impl.h - the engine's internal header: struct rg_sim, its records,
 * the cell lists' inline helpers and the functions its files share
 * (prefix rgsi_). Included by the engine's own files only (sim.c, sim_*.c);
 * the file comment of sim.c explains the design.
 *
 * Invariants (rgs_check): every particle sits in the cell list of the cell
 * that contains it (its position in its row's frame, or with neighbour
 * lists its shell centre), is at a time no later than the clock, and has
 * one event in the queue; remembered partners are valid while their
 * collision counters agree.
 */
#ifndef RG_SIM_IMPL_H
#define RG_SIM_IMPL_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "boundary.h"
#include "bump.h"
#include "equeue.h"
#include "law.h"
#include "rng.h"
#include "sim.h"

/* From this N on (about 13 MB of state) the state lies beyond the caches:
 * the cell engine fetches ahead the records of coming events (step), and
 * the particles are sorted at the start and re-sorted along a Morton curve
 * (rgsi_sort_particles). Below it every order costs the same, and the
 * particles keep the order of creation until the first re-sort. */
#define RG_LARGE_N 65536

/* From this N on (a cell index of 4.8 MB in a dilute gas) the automatic
 * cells of a dilute gas are half as wide again (rgsi_auto_cell_width):
 * fewer crossings, each with more candidates, which the batched scans
 * fetch together, pay once the cell heads no longer stay in the caches
 * (docs/bench.md). */
#define RG_WIDE_N 262144

/* Hot per-particle data, one 64-byte record. */
typedef struct {
    rg_vec3 r;   /* position at time t in the frame of its row, [0, L) */
    double t;    /* the particle's own time (since the last re-base) */
    rg_vec3 v;   /* velocity in the frame of its row (v_x - u_row) */
    uint32_t cell;  /* cell coordinates packed as x | y << 10 | z << 20 */
    uint32_t count; /* collisions this particle has had (mod 2^32) */
} particle;
_Static_assert(sizeof(particle) == 64, "a particle fills one cache line");

/* Each particle's event data, one 32-byte record (two to a cache line), so
 * that an event reads and writes one line here rather than one in each of
 * five arrays; it matters once the state leaves the caches (large N). */
typedef struct {
    double coll_t;   /* time of the earliest collision found, or inf */
    double cross_t;  /* time of the next cell crossing */
    int partner;     /* the collision's partner, -1 when none */
    uint32_t pcount; /* the partner's count when it was found */
    signed char cross_dir; /* the crossing's wall: 2 * dim + (1 if moving up) */
} evrec;
_Static_assert(sizeof(evrec) == 32, "two event records a cache line");

struct rg_sim {
    rg_params p;      /* parameters as given */
    rg_material mat;  /* collision parameters, d = 1 */
    rg_law law[2];    /* [0] the contact law p asks for (law.h), [1] the TC
                         model's elastic smooth law; one species */
    int N;            /* number of particles */
    double L[3];      /* box sides along x, y, z (under shear LX = LY:
                         box_check) */
    int nc[3];        /* cells along each axis (>= 3) */
    unsigned nin[3];  /* nc[k] - 2: the interior cells 1 .. nc[k] - 2 are
                         those with (unsigned)(c - 1) < nin[k] */
    int ncell;        /* nc[0] nc[1] nc[2] */
    double w[3];      /* cell widths L[k] / nc[k] */
    double inv_w[3];  /* 1 / w[k] */
    double shear;     /* gamma_dot */
    double vrow;      /* shear w: velocity of one row relative to the next */
    double *u_row;    /* [nc[1]] lab mean flow velocity of each row */
    int off_all[27];  /* neighbour cell offsets of an interior cell, no shear */
    int off_slab[6][9]; /* the slab that enters on a crossing, by wall */
    /* for the scans under shear or at the box's faces, at the current
     * window position (rgsi_xtab_build): for
     * each x cell cx and spec (0: all, 1 + wall: a slab), the offsets from
     * a cell (cx, cy, cz) of the cells the walk lists for it, in the walk's
     * order, as they are when cy and cz are off the box's faces (a cell at
     * the faces adds the wraps of its rows and planes: scan_xtab), and
     * their images (dy + 1) | (wx + 2) << 2 | (dz + 1) << 5; spec t at
     * [xt_row[cx] * XT_ROW + xt_base[t]]. Most x cells share their rows
     * (the same offsets where the windows do not wrap, or wrap alike), so
     * the distinct rows come first: 5 to 11 of them at N 8000 (at most
     * 5.8 kB, against 17 kB for all 33), which stay in the L1 cache. */
    int xt_base[7], xt_n[7];
    int *xt_off;             /* [nc[0] * XT_ROW] */
    unsigned char *xt_code;  /* [nc[0] * XT_ROW] */
    int *xt_row;             /* [nc[0]]: x cell -> its distinct row */
    int *wrap_idx[3];  /* per axis k, [3 nc[k] + 4]: unwrapped cell index
                          cu + nc[k] + 2 -> cell */
    signed char *wrap_img[3]; /* the image (multiple of L[k]) it means */

    particle *pt;     /* [N] hot state */
    rg_vec3 *spin;    /* [N] angular velocities */
    double *last_coll; /* [N] time of each particle's last collision */
    int *orig;        /* [N] the public id of each internal slot */
    unsigned char *seen; /* [N / 8 + 1] scratch bits of the re-sorting */
    uint64_t next_sort; /* collisions at which particles are re-sorted */
    uint64_t sort_every; /* collisions between re-sorts (sort_interval) */
    evrec *ev;        /* [N] remembered collision and crossing */
    int *head;        /* [ncell] first particle of each cell, -1 if none */
    int *next;        /* [N] singly linked cell lists, -1 terminated */
    int *prev;        /* [N + 1] scratch: the re-sorting's permutation, the
                         predecessors read from a raw state */
    rg_equeue *q;     /* N + 1 event ids (N: the window event) */

    double t;         /* current time since the last re-base */
    double t_base;    /* time of the last re-base since the start */
    int kwin;         /* S(t) = kwin w + vrow (t - t_ref), 0 <= kwin < 2 nc
                         (under shear LX = LY: as many x cells as rows,
                         of the same width) */
    double t_ref;     /* time at which S was kwin w exactly */
    double dt_shift;  /* 1 / shear: time between window events */

    uint64_t ncoll;   /* binary collisions processed */
    uint64_t nslide;  /* of which slid (Walton's rule, finite mu) */
    int friction;     /* 1: Walton's rule (finite mu), 0: constant beta */
    uint64_t nevent;  /* events processed, stale ones included */
    int simd;         /* pair-test kernel: 0 one by one, 1 SSE2 pairs */
    char error[320];  /* what the last RG_ERR_STATE was about */

    /* mixtures (mixed 1); with one species none of this is allocated and
     * the monodisperse copies of the prediction run */
    int mixed;        /* 1: species of their own sizes, masses and laws */
    rg_mixture mix;   /* the table (species_of -> species_pub) */
    rg_body body[RG_SPECIES_MAX]; /* each species as the collision sees it */
    rg_contact tc_law; /* the TC model's elastic, frictionless law */
    int *species_pub; /* [N] species of each public id */
    unsigned char *spc; /* [N] species of each internal slot */
    double *rad;      /* [N] radius of each internal slot: contact at
                         rad_i + rad_j */
    double dmax;      /* the largest diameter present (cells >= dmax) */
    /* polydisperse (poly 1, rgs_mixture_is_poly): each particle's own
     * diameter and mass by public id, and its body by slot (the species'
     * body[] is then not used by the collision rule) */
    int poly;
    double *diam_pub, *mass_pub; /* [N] by public id */
    rg_body *pbody;   /* [N] by internal slot */

    /* neighbour lists (nl 1; sim.h rgs_nlist): cells hold the shell
     * centres, positions stay within nl_skin of them (they may lie up to
     * that far outside [0, L)); list entries are j | image << NL_SHIFT */
    int nl;           /* 1: pair candidates from the lists */
    int nl_cap;       /* entries per list (grows when one overflows) */
    double nl_skin;   /* the shell's width beyond the radius */
    double nl_exit2;  /* squared distance from the centre that ends it */
    rg_vec3 *nl_ctr;  /* [N] shell centres, in [0, L) */
    int *nl_n;        /* [N] list lengths */
    uint32_t *nl_list; /* [N * nl_cap] the lists */
    uint32_t *nl_tmp; /* [nl_tmpcap] scratch: a list being built */
    int nl_tmpcap;
    _Alignas(16) double nl_img[27][4]; /* shift of each image: x, y, z, 0 */

    /* walls (walls != 0; docs/walls.md): the floor and the ceiling are
     * partners of their own (ev.partner WALL_FLOOR, WALL_CEIL), predicted
     * with the pairs. Under gravity the engine keeps the particles in the
     * frame that falls with them since the last re-base: there every flight
     * is straight, the pair tests and crossings are those of a box without
     * gravity, and the floor rises through the periodic cells as yfall +
     * g t^2 / 2 (floor_at); a particle's height above the floor is its y
     * less that (mod L), its lab v_y is v_y - g t. rgs_rebase starts a new
     * frame at the lab's velocity: the velocities change by -g t, the
     * positions and cells stay (the floor's offset goes into yfall), so
     * that only the crossings are predicted again. Gravity along x or z
     * (gax 0 or 2) falls along the walls: the frame falls along that axis,
     * every particle shifts alike, so the walls' times are straight-line
     * ones (grav 0) and the walls move at -g t along gax in the frame
     * (do_wall), and the lab's origin lies at sfall + g t^2 / 2 along gax
     * in the frame (fall_at). */
    int walls;           /* rg_walls */
    double LY;           /* floor-to-ceiling height, L - the gap
                            (rgs_wall_gap_params) */
    double wlo;          /* heights are taken in [wlo, wlo + L)
                            (rgb_wall_height): half a diameter below the
                            floor's lowest */
    double ypub;         /* the public y of the floor's rest position:
                            -L/2, and above it by a sine floor's amplitude,
                            so that public positions stay in [-L/2, L/2) */
    double grav;         /* g along -y (0 when gravity pulls along x or z) */
    int gax;             /* the axis gravity pulls along: 0 x, 1 y, 2 z */
    double gside;        /* g along -x or -z (gax 0 or 2), else 0 */
    double gfall;        /* g along whichever axis */
    double gwork;        /* gside: the work gravity did in earlier frames */
    double gjt;          /* gside: sum of the walls' impulses along gax
                            times the frame's time of each, this frame */
    double wall_u[2];    /* x velocity of the floor and of the ceiling */
    double wall_T[2];    /* thermal walls' temperatures */
    rg_contact wall_law; /* flat walls' e, beta, mu */
    rg_contact wall_law_sp[RG_SPECIES_MAX]; /* mixtures: each species'
                            (its own pair law where a field is "same") */
    double wall_visco;   /* > 0: flat walls' e is viscoelastic, of this b
                            (RGL_VISCO_WALL_B), in place of wall_law.e */
    double yfall;        /* the floor's y in the falling frame at its
                            origin, in [0, L) */
    double sfall;        /* gside: the lab origin's coordinate along gax
                            in the falling frame at its origin, in [0, L) */
    double fall_vmax;    /* g t beyond which rgs_step starts a new frame */
    rg_rng wrng;         /* thermal walls' and driving's draws
                            (checkpointed) */
    uint64_t nwall;      /* wall collisions */
    /* white-noise driving (drive > 0): the kick event, queue id N */
    double drive;        /* chi^2 */
    double drive_dt;     /* its interval */
    rg_vec3 *kick;       /* [N] scratch of the kicks */
    int drive_spin;      /* spins kicked too */
    double drive_in;     /* energy the kicks have put in */
    double vib_A, vib_w; /* vibrated floor: amplitude, angular frequency */
    int vib_kind;        /* 0 sine (the floor moves), 1 sawtooth (it
                            strikes at A w from rest) */
    /* bumpy walls (walls RG_WALLS_BUMPY): each wall's bumps, centred in
     * its plane and moving with it (bump_shift); a bump is a partner of
     * its own, WALL_BUMPS - (2 k + wall) for bump k of the floor (wall
     * 0) or the ceiling (1), predicted up to the next cell crossing and
     * again after each (sim.c, bump_best) */
    rg_bumps bump;
    double bump_x0;      /* the ceiling's bumps' offset at time 0 (the
                            floor's: -bump_x0) */
};

#define WALL_FLOOR (-2) /* ev.partner of a coming wall collision */

/* the floor's rest position in the falling frame at time t */
static inline double floor_at(const rg_sim *s, double t)
{
    return s->yfall + 0.5 * s->grav * t * t;
}
#define WALL_CEIL (-3)
#define WALL_BUMPS (-4) /* the first bump partner (struct rg_sim) */

/* the least valid ev.partner */
static inline int partner_min(const rg_sim *s)
{
    if (!s->walls) return -1;
    if (s->walls != RG_WALLS_BUMPY) return WALL_CEIL;
    return WALL_BUMPS - (2 * s->bump.nx * s->bump.nz - 1);
}

/* how far wall k's bumps have moved along x by time t (since the last
 * re-base), in [0, L) */
static inline double bump_shift(const rg_sim *s, int k, double t)
{
    double x = s->wall_u[k] * (s->t_base + t) + (k ? s->bump_x0 : -s->bump_x0);
    return x - s->L[0] * floor(x / s->L[0]);
}

/* gravity along x or z: the lab origin's coordinate along gax in the
 * falling frame at time t, before it is brought into [0, L) */
static inline double fall_at(const rg_sim *s, double t)
{
    return s->sfall + 0.5 * s->gside * t * t;
}

/* component k (0 x, 1 y, 2 z) of v */
static inline double *vec_at(rg_vec3 *v, int k)
{
    return k == 0 ? &v->x : k == 1 ? &v->y : &v->z;
}

/* the radius of the sphere in slot i: the distance of its centre from a
 * wall it touches */
static inline double slot_radius(const rg_sim *s, int i)
{
    return s->mixed ? s->rad[i] : 0.5;
}

/* the sphere in slot i as a body (mass, diameter, kappa) */
static inline rg_body slot_body(const rg_sim *s, int i)
{
    if (!s->mixed) return (rg_body){1.0, 1.0, s->mat.kappa};
    return s->poly ? s->pbody[i] : s->body[s->spc[i]];
}

/* ------------------------------------------------------------------ */
/* cell lists                                                          */

#define CELL_MAX 1023 /* cells per side: coordinates packed in 10 bits */

static inline int cell_of(int x, int y, int z, const int nc[3])
{
    return (z * nc[1] + y) * nc[0] + x;
}

static inline uint32_t cell_pack(int x, int y, int z)
{
    return (uint32_t)x | (uint32_t)y << 10 | (uint32_t)z << 20;
}

/* the particle's cell coordinates */
static inline void cell_coords(const particle *a, int idx[3])
{
    idx[0] = (int)(a->cell & 1023u);
    idx[1] = (int)(a->cell >> 10 & 1023u);
    idx[2] = (int)(a->cell >> 20);
}

static inline int cell_index(const rg_sim *s, const particle *a)
{
    int idx[3];
    cell_coords(a, idx);
    return cell_of(idx[0], idx[1], idx[2], s->nc);
}

static inline void cell_insert(rg_sim *s, int i, int x, int y, int z)
{
    int c = cell_of(x, y, z, s->nc);
    s->pt[i].cell = cell_pack(x, y, z);
    s->next[i] = s->head[c];
    s->head[c] = i;
}

/* The lists are singly linked: a cell holds a particle or two (0.2 at phi
 * 0.01, 1.5 with the lists at 0.45), so finding the link to i from the
 * head costs less than back links would, a cache line more per crossing to
 * read and one of a neighbour to write (docs/bench.md). Always inlined:
 * with two callers (crossings and shell exits) gcc would call it out of
 * line in both. */
static inline __attribute__((always_inline)) void cell_remove(rg_sim *s,
                                                              int i)
{
    int *link = &s->head[cell_index(s, &s->pt[i])];
    while (*link != i) link = &s->next[*link];
    *link = s->next[i];
}

/* the cell along axis k of coordinate x */
static inline int coord_cell(const rg_sim *s, int k, double x)
{
    int c = (int)(x * s->inv_w[k]);
    if (c < 0) c = 0;
    if (c >= s->nc[k]) c = s->nc[k] - 1;
    return c;
}

/* ------------------------------------------------------------------ */
/* time, free flight and the sliding rows (boundary.h on the engine)   */

/* S(t) mod 2L, from the window counter kwin */
static inline double slide2(const rg_sim *s, double t)
{
    return rgb_slide(s->kwin, s->w[0], s->vrow, t, s->t_ref);
}

static inline int kslide(const rg_sim *s)
{
    return rgb_kslide(s->kwin, s->nc[0]);
}

/* s(t) = S mod L, the slide between adjacent rows */
static inline double slide(const rg_sim *s, double t)
{
    return rgb_slide(kslide(s), s->w[0], s->vrow, t, s->t_ref);
}

/* offset of row cy's frame at time t */
static inline double row_offset(const rg_sim *s, int cy, double t)
{
    return rgb_row_offset(cy, s->nc[1], slide2(s, t), s->L[0]);
}

/* particle a's position at time t */
static inline rg_vec3 pos_at(const particle *a, double t)
{
    return rgb_flight_pos(a->r, t - a->t, a->v);
}

/* particle a moved to time t */
static inline void bring_up(particle *a, double t)
{
    rg_vec3 r = pos_at(a, t);
    a->v = rgb_flight_vel(a->v, t - a->t);
    a->r = r;
    a->t = t;
}

/* unwrapped cell cu along axis k in the box, its image in *wraps */
static inline int wrap_cell(const rg_sim *s, int k, int cu, int *wraps)
{
    return rgb_wrap_cell(s->wrap_idx[k], s->wrap_img[k], s->nc[k], cu, wraps);
}

/* ------------------------------------------------------------------ */
/* neighbour cells                                                     */

typedef struct {
    int cell;    /* linear cell index */
    rg_vec3 sr;  /* add to the cell's positions to get the image near i */
    double svx;  /* add to their x velocities (frames of other rows) */
} nb_cell;

#define NB_MAX 33
/* the cells of the seven specs in the x-cell tables (rgsi_xtab_build),
 * each slab padded to 12 (its largest, a y slab) so that its scan has a fixed
 * count: 33 + 6 x 12 */
#define XT_SLAB 12
#define XT_ROW (NB_MAX + 6 * XT_SLAB)
#define XT_OWN (1 | 2 << 2 | 1 << 5) /* the code of dx = dy = dz = 0 */

/* Which neighbour cells to list: offsets lo[k]..hi[k] of z, y and of x in
 * the own row; an x slab (lo[0] == hi[0] = +-1) takes from the windows of
 * the rows above and below only their end cell on that side; xcell lists
 * only that cell of the windows in the rows with offset y (the new cells
 * of a y crossing or a window event). */
typedef struct {
    int lo[3], hi[3];
    int xcell;     /* >= -nc-2: list just this unwrapped x cell in those rows */
} nb_spec;

static const nb_spec NB_ALL = {{-1, -1, -1}, {1, 1, 1}, -1000000};

/* The slab that enters on a crossing of wall 2 k + up: the full block with
 * offset k fixed at -1 or +1. */
static const nb_spec NB_SLAB[6] = {
    {{-1, -1, -1}, {-1, 1, 1}, -1000000}, {{1, -1, -1}, {1, 1, 1}, -1000000},
    {{-1, -1, -1}, {1, -1, 1}, -1000000}, {{-1, 1, -1}, {1, 1, 1}, -1000000},
    {{-1, -1, -1}, {1, 1, -1}, -1000000}, {{-1, -1, 1}, {1, 1, 1}, -1000000},
};

/* Are cell idx's rows and planes free of wraps (y and z off the box's
 * faces)? */
static inline int cell_interior_yz(const rg_sim *s, const int idx[3])
{
    return (unsigned)(idx[1] - 1) < s->nin[1] &&
           (unsigned)(idx[2] - 1) < s->nin[2];
}


/* Is cell idx interior: all its neighbours without a wrap? */
static inline int cell_interior(const rg_sim *s, const int idx[3])
{
    return (unsigned)(idx[0] - 1) < s->nin[0] && cell_interior_yz(s, idx);
}

/* A neighbour-list entry: the partner's slot in the low NL_SHIFT bits (N
 * <= 1e8 < 2^27), the image it is seen through above them: code (wx + 1)
 * + 3 (wy + 1) + 9 (wz + 1) for the shift (wx, wy, wz) L added to its
 * position; the partner's entry for i has the opposite image, 26 - code. */
#define NL_SHIFT 27
#define NL_ID ((1u << NL_SHIFT) - 1u)
#define NL_IMG0 13 /* no shift */

/* new[k] = old[perm[k]] for an array of n elements of size elem, in place,
 * following cycles; seen is scratch of n bits, tmp of elem bytes. */
static inline __attribute__((always_inline)) void
permute(void *base, size_t elem, const int *perm, int n, unsigned char *seen,
        unsigned char *tmp)
{
    unsigned char *b = base;
    memset(seen, 0, (size_t)n / 8 + 1);
    for (int k = 0; k < n; k++) {
        if (seen[k >> 3] & (1u << (k & 7))) continue;
        memcpy(tmp, b + (size_t)k * elem, elem);
        int j = k;
        for (;;) {
            seen[j >> 3] |= (unsigned char)(1u << (j & 7));
            int src = perm[j];
            if (src == k) {
                memcpy(b + (size_t)j * elem, tmp, elem);
                break;
            }
            memcpy(b + (size_t)j * elem, b + (size_t)src * elem, elem);
            j = src;
        }
    }
}

/* ------------------------------------------------------------------ */
/* shared between the engine's files                                   */

/* sim_params.c */
void rgsi_species_by_id(const rg_mixture *m, int N, const int *counts,
                        int *out);
int rgsi_mixture_is_mono(const rg_mixture *m);
void rgsi_mono_params(const rg_params *in, rg_params *out);
double rgsi_poly_volume(const rg_params *p, double *dmax);
double rgsi_mixture_dmax(const rg_mixture *m, const int *counts);
double rgsi_auto_cell_width(double n, int N);

/* sim_cells.c: the neighbour cells of (cx, cy, cz) under spec sp at time t
 * into out[] (returns how many); the scans' tables of offsets */
int rgsi_neighbour_cells(const rg_sim *s, int cx, int cy, int cz,
                         const nb_spec *sp, double t, nb_cell *out);
void rgsi_xtab_build(rg_sim *s);
void rgsi_cell_tables(rg_sim *s);

/* sim_nlist.c: the neighbour lists' storage, building and re-ordering */
int rgsi_nl_grow(rg_sim *s, int cap);
int rgsi_nl_gather(rg_sim *s, int i, int only_above);
int rgsi_nl_link(rg_sim *s, int i, int m);
int rgsi_nl_build_all(rg_sim *s);
void rgsi_nl_permute(rg_sim *s, const int *perm, const int *inv, int rows);
void rgsi_nl_choose(rg_sim *s, const rg_params *p, double *wmin);
int rgsi_nl_alloc(rg_sim *s);

/* sim_sort.c: the particles renumbered in the order of their cells */
uint64_t rgsi_sort_interval(const rg_sim *s);
void rgsi_sort_particles(rg_sim *s, int lists);

/* sim.c: i's next event predicted from scratch (i at the current time);
 * the widest pair-test kernel of the build */
void rgsi_predict(rg_sim *s, int i);
/* i's next crossing predicted again and its event scheduled (i at the
 * current time, its collision kept) */
void rgsi_recross(rg_sim *s, int i);
int rgsi_simd_supported(void);

/* sim_create.c: internal slot i holds particle id (mixtures) */
void rgsi_set_slot(rg_sim *s, int i, int id);
/* sim_create.c: the least distance of the centre of the sphere in slot i,
 * at x, height h above the floor and z, from a bump's surface less its
 * radius (negative: it overlaps one), at time t */
double rgsi_bump_gap(const rg_sim *s, int i, double x, double h, double z,
                     double t);

#endif

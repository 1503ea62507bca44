/*
 * test_h5md.c - the H5MD trajectory writer and reader (h5md.h) alone:
 * frames read back bit for bit with their species, sizes and box;
 * reopening trims to the frames kept and appends after them; a file with
 * fewer frames than kept, another N, a file that is not HDF5, an existing
 * file for a fresh one and a path in no directory are refused with a line.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "h5md.h"
#include "harness.h"

#define NP 7

/* Frame k of a mixture of two species, values of "high entropy". */
typedef struct {
    rg_vec3 r[NP], v[NP], w[NP];
    int spec[NP];
    rgxw_frame f;
} frame_buf;

/* The sides of the frames make_frame builds (a cube unless a test says) */
static double frame_box[3] = {6.125, 6.125, 6.125};

static void make_frame(frame_buf *b, int k)
{
    memset(b, 0, sizeof *b);
    for (int i = 0; i < NP; i++) {
        double s = 0.173 * (i + 1) + 1.385 * k;
        b->r[i] = rgv_make(sin(s) * 2.1, cos(s) * 1.7, sin(2 * s) * 0.9);
        b->v[i] = rgv_make(0.31 * s, -0.27 * k, 1.0 / (s + 1));
        b->w[i] = rgv_make(-s, 0.5 * s * s, 3.25);
        b->spec[i] = i % 3 == 0;
    }
    rgxw_frame *f = &b->f;
    f->N = NP;
    for (int a = 0; a < 3; a++) f->box[a] = frame_box[a];
    f->r = b->r, f->v = b->v, f->w = b->w;
    f->time = 0.75 * k + 0.01;
    f->shear = 1.0;
    f->shear_offset = fmod(1.9 * k, f->box[0]);
    f->kappa = 0.4;
    f->mu = HUGE_VAL;
    f->nspecies = 2;
    f->species = b->spec;
    f->name[0] = "small";
    f->name[1] = "big";
    f->diameter[0] = 1.0, f->diameter[1] = 1.5;
    f->mass[0] = 1.0, f->mass[1] = 3.375;
}

static rgh5_info info_of(void)
{
    rgh5_info in;
    memset(&in, 0, sizeof in);
    in.creator_version = "test";
    in.author = "tester";
    in.nparam = 2;
    in.param_name[0] = "shear", in.param_value[0] = 1.0;
    in.param_name[1] = "kappa", in.param_value[1] = 0.4;
    return in;
}

static char dir[256];

static void path_in(char *buf, size_t len, const char *name)
{
    snprintf(buf, len, "%s/%s", dir, name);
}

/* n frames 0..n-1 into a fresh file at path. */
static void write_frames(const char *path, int n)
{
    frame_buf b;
    make_frame(&b, 0);
    rgh5_info in = info_of();
    char err[512];
    rgh5 *h = NULL;
    CHECK(rgh5_open(path, &b.f, &in, 1, 0, &h, err, sizeof err) == RG_OK,
          "%s", err);
    for (int k = 0; h && k < n; k++) {
        make_frame(&b, k);
        CHECK(rgh5_append(h, &b.f, 1000 + 10 * k, err, sizeof err) == RG_OK,
              "%s", err);
    }
    CHECK(rgh5_close(h, err, sizeof err) == RG_OK, "%s", err);
}

/* Frame k of the file equals make_frame(k); 0 or 1. */
static int frame_is(rgh5 *h, size_t k, int want)
{
    frame_buf b;
    make_frame(&b, want);
    rgx_config x;
    char err[512];
    if (rgh5_read(h, k, &x, err, sizeof err) != RG_OK) return 0;
    int same = x.N == NP && x.box[0] == b.f.box[0] &&
               x.box[1] == b.f.box[1] && x.box[2] == b.f.box[2] &&
               x.time == b.f.time &&
               x.shear_offset == b.f.shear_offset && x.shear == 1.0 &&
               x.kappa == 0.4 && isnan(x.mu) && x.nkind == 2 &&
               strcmp(x.kind_name[1], "big") == 0 &&
               x.kind_radius[1] == 0.75 && x.kind_mass[1] == 3.375 && !x.poly;
    for (int i = 0; same && i < NP; i++)
        same = memcmp(&x.r[i], &b.r[i], sizeof x.r[i]) == 0 &&
               memcmp(&x.v[i], &b.v[i], sizeof x.v[i]) == 0 &&
               memcmp(&x.w[i], &b.w[i], sizeof x.w[i]) == 0 &&
               x.kind[i] == b.spec[i];
    rgx_free(&x);
    return same;
}

static void round_trip(void)
{
    char path[300], err[512];
    path_in(path, sizeof path, "a.h5");
    write_frames(path, 5);
    rgh5 *h = NULL;
    CHECK(rgh5_read_open(path, &h, err, sizeof err) == RG_OK, "%s", err);
    if (!h) return;
    CHECK(rgh5_frames(h) == 5, "%zu frames, want 5", rgh5_frames(h));
    for (size_t k = 0; k < 5; k++)
        CHECK(frame_is(h, k, (int)k), "frame %zu differs", k);
    rgx_config x;
    CHECK(rgh5_read(h, 5, &x, err, sizeof err) != RG_OK, "frame 5 read");
    rgh5_close(h, err, sizeof err);
}

/* A box of sides LX != LY != LZ: box/edges are the three sides, and each
 * frame reads back with them. */
static void box_sides(void)
{
    char path[300], err[512];
    path_in(path, sizeof path, "box.h5");
    frame_box[0] = 6.125, frame_box[1] = 8.5, frame_box[2] = 5.25;
    write_frames(path, 3);
    rgh5 *h = NULL;
    CHECK(rgh5_read_open(path, &h, err, sizeof err) == RG_OK, "%s", err);
    for (size_t k = 0; h && k < 3; k++)
        CHECK(frame_is(h, k, (int)k), "frame %zu differs", k);
    rgx_config x;
    if (h && rgh5_read(h, 0, &x, err, sizeof err) == RG_OK) {
        CHECK(x.box[0] == 6.125 && x.box[1] == 8.5 && x.box[2] == 5.25,
              "edges %g %g %g", x.box[0], x.box[1], x.box[2]);
        rgx_free(&x);
    }
    rgh5_close(h, err, sizeof err);
    frame_box[0] = frame_box[1] = frame_box[2] = 6.125;
}

static void reopen_trims(void)
{
    char path[300], err[512];
    path_in(path, sizeof path, "b.h5");
    write_frames(path, 6);
    frame_buf b;
    make_frame(&b, 0);
    rgh5_info in = info_of();
    rgh5 *h = NULL;
    /* a checkpoint that saw 3: frames 3..5 go, new ones follow */
    CHECK(rgh5_open(path, &b.f, &in, 0, 3, &h, err, sizeof err) == RG_OK,
          "%s", err);
    if (!h) return;
    CHECK(rgh5_frames(h) == 3, "%zu frames after the trim", rgh5_frames(h));
    make_frame(&b, 9);
    CHECK(rgh5_append(h, &b.f, 99, err, sizeof err) == RG_OK, "%s", err);
    rgh5_close(h, err, sizeof err);
    CHECK(rgh5_read_open(path, &h, err, sizeof err) == RG_OK, "%s", err);
    if (!h) return;
    CHECK(rgh5_frames(h) == 4, "%zu frames, want 4", rgh5_frames(h));
    CHECK(frame_is(h, 2, 2) && frame_is(h, 3, 9), "frames 2, 3 differ");
    rgh5_close(h, err, sizeof err);
    /* more kept than there are: refused, the file as it was */
    make_frame(&b, 0);
    CHECK(rgh5_open(path, &b.f, &in, 0, 5, &h, err, sizeof err) == RG_ERR_IO &&
              strstr(err, "frames are lost"),
          "5 of 4 frames kept: %s", err);
    CHECK(rgh5_read_open(path, &h, err, sizeof err) == RG_OK &&
              rgh5_frames(h) == 4,
          "the refused file changed");
    rgh5_close(h, err, sizeof err);
    /* trimmed with no frame after it (a resumed run already at its end) */
    CHECK(rgh5_open(path, &b.f, &in, 0, 2, &h, err, sizeof err) == RG_OK,
          "%s", err);
    rgh5_close(h, err, sizeof err);
    CHECK(rgh5_read_open(path, &h, err, sizeof err) == RG_OK &&
              rgh5_frames(h) == 2,
          "not trimmed to 2 frames");
    rgh5_close(h, err, sizeof err);
    /* another N */
    b.f.N = NP - 1;
    CHECK(rgh5_open(path, &b.f, &in, 0, 1, &h, err, sizeof err) == RG_ERR_IO &&
              strstr(err, "not this run's"),
          "another N: %s", err);
}

static void refusals(void)
{
    char path[300], err[512];
    frame_buf b;
    make_frame(&b, 0);
    rgh5_info in = info_of();
    rgh5 *h = NULL;
    path_in(path, sizeof path, "c.h5");
    write_frames(path, 1);
    CHECK(rgh5_open(path, &b.f, &in, 1, 0, &h, err, sizeof err) == RG_ERR_IO &&
              strstr(err, "exists") && !strchr(err, '\n'),
          "an existing file: %s", err);
    path_in(path, sizeof path, "no/dir/d.h5");
    CHECK(rgh5_open(path, &b.f, &in, 1, 0, &h, err, sizeof err) == RG_ERR_IO &&
              strstr(err, "no/dir/d.h5"),
          "no directory: %s", err);
    path_in(path, sizeof path, "text.h5");
    FILE *f = fopen(path, "w");
    if (f) {
        fputs("not hdf5\n", f);
        fclose(f);
    }
    CHECK(rgh5_read_open(path, &h, err, sizeof err) == RG_ERR_FORMAT &&
              strstr(err, "not an HDF5 file"),
          "a text file: %s", err);
    CHECK(rgh5_open(path, &b.f, &in, 0, 0, &h, err, sizeof err) == RG_ERR_IO,
          "resuming a text file: %s", err);
    path_in(path, sizeof path, "none.h5");
    CHECK(rgh5_read_open(path, &h, err, sizeof err) == RG_ERR_MISSING,
          "a missing file: %s", err);
}

int main(int argc, char **argv)
{
    snprintf(dir, sizeof dir, "%s/rg-h5md-XXXXXX",
             getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    static const rgt_case cases[] = {
        {"round_trip", round_trip},
        {"box_sides", box_sides},
        {"reopen_trims", reopen_trims},
        {"refusals", refusals},
    };
    int rc = rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) rc = 1;
    return rc;
}

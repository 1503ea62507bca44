/*
 * h5md.c - H5MD trajectories (see h5md.h), through the HDF5 C library.
 *
 * Every frame-indexed dataset is extendible along its first axis; a frame
 * is appended by growing each of them by one and writing the new row, the
 * step and time datasets once (the other elements hard-link them), then
 * flushing. Reading opens the same paths and fills an rgx_config.
 */
#include "h5md.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <hdf5.h>

#define P_ALL "/particles/all"
#define P_STEP P_ALL "/position/step"
#define P_TIME P_ALL "/position/time"
#define P_LE "/observables/lees_edwards_offset"
#define P_PARAMS "/parameters/roughgas"
#define CHUNK_N 65536 /* particles in one chunk of a frame */
#define DEFLATE 4     /* deflate level: most of the gain of 9, faster */

/* The frame-indexed datasets, in the order appended. */
enum { D_STEP, D_TIME, D_POS, D_VEL, D_SPIN, D_LE, D_COUNT };
static const char *const dpath[D_COUNT] = {
    P_STEP, P_TIME, P_ALL "/position/value", P_ALL "/velocity/value",
    P_ALL "/spin/value", P_LE "/value"};

struct rgh5 {
    hid_t file;
    hid_t d[D_COUNT];  /* open datasets (reading: all but none absent) */
    char path[1024];   /* for messages */
    int N;
    size_t frames;     /* frames in every dataset */
    int writing;
    double *buf;       /* [3 N] one frame's vectors */
    /* reading: the fixed part */
    double box[3];     /* box/edges: LX, LY, LZ */
    double shear, kappa, e, beta, mu, walls;
    int nspecies;
    char names[RGX_KINDS][32];
    int *species;      /* [N] */
    double *diameter, *mass; /* [N] */
};

/* HDF5 prints its error stack unless told not to; each entry point turns
 * the printing off and restores whatever the caller had. */
typedef struct {
    H5E_auto2_t fn;
    void *data;
} quiet_t;

static quiet_t quiet_on(void)
{
    quiet_t q;
    H5Eget_auto2(H5E_DEFAULT, &q.fn, &q.data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    return q;
}

static void quiet_off(quiet_t q) { H5Eset_auto2(H5E_DEFAULT, q.fn, q.data); }

static rg_status fail(char *err, size_t len, const char *path, const char *what)
{
    snprintf(err, len, "trajectory %s: %s", path, what);
    return RG_ERR_IO;
}

/* ------------------------------------------------------------------ */
/* small writers                                                       */

static int attr_string(hid_t obj, const char *name, const char *value)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    hid_t s = H5Screate(H5S_SCALAR);
    int bad = t < 0 || s < 0 || H5Tset_size(t, strlen(value) + 1) < 0 ||
              H5Tset_strpad(t, H5T_STR_NULLTERM) < 0;
    hid_t a = bad ? -1 : H5Acreate2(obj, name, t, s, H5P_DEFAULT, H5P_DEFAULT);
    bad = bad || a < 0 || H5Awrite(a, t, value) < 0;
    if (a >= 0) H5Aclose(a);
    if (s >= 0) H5Sclose(s);
    if (t >= 0) H5Tclose(t);
    return bad ? -1 : 0;
}

/* An attribute of n fixed-length strings (boundary, species names). */
static int attr_strings(hid_t obj, const char *name, const char *const *v,
                        size_t n)
{
    size_t w = 1;
    for (size_t k = 0; k < n; k++)
        if (strlen(v[k]) + 1 > w) w = strlen(v[k]) + 1;
    char *buf = calloc(n ? n : 1, w);
    if (!buf) return -1;
    for (size_t k = 0; k < n; k++) memcpy(buf + k * w, v[k], strlen(v[k]));
    hsize_t dim = n;
    hid_t t = H5Tcopy(H5T_C_S1);
    hid_t s = H5Screate_simple(1, &dim, NULL);
    int bad = t < 0 || s < 0 || H5Tset_size(t, w) < 0 ||
              H5Tset_strpad(t, H5T_STR_NULLTERM) < 0;
    hid_t a = bad ? -1 : H5Acreate2(obj, name, t, s, H5P_DEFAULT, H5P_DEFAULT);
    bad = bad || a < 0 || H5Awrite(a, t, buf) < 0;
    if (a >= 0) H5Aclose(a);
    if (s >= 0) H5Sclose(s);
    if (t >= 0) H5Tclose(t);
    free(buf);
    return bad ? -1 : 0;
}

static int attr_ints(hid_t obj, const char *name, const int *v, hsize_t n)
{
    hid_t s = n ? H5Screate_simple(1, &n, NULL) : H5Screate(H5S_SCALAR);
    hid_t a = s < 0 ? -1
                    : H5Acreate2(obj, name, H5T_STD_I32LE, s, H5P_DEFAULT,
                                 H5P_DEFAULT);
    int bad = a < 0 || H5Awrite(a, H5T_NATIVE_INT, v) < 0;
    if (a >= 0) H5Aclose(a);
    if (s >= 0) H5Sclose(s);
    return bad ? -1 : 0;
}

static int attr_double(hid_t obj, const char *name, double v)
{
    hid_t s = H5Screate(H5S_SCALAR);
    hid_t a = s < 0 ? -1
                    : H5Acreate2(obj, name, H5T_IEEE_F64LE, s, H5P_DEFAULT,
                                 H5P_DEFAULT);
    int bad = a < 0 || H5Awrite(a, H5T_NATIVE_DOUBLE, &v) < 0;
    if (a >= 0) H5Aclose(a);
    if (s >= 0) H5Sclose(s);
    return bad ? -1 : 0;
}

/* A group at path, with the groups above it. */
static hid_t group_make(hid_t file, const char *path)
{
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    if (lcpl < 0) return -1;
    H5Pset_create_intermediate_group(lcpl, 1);
    hid_t g = H5Gcreate2(file, path, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    H5Pclose(lcpl);
    return g;
}

/* A fixed dataset of n values (type: the file's; mem: the buffer's). */
static int fixed_write(hid_t file, const char *path, hid_t type, hid_t mem,
                       hsize_t n, const void *v)
{
    hid_t s = H5Screate_simple(1, &n, NULL);
    hid_t d = s < 0 ? -1
                    : H5Dcreate2(file, path, type, s, H5P_DEFAULT, H5P_DEFAULT,
                                 H5P_DEFAULT);
    int bad = d < 0 || H5Dwrite(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0;
    if (d >= 0) H5Dclose(d);
    if (s >= 0) H5Sclose(s);
    return bad ? -1 : 0;
}

/* An empty extendible dataset [0][...]: rank 1 (step, time, the offset) or
 * 3 ([F][N][3]), chunked and, for the vectors, compressed. */
static hid_t series_make(hid_t file, const char *path, hid_t type, int rank,
                         hsize_t N)
{
    hsize_t dims[3] = {0, N, 3};
    hsize_t maxd[3] = {H5S_UNLIMITED, N, 3};
    hsize_t chunk[3] = {rank == 1 ? 1024 : 1, N < CHUNK_N ? N : CHUNK_N, 3};
    hid_t s = H5Screate_simple(rank, dims, maxd);
    hid_t p = H5Pcreate(H5P_DATASET_CREATE);
    int bad = s < 0 || p < 0 || H5Pset_chunk(p, rank, chunk) < 0;
    if (!bad && rank == 3)
        bad = H5Pset_shuffle(p) < 0 || H5Pset_deflate(p, DEFLATE) < 0;
    hid_t d = bad ? -1
                  : H5Dcreate2(file, path, type, s, H5P_DEFAULT, p,
                               H5P_DEFAULT);
    if (p >= 0) H5Pclose(p);
    if (s >= 0) H5Sclose(s);
    return d;
}

/* step and time of an element: hard links to the position's */
static int link_clock(hid_t file, const char *group)
{
    char a[256], b[256];
    snprintf(a, sizeof a, "%s/step", group);
    snprintf(b, sizeof b, "%s/time", group);
    return H5Lcreate_hard(file, P_STEP, file, a, H5P_DEFAULT, H5P_DEFAULT) < 0 ||
                   H5Lcreate_hard(file, P_TIME, file, b, H5P_DEFAULT,
                                  H5P_DEFAULT) < 0
               ? -1
               : 0;
}

/* The h5md group: version, author, creator. */
static int write_h5md(hid_t file, const rgh5_info *info)
{
    static const int version[2] = {1, 1};
    hid_t g = H5Gcreate2(file, "/h5md", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int bad = g < 0 || attr_ints(g, "version", version, 2) < 0;
    if (g >= 0) H5Gclose(g);
    hid_t a = bad ? -1 : group_make(file, "/h5md/author");
    const char *who = info->author && *info->author ? info->author : "unknown";
    bad = bad || a < 0 || attr_string(a, "name", who) < 0;
    if (a >= 0) H5Gclose(a);
    hid_t c = bad ? -1 : group_make(file, "/h5md/creator");
    bad = bad || c < 0 || attr_string(c, "name", "roughgas") < 0 ||
          attr_string(c, "version", info->creator_version) < 0;
    if (c >= 0) H5Gclose(c);
    return bad ? -1 : 0;
}

/* The box: dimension, boundary, edges (the periodic cell's sides LX, LY,
 * LZ; between walls y is not periodic and LY is the floor-to-ceiling
 * height the frame gives). */
static int write_box(hid_t file, const double box[3], int walled)
{
    static const int three = 3;
    const char *bnd[3] = {"periodic", walled ? "none" : "periodic",
                          "periodic"};
    double edges[3] = {box[0], box[1], box[2]};
    hid_t g = group_make(file, P_ALL "/box");
    int bad = g < 0 || attr_ints(g, "dimension", &three, 0) < 0 ||
              attr_strings(g, "boundary", bnd, 3) < 0;
    if (g >= 0) H5Gclose(g);
    return bad || fixed_write(file, P_ALL "/box/edges", H5T_IEEE_F64LE,
                              H5T_NATIVE_DOUBLE, 3, edges) < 0
               ? -1
               : 0;
}

/* species, diameter, mass of every particle, from the first frame. */
static int write_particles(hid_t file, const rgxw_frame *f)
{
    size_t n = (size_t)f->N;
    int *sp = malloc(n * sizeof *sp);
    double *d = malloc(n * sizeof *d), *m = malloc(n * sizeof *m);
    int bad = !sp || !d || !m;
    for (size_t i = 0; !bad && i < n; i++) {
        int k = f->nspecies > 0 ? f->species[i] : 0;
        sp[i] = k;
        d[i] = f->nspecies == 0 ? 1.0
               : f->diameter_of ? f->diameter_of[i]
                                : f->diameter[k];
        m[i] = f->nspecies == 0 ? 1.0 : f->mass_of ? f->mass_of[i] : f->mass[k];
    }
    bad = bad ||
          fixed_write(file, P_ALL "/species", H5T_STD_I32LE, H5T_NATIVE_INT, n,
                      sp) < 0 ||
          fixed_write(file, P_ALL "/diameter", H5T_IEEE_F64LE,
                      H5T_NATIVE_DOUBLE, n, d) < 0 ||
          fixed_write(file, P_ALL "/mass", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                      n, m) < 0;
    if (!bad) {
        const char *one = "S";
        hid_t ds = H5Dopen2(file, P_ALL "/species", H5P_DEFAULT);
        bad = ds < 0 ||
              attr_strings(ds, "names",
                           f->nspecies > 0 ? (const char *const *)f->name : &one,
                           f->nspecies > 0 ? (size_t)f->nspecies : 1) < 0;
        if (ds >= 0) H5Dclose(ds);
    }
    free(sp);
    free(d);
    free(m);
    return bad ? -1 : 0;
}

static int write_params(hid_t file, const rgh5_info *info)
{
    hid_t g = group_make(file, P_PARAMS);
    int bad = g < 0;
    for (int k = 0; !bad && k < info->nparam && k < RGH5_PARAMS_MAX; k++)
        bad = attr_double(g, info->param_name[k], info->param_value[k]) < 0;
    if (!bad && info->walled)
        bad = attr_double(g, "floor_y", info->floor_y) < 0 ||
              attr_double(g, "ceiling_y", info->ceiling_y) < 0;
    if (g >= 0) H5Gclose(g);
    return bad ? -1 : 0;
}

/* The whole layout of a new file, no frame yet. */
static int create_layout(rgh5 *h, const rgxw_frame *f, const rgh5_info *info)
{
    hid_t file = h->file;
    hsize_t N = (hsize_t)f->N;
    if (write_h5md(file, info) < 0 || write_box(file, f->box, f->walled) < 0 ||
        write_particles(file, f) < 0 || write_params(file, info) < 0)
        return -1;
    static const char *const groups[] = {P_ALL "/position", P_ALL "/velocity",
                                         P_ALL "/spin", P_LE};
    for (size_t k = 0; k < 4; k++) {
        hid_t g = group_make(file, groups[k]);
        if (g < 0) return -1;
        H5Gclose(g);
    }
    h->d[D_STEP] = series_make(file, P_STEP, H5T_STD_I64LE, 1, N);
    h->d[D_TIME] = series_make(file, P_TIME, H5T_IEEE_F64LE, 1, N);
    for (int k = D_POS; k <= D_SPIN; k++)
        h->d[k] = series_make(file, dpath[k], H5T_IEEE_F64LE, 3, N);
    h->d[D_LE] = series_make(file, dpath[D_LE], H5T_IEEE_F64LE, 1, N);
    for (int k = 0; k < D_COUNT; k++)
        if (h->d[k] < 0) return -1;
    if (link_clock(file, P_ALL "/velocity") < 0 ||
        link_clock(file, P_ALL "/spin") < 0 || link_clock(file, P_LE) < 0)
        return -1;
    return 0;
}

/* The first-axis length of an open dataset; -1 when unreadable. */
static long long series_len(hid_t d, int rank, hsize_t N)
{
    hid_t s = H5Dget_space(d);
    if (s < 0) return -1;
    hsize_t dims[3] = {0, 0, 0};
    int r = H5Sget_simple_extent_ndims(s);
    int ok = r == rank && H5Sget_simple_extent_dims(s, dims, NULL) == rank;
    H5Sclose(s);
    if (!ok || (rank == 3 && (dims[1] != N || dims[2] != 3))) return -1;
    return (long long)dims[0];
}

static void handle_free(rgh5 *h)
{
    if (!h) return;
    for (int k = 0; k < D_COUNT; k++)
        if (h->d[k] >= 0) H5Dclose(h->d[k]);
    if (h->file >= 0) H5Fclose(h->file);
    free(h->buf);
    free(h->species);
    free(h->diameter);
    free(h->mass);
    free(h);
}

static rgh5 *handle_new(const char *path, int N)
{
    rgh5 *h = calloc(1, sizeof *h);
    if (!h) return NULL;
    h->file = -1;
    for (int k = 0; k < D_COUNT; k++) h->d[k] = -1;
    snprintf(h->path, sizeof h->path, "%s", path);
    h->N = N;
    return h;
}

/* The frame-indexed datasets of an existing file, each of F >= 0 frames
 * (the shortest's count); -1 when one is missing or malformed. */
static long long open_series(rgh5 *h)
{
    long long F = -1;
    for (int k = 0; k < D_COUNT; k++) {
        h->d[k] = H5Dopen2(h->file, dpath[k], H5P_DEFAULT);
        if (h->d[k] < 0) return -1;
        int rank = k >= D_POS && k <= D_SPIN ? 3 : 1;
        long long n = series_len(h->d[k], rank, (hsize_t)h->N);
        if (n < 0) return -1;
        if (F < 0 || n < F) F = n;
    }
    return F;
}

static int read_string_attr(hid_t obj, const char *name, char *out, size_t len)
{
    out[0] = '\0';
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    if (a < 0) return -1;
    hid_t t = H5Tcopy(H5T_C_S1);
    int bad = t < 0 || H5Tset_size(t, len) < 0 ||
              H5Tset_strpad(t, H5T_STR_NULLTERM) < 0 ||
              H5Aread(a, t, out) < 0;
    out[len - 1] = '\0';
    if (t >= 0) H5Tclose(t);
    H5Aclose(a);
    return bad ? -1 : 0;
}

/* The particle count of an existing roughgas file; -1 when it is not one. */
static int file_N(hid_t file)
{
    char who[64];
    hid_t c = H5Gopen2(file, "/h5md/creator", H5P_DEFAULT);
    int ok = c >= 0 && read_string_attr(c, "name", who, sizeof who) == 0 &&
             strcmp(who, "roughgas") == 0;
    if (c >= 0) H5Gclose(c);
    if (!ok) return -1;
    hid_t d = H5Dopen2(file, P_ALL "/species", H5P_DEFAULT);
    if (d < 0) return -1;
    hid_t s = H5Dget_space(d);
    hsize_t n = 0;
    ok = s >= 0 && H5Sget_simple_extent_ndims(s) == 1 &&
         H5Sget_simple_extent_dims(s, &n, NULL) == 1 && n > 0 && n < 1u << 30;
    if (s >= 0) H5Sclose(s);
    H5Dclose(d);
    return ok ? (int)n : -1;
}

/* Every frame-indexed dataset cut (or kept) at F frames. */
static int trim(rgh5 *h, size_t F)
{
    for (int k = 0; k < D_COUNT; k++) {
        hsize_t dims[3] = {F, (hsize_t)h->N, 3};
        if (H5Dset_extent(h->d[k], dims) < 0) return -1;
    }
    h->frames = F;
    return 0;
}

rg_status rgh5_open(const char *path, const rgxw_frame *first,
                    const rgh5_info *info, int fresh, size_t keep, rgh5 **out,
                    char *err, size_t len)
{
    *out = NULL;
    quiet_t q = quiet_on();
    rgh5 *h = handle_new(path, first->N);
    rg_status st = RG_OK;
    int created = 0; /* a file of this call's, removed on failure */
    if (!h) {
        quiet_off(q);
        snprintf(err, len, "out of memory");
        return RG_ERR_NOMEM;
    }
    h->writing = 1;
    h->buf = malloc(3 * (size_t)first->N * sizeof *h->buf);
    if (!h->buf) {
        st = RG_ERR_NOMEM;
        snprintf(err, len, "out of memory for a frame of N = %d", first->N);
    } else if (fresh) {
        h->file = H5Fcreate(path, H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
        if (h->file < 0) {
            struct stat sb;
            st = fail(err, len, path,
                      stat(path, &sb) == 0 ? "exists (a new run does not write "
                                             "over it)"
                                           : "cannot be created");
        } else if ((created = 1, create_layout(h, first, info) < 0) ||
                   H5Fflush(h->file, H5F_SCOPE_GLOBAL) < 0) {
            st = fail(err, len, path, "cannot write the layout");
        }
    } else {
        struct stat sb;
        h->file = stat(path, &sb) == 0
                      ? H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT)
                      : -1;
        long long F = -1;
        if (h->file < 0)
            st = fail(err, len, path,
                      stat(path, &sb) != 0 ? "no such file to resume"
                                           : "not an HDF5 file, not "
                                             "writable, or locked by "
                                             "another process");
        else if (file_N(h->file) != first->N ||
                 (F = open_series(h)) < 0)
            st = fail(err, len, path,
                      "not this run's trajectory (another creator, N or "
                      "layout)");
        else if ((size_t)F < keep) {
            char why[200];
            snprintf(why, sizeof why,
                     "has %lld frames, the checkpoint %zu: frames are lost",
                     F, keep);
            st = fail(err, len, path, why);
        } else if (trim(h, keep) < 0 || H5Fflush(h->file, H5F_SCOPE_GLOBAL) < 0) {
            st = fail(err, len, path, "cannot trim it to the checkpoint's "
                                      "frames");
        }
    }
    if (st != RG_OK) {
        handle_free(h);
        if (created) remove(path); /* a half-made file of our own */
        quiet_off(q);
        return st;
    }
    quiet_off(q);
    *out = h;
    return RG_OK;
}

/* Grow dataset k by one frame and write row F of it from v. */
/* Frame f of dataset k (rank 3 for the vectors, else 1) from wv to the
 * file, or from the file into rv (wv NULL). */
static int row_io(rgh5 *h, int k, hsize_t f, hid_t mem, const void *wv,
                  void *rv)
{
    int rank = k >= D_POS && k <= D_SPIN ? 3 : 1;
    hsize_t N = (hsize_t)h->N;
    hsize_t start[3] = {f, 0, 0}, count[3] = {1, N, 3};
    hid_t fs = H5Dget_space(h->d[k]);
    hid_t ms = H5Screate_simple(rank, count, NULL);
    int bad = fs < 0 || ms < 0 ||
              H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count,
                                  NULL) < 0 ||
              (wv ? H5Dwrite(h->d[k], mem, ms, fs, H5P_DEFAULT, wv)
                  : H5Dread(h->d[k], mem, ms, fs, H5P_DEFAULT, rv)) < 0;
    if (ms >= 0) H5Sclose(ms);
    if (fs >= 0) H5Sclose(fs);
    return bad ? -1 : 0;
}

static int append_row(rgh5 *h, int k, hid_t mem, const void *v)
{
    hsize_t F = h->frames, dims[3] = {F + 1, (hsize_t)h->N, 3};
    if (H5Dset_extent(h->d[k], dims) < 0) return -1;
    return row_io(h, k, F, mem, v, NULL);
}

static const double *pack(rgh5 *h, const rg_vec3 *a)
{
    for (int i = 0; i < h->N; i++) {
        h->buf[3 * i] = a[i].x;
        h->buf[3 * i + 1] = a[i].y;
        h->buf[3 * i + 2] = a[i].z;
    }
    return h->buf;
}

rg_status rgh5_append(rgh5 *h, const rgxw_frame *f, int64_t step, char *err,
                      size_t len)
{
    if (f->N != h->N) {
        snprintf(err, len, "trajectory %s: a frame of N = %d in a file of %d",
                 h->path, f->N, h->N);
        return RG_ERR_PARAM;
    }
    quiet_t q = quiet_on();
    int bad = append_row(h, D_STEP, H5T_NATIVE_INT64, &step) < 0 ||
              append_row(h, D_TIME, H5T_NATIVE_DOUBLE, &f->time) < 0 ||
              append_row(h, D_POS, H5T_NATIVE_DOUBLE, pack(h, f->r)) < 0 ||
              append_row(h, D_VEL, H5T_NATIVE_DOUBLE, pack(h, f->v)) < 0 ||
              append_row(h, D_SPIN, H5T_NATIVE_DOUBLE, pack(h, f->w)) < 0 ||
              append_row(h, D_LE, H5T_NATIVE_DOUBLE, &f->shear_offset) < 0 ||
              H5Fflush(h->file, H5F_SCOPE_GLOBAL) < 0;
    quiet_off(q);
    if (bad) {
        char why[96];
        snprintf(why, sizeof why, "cannot write frame %zu (disk full?)",
                 h->frames);
        return fail(err, len, h->path, why);
    }
    h->frames++;
    return RG_OK;
}

size_t rgh5_frames(const rgh5 *h) { return h->frames; }

rg_status rgh5_close(rgh5 *h, char *err, size_t len)
{
    if (!h) return RG_OK;
    quiet_t q = quiet_on();
    int bad = h->writing && H5Fflush(h->file, H5F_SCOPE_GLOBAL) < 0;
    rg_status st = bad ? fail(err, len, h->path, "cannot flush it") : RG_OK;
    handle_free(h);
    quiet_off(q);
    return st;
}

/* ------------------------------------------------------------------ */
/* reading                                                             */

static int read_fixed(hid_t file, const char *path, hid_t mem, hsize_t n,
                      void *v)
{
    hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
    if (d < 0) return -1;
    hid_t s = H5Dget_space(d);
    hsize_t m = 0;
    int bad = s < 0 || H5Sget_simple_extent_ndims(s) != 1 ||
              H5Sget_simple_extent_dims(s, &m, NULL) != 1 || m != n ||
              H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0;
    if (s >= 0) H5Sclose(s);
    H5Dclose(d);
    return bad ? -1 : 0;
}

static double param_of(hid_t g, const char *name)
{
    double v = NAN;
    if (g < 0 || H5Aexists(g, name) <= 0) return NAN;
    hid_t a = H5Aopen(g, name, H5P_DEFAULT);
    if (a < 0) return NAN;
    if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) < 0) v = NAN;
    H5Aclose(a);
    return v;
}

/* The species' names (the names attribute of particles/all/species). */
static int read_names(rgh5 *h)
{
    hid_t d = H5Dopen2(h->file, P_ALL "/species", H5P_DEFAULT);
    hid_t a = d < 0 ? -1 : H5Aopen(d, "names", H5P_DEFAULT);
    hid_t s = a < 0 ? -1 : H5Aget_space(a);
    hsize_t n = 0;
    int bad = s < 0 || H5Sget_simple_extent_ndims(s) != 1 ||
              H5Sget_simple_extent_dims(s, &n, NULL) != 1 || n < 1 ||
              n > RGX_KINDS;
    char buf[RGX_KINDS][32];
    hid_t t = bad ? -1 : H5Tcopy(H5T_C_S1);
    bad = bad || t < 0 || H5Tset_size(t, 32) < 0 ||
          H5Tset_strpad(t, H5T_STR_NULLTERM) < 0 || H5Aread(a, t, buf) < 0;
    for (hsize_t k = 0; !bad && k < n; k++) {
        buf[k][31] = '\0';
        memcpy(h->names[k], buf[k], sizeof h->names[k]);
    }
    h->nspecies = bad ? 0 : (int)n;
    if (t >= 0) H5Tclose(t);
    if (s >= 0) H5Sclose(s);
    if (a >= 0) H5Aclose(a);
    if (d >= 0) H5Dclose(d);
    return bad ? -1 : 0;
}

static int read_fixed_part(rgh5 *h)
{
    size_t n = (size_t)h->N;
    h->species = malloc(n * sizeof *h->species);
    h->diameter = malloc(n * sizeof *h->diameter);
    h->mass = malloc(n * sizeof *h->mass);
    h->buf = malloc(3 * n * sizeof *h->buf);
    if (!h->species || !h->diameter || !h->mass || !h->buf) return -1;
    double edges[3];
    if (read_fixed(h->file, P_ALL "/species", H5T_NATIVE_INT, n, h->species) <
            0 ||
        read_fixed(h->file, P_ALL "/diameter", H5T_NATIVE_DOUBLE, n,
                   h->diameter) < 0 ||
        read_fixed(h->file, P_ALL "/mass", H5T_NATIVE_DOUBLE, n, h->mass) < 0 ||
        read_fixed(h->file, P_ALL "/box/edges", H5T_NATIVE_DOUBLE, 3, edges) <
            0 ||
        read_names(h) < 0)
        return -1;
    for (int a = 0; a < 3; a++) {
        if (!(edges[a] > 0.0) || !isfinite(edges[a])) return -1;
        h->box[a] = edges[a];
    }
    for (size_t i = 0; i < n; i++)
        if (h->species[i] < 0 || h->species[i] >= h->nspecies ||
            !(h->diameter[i] > 0) || !(h->mass[i] > 0))
            return -1;
    hid_t g = H5Gopen2(h->file, P_PARAMS, H5P_DEFAULT);
    h->shear = param_of(g, "shear");
    h->kappa = param_of(g, "kappa");
    h->e = param_of(g, "e");
    h->beta = param_of(g, "beta");
    h->mu = param_of(g, "mu");
    h->walls = param_of(g, "walls");
    if (g >= 0) H5Gclose(g);
    return 0;
}

rg_status rgh5_read_open(const char *path, rgh5 **out, char *err, size_t len)
{
    *out = NULL;
    struct stat sb;
    if (stat(path, &sb) != 0) {
        snprintf(err, len, "trajectory %s: no such file", path);
        return RG_ERR_MISSING;
    }
    quiet_t q = quiet_on();
    rgh5 *h = handle_new(path, 0);
    if (!h) {
        quiet_off(q);
        snprintf(err, len, "out of memory");
        return RG_ERR_NOMEM;
    }
    h->file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    const char *why = NULL;
    long long F = -1;
    if (h->file < 0)
        why = "not an HDF5 file, or locked by the run writing it";
    else if ((h->N = file_N(h->file)) < 1)
        why = "not a trajectory of roughgas (h5md/creator, particles/all/species)";
    else if ((F = open_series(h)) < 0)
        why = "no position, velocity, spin or lees_edwards_offset series of N "
              "particles";
    else if (read_fixed_part(h) < 0)
        why = "unreadable or invalid species, diameter, mass or box";
    quiet_off(q);
    if (why) {
        snprintf(err, len, "trajectory %s: %s", path, why);
        handle_free(h);
        return RG_ERR_FORMAT;
    }
    h->frames = (size_t)F;
    *out = h;
    return RG_OK;
}

static int read_row(rgh5 *h, int k, size_t f, hid_t mem, void *v)
{
    return row_io(h, k, (hsize_t)f, mem, NULL, v);
}

static int read_vectors(rgh5 *h, int k, size_t f, rg_vec3 *a)
{
    if (read_row(h, k, f, H5T_NATIVE_DOUBLE, h->buf) < 0) return -1;
    for (int i = 0; i < h->N; i++)
        a[i] = rgv_make(h->buf[3 * i], h->buf[3 * i + 1], h->buf[3 * i + 2]);
    return 0;
}

/* The kinds of x as xyzread.h gives them: one per species, its radius and
 * mass those of its first particle (polydisperse, poly 1: the means, every
 * particle keeping its own). */
static void kinds_of(const rgh5 *h, rgx_config *x)
{
    int n = h->nspecies;
    x->nkind = n;
    double sum_r[RGX_KINDS] = {0}, sum_m[RGX_KINDS] = {0};
    int count[RGX_KINDS] = {0}, first[RGX_KINDS];
    for (int a = 0; a < n; a++) first[a] = -1;
    x->poly = 0;
    for (int i = 0; i < h->N; i++) {
        int a = h->species[i];
        x->kind[i] = a;
        x->radius[i] = 0.5 * h->diameter[i];
        x->mass[i] = h->mass[i];
        if (first[a] < 0) first[a] = i;
        else if (h->diameter[i] != h->diameter[first[a]] ||
                 h->mass[i] != h->mass[first[a]])
            x->poly = 1;
        sum_r[a] += x->radius[i];
        sum_m[a] += x->mass[i];
        count[a]++;
    }
    for (int a = 0; a < n; a++) {
        snprintf(x->kind_name[a], sizeof x->kind_name[a], "%s", h->names[a]);
        int i = first[a] >= 0 ? first[a] : 0;
        x->kind_radius[a] = x->poly && count[a] ? sum_r[a] / count[a]
                                                : 0.5 * h->diameter[i];
        x->kind_mass[a] = x->poly && count[a] ? sum_m[a] / count[a]
                                              : h->mass[i];
    }
}

rg_status rgh5_read(rgh5 *h, size_t k, rgx_config *x, char *err, size_t len)
{
    memset(x, 0, sizeof *x);
    if (k >= h->frames) {
        snprintf(err, len, "trajectory %s: no frame %zu (%zu frames)",
                 h->path, k, h->frames);
        return RG_ERR_PARAM;
    }
    size_t n = (size_t)h->N;
    x->N = h->N;
    for (int a = 0; a < 3; a++) x->box[a] = h->box[a];
    x->r = malloc(n * sizeof *x->r);
    x->v = malloc(n * sizeof *x->v);
    x->w = malloc(n * sizeof *x->w);
    x->kind = malloc(n * sizeof *x->kind);
    x->radius = malloc(n * sizeof *x->radius);
    x->mass = malloc(n * sizeof *x->mass);
    if (!x->r || !x->v || !x->w || !x->kind || !x->radius || !x->mass) {
        rgx_free(x);
        snprintf(err, len, "out of memory for a frame of N = %d", h->N);
        return RG_ERR_NOMEM;
    }
    quiet_t q = quiet_on();
    int bad = read_row(h, D_TIME, k, H5T_NATIVE_DOUBLE, &x->time) < 0 ||
              read_row(h, D_LE, k, H5T_NATIVE_DOUBLE, &x->shear_offset) < 0 ||
              read_vectors(h, D_POS, k, x->r) < 0 ||
              read_vectors(h, D_VEL, k, x->v) < 0 ||
              read_vectors(h, D_SPIN, k, x->w) < 0;
    quiet_off(q);
    if (bad) {
        rgx_free(x);
        snprintf(err, len, "trajectory %s: cannot read frame %zu", h->path, k);
        return RG_ERR_FORMAT;
    }
    x->shear = h->shear, x->kappa = h->kappa, x->e = h->e, x->beta = h->beta;
    x->mu = isinf(h->mu) ? (double)NAN : h->mu; /* as the XYZ file: no mu = inf */
    x->walls = h->walls;
    x->wall_T = x->wall_T_top = x->wall_speed = x->gravity = NAN;
    x->gravity_axis = NAN;
    x->vibrate_A = x->vibrate_F = x->vibrate_kind = x->drive_white = NAN;
    x->wall_bump_d = x->wall_bump_lattice = x->wall_bump_shift = NAN;
    kinds_of(h, x);
    return RG_OK;
}

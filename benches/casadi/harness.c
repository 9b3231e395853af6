/* C harness of the CasADi peer benchmark (benches/casadi/peer.py).
 *
 * Links against the C code that peer.py generates with CasADi
 * (peer_gen.c/.h: w1a, w1b, trim2, trim3) and times the bench workloads
 * W1-W4 of benches/README.md:
 *
 *   W1  linearization at the W2 trim: (a) w1a returns M, K, U, A, B (A and B
 *       from CasADi's symbolic solve), (b) w1b returns M, K, U and A, B come
 *       from the hand-written 9x9 LU with partial pivoting below
 *       (lu_solve_aug, rows as 4-wide GCC vectors, 13 right-hand sides);
 *   W2  level trim: Newton on trim2 (residual and exact Jacobian) with the
 *       scalar LU with partial pivoting below (lu_solve_rows, 3x3), from
 *       (alpha, de, dT) = (0, 0, 0.5);
 *   W3  coordinated turn: Newton on trim3 with the same LU (8x8), from
 *       (0, 0, 0, 0, 0.5, 0, 0, 0);
 *   W4  100 x 100 grid: cold W2 trim, W1 (the faster form) and LAPACK dgeev
 *       of the longitudinal and lateral 4x4 blocks of A, single-threaded.
 *
 * usage: harness V h psidot quick|full [dump.json]
 *        harness V h psidot quick|full AC_FILE [dump.json]   (-DPEER_AC_INPUT)
 * Compiled with -DPEER_AC_INPUT (peer.py --aircraft-input), every generated
 * function has a last input `ac`: the aircraft's numbers, read at run time
 * from AC_FILE (one "name value" a line, in the order of the `ac` vector,
 * written by peer.py) into a volatile array, then once into the array that
 * every call receives. Prints one JSON object on stdout. Exits nonzero if a trim differs from the
 * cross-check values of benches/README.md by more than 1e-9.
 *
 * Timing: clock_gettime(CLOCK_MONOTONIC); each figure is the median over 21
 * batches (full) of n calls, n doubled until one batch lasts >= 5 ms. The
 * inputs are read through volatile variables set from argv at run time and
 * one output of every call is accumulated into a volatile sink.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "peer_gen.h"

/* LAPACK */
extern void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a,
                   const int *lda, double *wr, double *wi, double *vl, const int *ldvl,
                   double *vr, const int *ldvr, double *work, const int *lwork, int *info);

typedef int (*cfun_t)(const casadi_real **arg, casadi_real **res, casadi_int *iw,
                      casadi_real *w, int mem);
typedef int (*cwork_t)(casadi_int *sz_arg, casadi_int *sz_res, casadi_int *sz_iw,
                       casadi_int *sz_w);

/* a generated function with its work arrays */
typedef struct {
    cfun_t f;
    const casadi_real **arg;
    casadi_real **res;
    casadi_int *iw;
    casadi_real *w;
} cfun;

static cfun make(cfun_t f, cwork_t work) {
    casadi_int na, nr, ni, nw;
    work(&na, &nr, &ni, &nw);
    cfun c;
    c.f = f;
    c.arg = calloc((size_t)na + 1, sizeof *c.arg);
    c.res = calloc((size_t)nr + 1, sizeof *c.res);
    c.iw = calloc((size_t)ni + 1, sizeof *c.iw);
    c.w = calloc((size_t)nw + 1, sizeof *c.w);
    if (!c.arg || !c.res || !c.iw || !c.w) {
        fprintf(stderr, "out of memory\n");
        exit(3);
    }
    return c;
}

static cfun W1A, W1B, TRIM2, TRIM3;
static volatile double sink;

#ifdef PEER_AC_INPUT
/* the aircraft's numbers, from the file at run time: the last input of
 * every generated function */
#define NAC_MAX 256
static volatile double vAC[NAC_MAX];
static double AC[NAC_MAX];
static int NAC;
#define SET_AC(fun, i) ((fun).arg[i] = AC)

/* read AC_FILE; check its length against the `ac` input of every function */
static int read_ac(const char *path) {
    FILE *f = fopen(path, "r");
    if (!f) {
        perror(path);
        return -1;
    }
    char name[128];
    double v;
    NAC = 0;
    while (fscanf(f, "%127s %lf", name, &v) == 2) {
        if (NAC == NAC_MAX) {
            fclose(f);
            fprintf(stderr, "%s: more than %d numbers\n", path, NAC_MAX);
            return -1;
        }
        vAC[NAC++] = v;
    }
    int eof = feof(f);
    fclose(f);
    if (!eof) {
        fprintf(stderr, "%s: unreadable line after %d numbers\n", path, NAC);
        return -1;
    }
    const casadi_int *sp[4] = {w1a_sparsity_in(3), w1b_sparsity_in(3), trim2_sparsity_in(2),
                               trim3_sparsity_in(2)};
    for (int k = 0; k < 4; k++)
        if (!sp[k] || sp[k][0] * sp[k][1] != NAC) {
            fprintf(stderr, "%s: %d numbers, but the `ac` input of function %d has %lld\n",
                    path, NAC, k, sp[k] ? (long long)(sp[k][0] * sp[k][1]) : -1LL);
            return -1;
        }
    for (int i = 0; i < NAC; i++) AC[i] = vAC[i];
    return 0;
}
#else
#define SET_AC(fun, i) ((void)0)
#endif

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* ---------------------------------------------------------------- LU ---- */
/* The dense solver of the harness: LU factorization with partial pivoting
 * (Doolittle, right-looking, the operations of LAPACK dgetf2: pivot = first
 * largest |entry| of the column, multipliers scaled by the reciprocal of the
 * pivot), applied to the right-hand sides as it goes (forward substitution
 * of L, in the same order as a separate solve would), then back
 * substitution of U (division by the diagonal, as dtrsm). Rows are stored
 * row-major as GCC vectors of 4 doubles: na vectors of the matrix (its n
 * columns, padded) and nb vectors of right-hand sides, so every row update
 * is a few vector multiply-adds; row interchanges swap indices (perm), not
 * data. Columns left of the pivot are never read again, so the updates run
 * over whole vectors. */
typedef double v4 __attribute__((vector_size(32)));

static inline __attribute__((always_inline)) int lu_solve_aug(int n, int na, int nb, v4 *a,
                                                              int *perm) {
    const int nv = na + nb;
    for (int i = 0; i < n; i++) perm[i] = i;
    for (int k = 0; k < n; k++) {
        const int kv = k >> 2, kl = k & 3;
        int p = k;
        double mx = fabs(a[perm[k] * nv + kv][kl]);
        for (int i = k + 1; i < n; i++) {
            double v = fabs(a[perm[i] * nv + kv][kl]);
            if (v > mx) {
                mx = v;
                p = i;
            }
        }
        if (!(mx > 0.0)) return -1;
        int t = perm[k];
        perm[k] = perm[p];
        perm[p] = t;
        const v4 *pr = a + perm[k] * nv;
        double inv = 1.0 / pr[kv][kl];
        for (int i = k + 1; i < n; i++) {
            v4 *r = a + perm[i] * nv;
            double l = r[kv][kl] * inv;
            for (int v = kv; v < nv; v++) r[v] -= l * pr[v];
        }
    }
    for (int k = n - 1; k >= 0; k--) {
        v4 *rk = a + perm[k] * nv;
        double d = rk[k >> 2][k & 3];
        for (int v = na; v < nv; v++) rk[v] /= d;
        for (int i = 0; i < k; i++) {
            v4 *ri = a + perm[i] * nv;
            double u = ri[k >> 2][k & 3];
            for (int v = na; v < nv; v++) ri[v] -= u * rk[v];
        }
    }
    return 0;
}

/* The same factorization and solve in plain scalar C on a row-major n x w
 * augmented matrix [A | B] with physical row interchanges; for the Newton
 * steps (one right-hand side), where it is the faster of the two here. */
static inline __attribute__((always_inline)) int lu_solve_rows(int n, int w, double *a) {
    for (int k = 0; k < n; k++) {
        int p = k;
        double mx = fabs(a[k * w + k]);
        for (int i = k + 1; i < n; i++) {
            double v = fabs(a[i * w + k]);
            if (v > mx) {
                mx = v;
                p = i;
            }
        }
        if (!(mx > 0.0)) return -1;
        if (p != k)
            for (int j = k; j < w; j++) {
                double t = a[k * w + j];
                a[k * w + j] = a[p * w + j];
                a[p * w + j] = t;
            }
        double inv = 1.0 / a[k * w + k];
        for (int i = k + 1; i < n; i++) {
            double l = a[i * w + k] * inv;
            for (int j = k + 1; j < w; j++) a[i * w + j] -= l * a[k * w + j];
        }
    }
    for (int k = n - 1; k >= 0; k--) {
        double d = a[k * w + k];
        for (int j = n; j < w; j++) a[k * w + j] /= d;
        for (int i = 0; i < k; i++) {
            double u = a[i * w + k];
            for (int j = n; j < w; j++) a[i * w + j] -= u * a[k * w + j];
        }
    }
    return 0;
}

/* ---------------------------------------------------------------- W1 ---- */
typedef struct {
    double M[81], K[81], U[36], A[81], B[36];
} lin_t;

/* form (a): everything from CasADi */
static inline int lin_a(const double *x, const double *u, const double *h, lin_t *o) {
    W1A.arg[0] = x;
    W1A.arg[1] = u;
    W1A.arg[2] = h;
    SET_AC(W1A, 3);
    W1A.res[0] = o->M;
    W1A.res[1] = o->K;
    W1A.res[2] = o->U;
    W1A.res[3] = o->A;
    W1A.res[4] = o->B;
    return W1A.f(W1A.arg, W1A.res, W1A.iw, W1A.w, 0);
}

/* the column-major entry (i, j) of an n-row matrix, 0 beyond column nc */
#define CM(a, n, nc, i, j) ((j) < (nc) ? (a)[(i) + (n) * (j)] : 0.0)

/* form (b): M, K, U from CasADi, A = -M^-1 K, B = M^-1 U by the LU above,
 * on [M | -K U] (9 x (12 + 16)) */
static inline int lin_b(const double *x, const double *u, const double *h, lin_t *o) {
    W1B.arg[0] = x;
    W1B.arg[1] = u;
    W1B.arg[2] = h;
    SET_AC(W1B, 3);
    W1B.res[0] = o->M;
    W1B.res[1] = o->K;
    W1B.res[2] = o->U;
    if (W1B.f(W1B.arg, W1B.res, W1B.iw, W1B.w, 0)) return 1;
    enum { NA = 3, NB = 4, NV = NA + NB };
    v4 a[9 * NV];
    int perm[9];
    const double *M = o->M, *K = o->K, *U = o->U;
    for (int i = 0; i < 9; i++) {
        v4 *r = a + i * NV;
        for (int v = 0; v < NA; v++)
            r[v] = (v4){CM(M, 9, 9, i, 4 * v), CM(M, 9, 9, i, 4 * v + 1),
                        CM(M, 9, 9, i, 4 * v + 2), CM(M, 9, 9, i, 4 * v + 3)};
        r[NA + 0] = -(v4){K[i], K[i + 9], K[i + 18], K[i + 27]};
        r[NA + 1] = -(v4){K[i + 36], K[i + 45], K[i + 54], K[i + 63]};
        r[NA + 2] = (v4){-K[i + 72], U[i], U[i + 9], U[i + 18]};
        r[NA + 3] = (v4){U[i + 27], 0.0, 0.0, 0.0};
    }
    if (lu_solve_aug(9, NA, NB, a, perm)) return 1;
    for (int k = 0; k < 9; k++) {
        const v4 *r = a + perm[k] * NV + NA;
        for (int j = 0; j < 9; j++) o->A[k + 9 * j] = r[j >> 2][j & 3];
        for (int j = 9; j < 13; j++) o->B[k + 9 * (j - 9)] = r[j >> 2][j & 3];
    }
    return 0;
}

/* ------------------------------------------------------------ Newton ---- */
#define MAX_IT 50
typedef struct {
    int ok, iterations, evaluations;
    double max_residual;
} newton_t;

/* Newton on f(z, p) -> (r, dr/dz), n <= 8: evaluate r at the point, stop if
 * max|r| < 1e-12, else step; stop after a step of max-norm < 1e-14. */
static inline __attribute__((always_inline)) newton_t newton(cfun *F, int n, double *z, const double *p) {
    double r[8], J[64], dz[8], a[8 * 9];
    newton_t o = {0, 0, 0, INFINITY};
    F->arg[0] = z;
    F->arg[1] = p;
    SET_AC(*F, 2);
    F->res[0] = r;
    F->res[1] = J;
    for (int it = 0;; it++) {
        if (F->f(F->arg, F->res, F->iw, F->w, 0)) return o;
        o.evaluations++;
        double mr = 0.0;
        for (int i = 0; i < n; i++) mr = fmax(mr, fabs(r[i]));
        o.max_residual = mr;
        if (!isfinite(mr)) return o;
        if (mr < 1e-12) {
            o.ok = 1;
            return o;
        }
        if (it == MAX_IT) return o;
        /* [J | -r], n x (n + 1) row-major */
        for (int i = 0; i < n; i++) {
            for (int j = 0; j < n; j++) a[i * (n + 1) + j] = J[i + n * j];
            a[i * (n + 1) + n] = -r[i];
        }
        if (lu_solve_rows(n, n + 1, a)) return o;
        for (int i = 0; i < n; i++) dz[i] = a[i * (n + 1) + n];
        double ms = 0.0;
        for (int i = 0; i < n; i++) {
            z[i] += dz[i];
            ms = fmax(ms, fabs(dz[i]));
        }
        o.iterations++;
        if (!isfinite(ms)) return o;
        if (ms < 1e-14) {
            o.ok = 1;
            return o;
        }
    }
}

/* ------------------------------------------------------ bench inputs ---- */
static volatile double vV, vH, vPsid;          /* from argv */
static const double Z2_START[3] = {0.0, 0.0, 0.5};
static const double Z3_START[8] = {0, 0, 0, 0, 0.5, 0, 0, 0};
static volatile double vx[9], vu[4];           /* the W1 point, set at run time */

/* the state and inputs of a W2 trim z = (alpha, de, dT) */
static void level_state(double V, const double *z, double *x, double *u) {
    memset(x, 0, 9 * sizeof *x);
    x[0] = V * cos(z[0]);
    x[2] = V * sin(z[0]);
    x[7] = z[0];
    u[0] = z[2];
    u[1] = z[1];
    u[2] = 0.0;
    u[3] = 0.0;
}

/* ------------------------------------------------------------ timing ---- */
typedef void (*batch_t)(long n);
static int QUICK;

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct {
    double median, min;
    long calls;
    int batches;
} timing_t;

/* seconds per call: median and lowest over the batches */
static timing_t time_it(batch_t f) {
    double target = QUICK ? 1e-3 : 5e-3;
    int nb = QUICK ? 3 : 21;
    long n = 1;
    for (;;) {
        double t0 = now();
        f(n);
        if (now() - t0 >= target) break;
        n *= 2;
    }
    double ts[64];
    for (int b = 0; b < nb; b++) {
        double t0 = now();
        f(n);
        ts[b] = (now() - t0) / (double)n;
    }
    qsort(ts, (size_t)nb, sizeof ts[0], cmp);
    timing_t t = {ts[nb / 2], ts[0], n, nb};
    return t;
}

static void batch_w1a(long n) {
    lin_t o;
    double x[9], u[4], h;
    for (long k = 0; k < n; k++) {
        for (int i = 0; i < 9; i++) x[i] = vx[i];
        for (int i = 0; i < 4; i++) u[i] = vu[i];
        h = vH;
        lin_a(x, u, &h, &o);
        sink += o.A[k % 81] + o.B[k % 36];
    }
}

static void batch_w1b(long n) {
    lin_t o;
    double x[9], u[4], h;
    for (long k = 0; k < n; k++) {
        for (int i = 0; i < 9; i++) x[i] = vx[i];
        for (int i = 0; i < 4; i++) u[i] = vu[i];
        h = vH;
        lin_b(x, u, &h, &o);
        sink += o.A[k % 81] + o.B[k % 36];
    }
}

static void batch_w2(long n) {
    for (long k = 0; k < n; k++) {
        double z[3], p[2] = {vV, vH};
        memcpy(z, Z2_START, sizeof z);
        newton_t r = newton(&TRIM2, 3, z, p);
        sink += z[0] + z[1] + z[2] + r.iterations;
    }
}

static void batch_w3(long n) {
    for (long k = 0; k < n; k++) {
        double z[8], p[3] = {vV, vH, vPsid};
        memcpy(z, Z3_START, sizeof z);
        newton_t r = newton(&TRIM3, 8, z, p);
        sink += z[0] + z[3] + z[7] + r.iterations;
    }
}

/* ---------------------------------------------------------------- W4 ---- */
#define GRID_V 100
#define GRID_H 100
static int W4_FORM_B;
static const int LON[4] = {0, 2, 4, 7}, LAT[4] = {1, 3, 5, 6};
static double eig_work[256];
static int eig_lwork;

static int eig4(const double *A, const int *idx, double *wr, double *wi) {
    double a[16];
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 4; i++) a[i + 4 * j] = A[idx[i] + 9 * idx[j]];
    int n = 4, lda = 4, ld1 = 1, info;
    dgeev_("N", "N", &n, a, &lda, wr, wi, NULL, &ld1, NULL, &ld1, eig_work, &eig_lwork, &info);
    return info;
}

typedef struct {
    int trimmed, converged, failed_lin, iterations;
    double eig_sum;
} sweep_t;

/* one sweep; warm = start each trim from the previous point of the grid;
 * eig = 0 leaves out the eigenvalues (for the breakdown only) */
static sweep_t sweep(int warm, int eig) {
    sweep_t s = {0, 0, 0, 0, 0.0};
    double zprev[3], zrow[3];
    memcpy(zprev, Z2_START, sizeof zprev);
    memcpy(zrow, Z2_START, sizeof zrow);
    for (int iv = 0; iv < GRID_V; iv++) {
        double V = iv == GRID_V - 1 ? 90.0 : 35.0 + iv * (55.0 / (GRID_V - 1));
        for (int ih = 0; ih < GRID_H; ih++) {
            double h = ih == GRID_H - 1 ? 4000.0 : ih * (4000.0 / (GRID_H - 1));
            double z[3], p[2] = {V, h};
            if (!warm)
                memcpy(z, Z2_START, sizeof z);
            else
                memcpy(z, ih == 0 ? zrow : zprev, sizeof z);
            newton_t r = newton(&TRIM2, 3, z, p);
            s.iterations += r.iterations;
            if (!r.ok) continue;
            s.converged++;
            if (warm) {
                memcpy(zprev, z, sizeof z);
                if (ih == 0) memcpy(zrow, z, sizeof z);
            }
            if (z[2] >= 0.0 && z[2] <= 1.0 && fabs(z[1]) <= 0.35) s.trimmed++;
            double x[9], u[4];
            level_state(V, z, x, u);
            lin_t o;
            if (W4_FORM_B ? lin_b(x, u, &h, &o) : lin_a(x, u, &h, &o)) {
                s.failed_lin++;
                continue;
            }
            if (!eig) {
                s.eig_sum += o.A[0];
                continue;
            }
            double wr[4], wi[4];
            if (eig4(o.A, LON, wr, wi)) s.failed_lin++;
            s.eig_sum += wr[0] + wi[0];
            if (eig4(o.A, LAT, wr, wi)) s.failed_lin++;
            s.eig_sum += wr[0] + wi[0];
        }
    }
    return s;
}

/* ------------------------------------------------------------ output ---- */
static void print_mat(FILE *f, const char *name, const double *a, int nr, int nc, int last) {
    fprintf(f, "  \"%s\": [", name);
    for (int i = 0; i < nr; i++) {
        fprintf(f, "%s[", i ? ",\n    " : "\n    ");
        for (int j = 0; j < nc; j++) fprintf(f, "%s%.17g", j ? ", " : "", a[i + nr * j]);
        fprintf(f, "]");
    }
    fprintf(f, "]%s\n", last ? "" : ",");
}

static double max_rel_diff(const double *a, const double *b, int n) {
    double scale = 0.0, d = 0.0;
    for (int i = 0; i < n; i++) scale = fmax(scale, fabs(a[i]));
    for (int i = 0; i < n; i++) d = fmax(d, fabs(a[i] - b[i]));
    return scale > 0 ? d / scale : d;
}

/* cross-check values (benches/README.md, three tools agreeing to 1e-13) */
static const double W2_REF[3] = {1.532827555808268e-02, 2.736584991925854e-02,
                                 4.710302326921375e-01}; /* alpha, de, dT */
static const double W3_REF[8] = {2.847769262239486e-02,  -1.593151248323710e-02,
                                 5.490729089727449e-01,  1.597825023620218e-02,
                                 5.028215924832752e-01,  1.302702272742631e-02,
                                 9.601454007558637e-03,  -3.521935901965053e-02};
static const char *W3_NAMES[8] = {"alpha", "beta", "phi", "theta", "dT", "de", "da", "dr"};

int main(int argc, char **argv) {
#ifdef PEER_AC_INPUT
    if (argc < 6) {
        fprintf(stderr, "usage: %s V h psidot quick|full AC_FILE [dump.json]\n", argv[0]);
        return 2;
    }
    if (read_ac(argv[5])) return 2;
    const char *dump = argc > 6 ? argv[6] : NULL;
#else
    if (argc < 5) {
        fprintf(stderr, "usage: %s V h psidot quick|full [dump.json]\n", argv[0]);
        return 2;
    }
    const char *dump = argc > 5 ? argv[5] : NULL;
#endif
    vV = atof(argv[1]);
    vH = atof(argv[2]);
    vPsid = atof(argv[3]);
    QUICK = strcmp(argv[4], "quick") == 0;

    W1A = make(w1a, w1a_work);
    W1B = make(w1b, w1b_work);
    TRIM2 = make(trim2, trim2_work);
    TRIM3 = make(trim3, trim3_work);
    {
        /* dgeev workspace query, once */
        double a[16] = {0}, wr[4], wi[4], q;
        int n = 4, lda = 4, ld1 = 1, lw = -1, info;
        dgeev_("N", "N", &n, a, &lda, wr, wi, NULL, &ld1, NULL, &ld1, &q, &lw, &info);
        eig_lwork = (int)q;
        if (eig_lwork < 1 || eig_lwork > 256) eig_lwork = 256;
    }

    int bad = 0;
    /* ---- correctness: W2, W3 trims against the cross-check values */
    double z2[3], p2[2] = {vV, vH};
    memcpy(z2, Z2_START, sizeof z2);
    newton_t n2 = newton(&TRIM2, 3, z2, p2);
    double d2 = 0.0;
    for (int i = 0; i < 3; i++) d2 = fmax(d2, fabs(z2[i] - W2_REF[i]));
    if (!n2.ok || !(d2 <= 1e-9)) {
        fprintf(stderr, "WARNING: W2 trim (ok=%d) differs from the cross-check by %.3e\n", n2.ok, d2);
        bad = 1;
    }
    double z3[8], p3[3] = {vV, vH, vPsid};
    memcpy(z3, Z3_START, sizeof z3);
    newton_t n3 = newton(&TRIM3, 8, z3, p3);
    double d3 = 0.0;
    for (int i = 0; i < 8; i++) d3 = fmax(d3, fabs(z3[i] - W3_REF[i]));
    if (!n3.ok || !(d3 <= 1e-9)) {
        fprintf(stderr, "WARNING: W3 trim (ok=%d) differs from the cross-check by %.3e\n", n3.ok, d3);
        bad = 1;
    }

    /* ---- the W1 point: the W2 trim */
    double x0[9], u0[4], h0 = vH;
    level_state(vV, z2, x0, u0);
    for (int i = 0; i < 9; i++) vx[i] = x0[i];
    for (int i = 0; i < 4; i++) vu[i] = u0[i];
    lin_t la, lb;
    if (lin_a(x0, u0, &h0, &la) || lin_b(x0, u0, &h0, &lb)) {
        fprintf(stderr, "WARNING: W1 linearization failed\n");
        bad = 1;
    }
    double dA = max_rel_diff(la.A, lb.A, 81), dB = max_rel_diff(la.B, lb.B, 36);
    if (!(dA < 1e-12 && dB < 1e-12)) {
        fprintf(stderr, "WARNING: W1 forms (a) and (b) disagree: A %.3e, B %.3e\n", dA, dB);
        bad = 1;
    }
    if (dump) {
        FILE *f = fopen(dump, "w");
        if (!f) {
            perror(dump);
            return 2;
        }
        fprintf(f, "{\n  \"source\": \"CasADi SX symbolic Jacobians (benches/casadi), form (a)\",\n");
        fprintf(f, "  \"x\": [");
        for (int i = 0; i < 9; i++) fprintf(f, "%s%.17g", i ? ", " : "", x0[i]);
        fprintf(f, "],\n  \"u\": [");
        for (int i = 0; i < 4; i++) fprintf(f, "%s%.17g", i ? ", " : "", u0[i]);
        fprintf(f, "],\n  \"h\": %.17g,\n", h0);
        print_mat(f, "A", la.A, 9, 9, 0);
        print_mat(f, "B", la.B, 9, 4, 0);
        print_mat(f, "M", la.M, 9, 9, 0);
        print_mat(f, "K", la.K, 9, 9, 0);
        print_mat(f, "U", la.U, 9, 4, 1);
        fprintf(f, "}\n");
        fclose(f);
    }

    /* ---- timing */
    timing_t t1a = time_it(batch_w1a);
    timing_t t1b = time_it(batch_w1b);
    W4_FORM_B = t1b.median < t1a.median;
    timing_t t2 = time_it(batch_w2);
    timing_t t3 = time_it(batch_w3);

    int nsw = QUICK ? 1 : 15;
    double tw[64], tww[64];
    sweep_t s = {0}, sw = {0};
    for (int k = 0; k < nsw; k++) {
        double t0 = now();
        s = sweep(0, 1);
        tw[k] = now() - t0;
        sink += s.eig_sum;
    }
    for (int k = 0; k < nsw; k++) {
        double t0 = now();
        sw = sweep(1, 1);
        tww[k] = now() - t0;
        sink += sw.eig_sum;
    }
    double twn[64];
    for (int k = 0; k < nsw; k++) {
        double t0 = now();
        sweep_t sn = sweep(0, 0);
        twn[k] = now() - t0;
        sink += sn.eig_sum;
    }
    qsort(twn, (size_t)nsw, sizeof twn[0], cmp);
    double tw_min = tw[0], tww_min = tww[0];
    for (int k = 0; k < nsw; k++) {
        tw_min = fmin(tw_min, tw[k]);
        tww_min = fmin(tww_min, tww[k]);
    }
    qsort(tw, (size_t)nsw, sizeof tw[0], cmp);
    qsort(tww, (size_t)nsw, sizeof tww[0], cmp);
    double w4 = tw[nsw / 2], w4w = tww[nsw / 2];
    if (s.converged != GRID_V * GRID_H || s.failed_lin) {
        fprintf(stderr, "WARNING: W4: %d of %d trims converged, %d failed linearizations\n",
                s.converged, GRID_V * GRID_H, s.failed_lin);
    }

    /* ---- JSON */
    printf("{");
    printf("\"W1_ns\": %.1f, \"W1_form\": \"%s\", ", 1e9 * fmin(t1a.median, t1b.median),
           W4_FORM_B ? "b" : "a");
    printf("\"W1a_ns\": %.1f, \"W1b_ns\": %.1f, \"W1a_min_ns\": %.1f, \"W1b_min_ns\": %.1f, ",
           1e9 * t1a.median, 1e9 * t1b.median, 1e9 * t1a.min, 1e9 * t1b.min);
    printf("\"W2_ns\": %.1f, \"W2_min_ns\": %.1f, \"W3_ns\": %.1f, \"W3_min_ns\": %.1f, ",
           1e9 * t2.median, 1e9 * t2.min, 1e9 * t3.median, 1e9 * t3.min);
    printf("\"W4_s\": %.6f, \"W4_min_s\": %.6f, \"W4_points_per_s\": %.1f, \"W4_trimmed\": %d, ",
           w4, tw_min, GRID_V * GRID_H / w4, s.trimmed);
    printf("\"W4_converged\": %d, \"W4_newton_iterations\": %d, ", s.converged, s.iterations);
    printf("\"W4_warm_s\": %.6f, \"W4_warm_points_per_s\": %.1f, \"W4_warm_trimmed\": %d, "
           "\"W4_warm_newton_iterations\": %d, ",
           w4w, GRID_V * GRID_H / w4w, sw.trimmed, sw.iterations);
    printf("\"W4_without_eigenvalues_s\": %.6f, ", twn[nsw / 2]);
    printf("\"W4_eigen\": \"LAPACK dgeev\", \"W4_sweeps\": %d, ", nsw);
    printf("\"W2_values\": {\"alpha\": %.17g, \"theta\": %.17g, \"de\": %.17g, \"dT\": %.17g}, ",
           z2[0], z2[0], z2[1], z2[2]);
    printf("\"W3_values\": {");
    for (int i = 0; i < 8; i++) printf("%s\"%s\": %.17g", i ? ", " : "", W3_NAMES[i], z3[i]);
    printf("}, ");
    printf("\"W2_iterations\": %d, \"W3_iterations\": %d, ", n2.iterations, n3.iterations);
    printf("\"W2_max_residual\": %.3e, \"W3_max_residual\": %.3e, ", n2.max_residual,
           n3.max_residual);
    printf("\"W2_maxdiff_vs_reference\": %.3e, \"W3_maxdiff_vs_reference\": %.3e, ", d2, d3);
    printf("\"W1_a_vs_b_rel\": {\"A\": %.3e, \"B\": %.3e}, ", dA, dB);
    printf("\"batches\": %d, \"calls_per_batch\": {\"W1a\": %ld, \"W1b\": %ld, \"W2\": %ld, "
           "\"W3\": %ld}",
           t1a.batches, t1a.calls, t1b.calls, t2.calls, t3.calls);
    printf("}\n");
    return bad;
}

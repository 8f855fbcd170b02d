/* A minimal C shim over the MUMPS C interface (dmumps_c), so that shipfe can call the
 * sequential MUMPS through ctypes without depending on the layout of DMUMPS_STRUC_C.
 * Built on first use by shipfe.solvers.mumps against the system's libdmumps_seq.
 *
 * Symmetric matrices only: sym = 1 (positive definite, LDL^T without pivoting) or
 * sym = 2 (general symmetric, LDL^T with 1x1/2x2 pivots); the entries are the upper (or
 * lower) triangle in coordinate form with one-based indices (MUMPS user guide, sec. 5.2).
 */
#include <stdlib.h>
#include "dmumps_c.h"

#define USE_COMM_WORLD -987654
#define ICNTL(I) icntl[(I) - 1]
#define INFOG(I) infog[(I) - 1]

typedef struct { DMUMPS_STRUC_C id; } shipfe_mumps;

/* info[0] = INFOG(1) (0 ok, < 0 error), info[1] = INFOG(2), info[2] = INFOG(12) (negative
 * pivots), info[3] = INFOG(28) (null pivots), info[4] = INFOG(29) (entries in the factors,
 * or minus millions of entries) */
static void report(shipfe_mumps *s, int *info)
{
    info[0] = s->id.INFOG(1); info[1] = s->id.INFOG(2); info[2] = s->id.INFOG(12);
    info[3] = s->id.INFOG(28); info[4] = s->id.INFOG(29);
}

void *shipfe_mumps_factor(int n, long long nnz, int *irn, int *jcn, double *a, int sym,
                          int ordering, int *info)
{
    shipfe_mumps *s = calloc(1, sizeof(shipfe_mumps));
    if (!s) { info[0] = -13; return NULL; }
    s->id.comm_fortran = USE_COMM_WORLD;
    s->id.par = 1;
    s->id.sym = sym;
    s->id.job = -1;                 /* initialise */
    dmumps_c(&s->id);
    if (s->id.INFOG(1) < 0) { report(s, info); free(s); return NULL; }
    s->id.ICNTL(1) = -1; s->id.ICNTL(2) = -1; s->id.ICNTL(3) = -1; s->id.ICNTL(4) = 0;  /* silent */
    s->id.ICNTL(7) = ordering;      /* 7 automatic, 3 SCOTCH, 0 AMD, 5 METIS where linked */
    s->id.ICNTL(14) = 50;           /* 50 % workspace relaxation over the analysis estimate */
    s->id.n = n;
    s->id.nnz = nnz;
    s->id.irn = irn;
    s->id.jcn = jcn;
    s->id.a = a;
    s->id.job = 4;                  /* analysis and factorization */
    dmumps_c(&s->id);
    report(s, info);
    return s;
}

/* Solve in place for nrhs column-major right-hand sides of length n; returns INFOG(1). */
int shipfe_mumps_solve(void *handle, int nrhs, double *rhs)
{
    shipfe_mumps *s = handle;
    s->id.nrhs = nrhs;
    s->id.lrhs = s->id.n;
    s->id.rhs = rhs;
    s->id.ICNTL(20) = 0;            /* dense right-hand sides */
    s->id.ICNTL(21) = 0;            /* centralised solution, written over rhs */
    s->id.job = 3;
    dmumps_c(&s->id);
    return s->id.INFOG(1);
}

void shipfe_mumps_free(void *handle)
{
    shipfe_mumps *s = handle;
    if (!s) return;
    s->id.job = -2;                 /* release the factors and the instance */
    dmumps_c(&s->id);
    free(s);
}

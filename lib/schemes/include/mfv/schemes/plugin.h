/* MFVerify scheme plugins: the versioned C ABI (docs/plugins.md).
 *
 * A plugin is a shared library that exports one function,
 *
 *     const mfv_plugin_v1* mfv_plugin_entry(void);
 *
 * returning a table of schemes that lives as long as the library is loaded. `mfverify run
 * --plugin lib.so` loads it (dlopen), checks abi_version == MFV_PLUGIN_ABI_VERSION and the
 * table, and adds its schemes to the suite. Plain C so that C, C++, Fortran (bind(C)) and
 * anything else with a C FFI can implement it; no C++ type crosses the boundary.
 *
 * What a scheme receives per particle i (mfv_stencil_v1): its neighbours N(i) (i included),
 * their positions relative to x_i, volumes, sides, field values f_j, the smoothing length h and
 * the kernel's derivatives D^t W(x_j - x_i) with respect to x_j, physical units, for every
 * multi-index t with |t| <= kernel_order in canonical order. It returns every derivative
 * D^a f(x_i) with |a| <= derivative_order, in canonical order, and a status.
 *
 * Canonical order of multi-indices (also the output order): by degree, then by descending
 * exponent of x, then of y:
 *   1D: 1, x, xx, xxx          2D: 1, x, y, xx, xy, yy, xxx, xxy, xyy, yyy
 *   3D: 1, x, y, z, xx, xy, xz, yy, yz, zz, xxx, xxy, xxz, xyy, xyz, xzz, yyy, yyz, yzz, zzz
 * Output names: "value", "d_x", "d_xy", ... (the axis letters of the multi-index).
 *
 * Version 2 (mfv_plugin_v2, abi_version MFV_PLUGIN_ABI_VERSION_2) extends a version 1 scheme with
 * operator outputs after its derivatives (the Laplacian "lap" = sum_c D^{2 e_c} f, with its own
 * claim; derivative_order may then be -1: no derivatives) and the conservation claims of its
 * gradient. The stencil is the same. mfverify loads plugins of either version.
 *
 * Version 3 (abi_version MFV_PLUGIN_ABI_VERSION_3, the mfv_plugin_v2 table) adds what a scheme
 * needs with per-particle smoothing lengths (docs/mathematics.md, "Variable smoothing length"):
 * the stencil every scheme receives is an mfv_stencil_v3, whose first member is the version 1
 * stencil (so versions 1 and 2 read it unchanged), and a version 3 scheme may read the rest: the
 * h of every entry and the pair-kernel mode. With per-particle h, v1.h is h_i and v1.kernel holds
 * the derivatives of the pair kernel of the mode (what every version's scheme then sums with).
 */
#ifndef MFV_SCHEMES_PLUGIN_H
#define MFV_SCHEMES_PLUGIN_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MFV_PLUGIN_ABI_VERSION 1   /* the abi_version of an mfv_plugin_v1 table */
#define MFV_PLUGIN_ABI_VERSION_2 2 /* the abi_version of an mfv_plugin_v2 table */
#define MFV_PLUGIN_ABI_VERSION_3 3 /* an mfv_plugin_v2 table whose schemes read mfv_stencil_v3 */

/* Status returned by evaluate(). */
enum mfv_status_v1 {
  MFV_STATUS_OK = 0,
  MFV_STATUS_SINGULAR = 1,        /* a system could not be solved (the particle gets no value) */
  MFV_STATUS_ILL_CONDITIONED = 2, /* solved, but not trustworthy (no value) */
  MFV_STATUS_ERROR = 3            /* anything else: message says what; the run reports an error */
};

/* One particle's neighbourhood. Arrays of length n unless noted; entry `self` is i itself. */
typedef struct mfv_stencil_v1 {
  int dim;                           /* 1, 2 or 3 */
  long n;                            /* |N(i)|, i included */
  long self;                         /* index of i in the arrays */
  long particle;                     /* i: the particle's row in the case (0-based) */
  long double h;                     /* smoothing length */
  int side_i;                        /* the particle's side label */
  const long double* r;              /* [n * dim]: x_j - x_i, row-major */
  const long double* volume;         /* V_j */
  const int* side;                   /* s_j */
  const long double* f;              /* f_j */
  int kernel_order;                  /* derivatives of W available: |t| <= kernel_order */
  int n_kernel_terms;                /* number of multi-indices with |t| <= kernel_order */
  const long double* kernel;         /* [n * n_kernel_terms]: D^t W(x_j - x_i) w.r.t. x_j */
  const long double* prior_gradient; /* [dim]: g_i when the scheme asked for it, else NULL */
} mfv_stencil_v1;

/* The pair kernel with per-particle smoothing lengths: W(x_j - x_i, H), H = h_i (gather), h_j
 * (scatter), (h_i + h_j) / 2 (mean), or the mean of W at h_i and at h_j (average). */
enum mfv_h_mode_v3 { MFV_H_GATHER = 0, MFV_H_SCATTER = 1, MFV_H_MEAN = 2, MFV_H_AVERAGE = 3 };

/* What every scheme's evaluate() receives (as a pointer to its first member). */
typedef struct mfv_stencil_v3 {
  mfv_stencil_v1 v1;    /* as in version 1 (v1.h = h_i; v1.kernel: the pair kernel's derivatives) */
  const long double* h; /* [n]: h_j of every entry with per-particle smoothing lengths; NULL with one h */
  int h_mode;           /* an mfv_h_mode_v3; MFV_H_GATHER with one h */
} mfv_stencil_v3;

/* A scheme. Claims are per derivative order: claimed_degree[m] is the polynomial degree that
 * every D^a with |a| = m reproduces exactly (-1: not even constants). */
typedef struct mfv_scheme_v1 {
  const char* name;            /* unique among the loaded schemes; not a built-in name */
  unsigned dimensions;         /* bit mask: 1 = 1D, 2 = 2D, 4 = 3D */
  int derivative_order;        /* outputs: every D^a with |a| <= derivative_order (0..3) */
  int claimed_degree[4];       /* per |a| = 0..derivative_order */
  int piecewise;               /* 1: the claims hold for a different polynomial on each side */
  int kernel_order;            /* highest kernel derivative used (0..3) */
  int needs_prior_gradient;    /* 1: prior_gradient is read from the field's _x, _y, _z columns */
  double epsilon;              /* unit round-off of the scheme's arithmetic (DBL_EPSILON, LDBL_EPSILON) */
  const char* same_as;         /* a built-in scheme it claims to equal (its values are then compared
                                  with the built-in's, to round-off), or NULL */
  void* user;                  /* passed back to evaluate */
  /* Writes the n_outputs values into out; *cond receives the largest condition number of the
   * systems solved (1 if none). Returns an mfv_status_v1; on MFV_STATUS_ERROR writes a message
   * (NUL-terminated, at most message_size bytes). Called from several threads at once: it must
   * not modify shared state. */
  int (*evaluate)(void* user, const mfv_stencil_v1* stencil, long double* out, long double* cond, char* message,
                  size_t message_size);
} mfv_scheme_v1;

typedef struct mfv_plugin_v1 {
  int abi_version;             /* MFV_PLUGIN_ABI_VERSION */
  const char* name;            /* the plugin's name, for messages */
  int n_schemes;
  const mfv_scheme_v1* schemes;
} mfv_plugin_v1;

/* Version 2: a version 1 scheme and what it adds. */
typedef struct mfv_scheme_v2 {
  mfv_scheme_v1 v1;               /* as in version 1; v1.derivative_order -1..3 (-1: operators only) */
  int n_operators;                /* operator outputs written after the derivatives: 0 or 1 */
  const char* const* operators;   /* their names: "lap" */
  const int* operator_claims;     /* per operator: the polynomial degree it reproduces (-1..3) */
  int conservative;               /* 1: its gradient claims sum_i V_i G_i = 0 for every field */
  const char* adjoint_divergence; /* a built-in whose divergence its gradient is minus the adjoint of
                                     (summation by parts, e.g. "sph"), or NULL */
} mfv_scheme_v2;

typedef struct mfv_plugin_v2 {
  int abi_version;                /* MFV_PLUGIN_ABI_VERSION_2 */
  const char* name;
  int n_schemes;
  const mfv_scheme_v2* schemes;
} mfv_plugin_v2;

/* The entry point every plugin exports (a version 2 plugin returns its mfv_plugin_v2 table
 * through this type: the first member, abi_version, tells which it is). */
typedef const mfv_plugin_v1* (*mfv_plugin_entry_fn)(void);
#define MFV_PLUGIN_ENTRY_SYMBOL "mfv_plugin_entry"

#ifdef __cplusplus
}
#endif

#endif /* MFV_SCHEMES_PLUGIN_H */

/* swimcont model ABI: the C boundary between swimcont and a model plugin.
 *
 * A plugin is a shared library exporting two C functions:
 *   uint32_t swimcont_model_abi_version(void);          read first, before anything else
 *   const swimcont_model_table* swimcont_model_get_table(void);
 * The table is a struct of function pointers (as SUNDIALS' N_Vector ops): a C layout
 * survives compiler and standard-library changes that a C++ class boundary would not.
 * Most users never write this by hand: swimcont/model_sdk.hpp fills it from one C++
 * class with a scalar-templated right-hand side.
 *
 * The model is a forced ODE  z' = f(t, z, p),  periodic in t with period 2 pi / p[omega],
 * where omega is the parameter named by swimcont_model_info::frequency_parameter.
 * All matrices are dense and column-major. Every evaluation returns SWIMCONT_OK, or
 * SWIMCONT_FAILED when it cannot evaluate there (last_error then says why).
 */
#ifndef SWIMCONT_MODEL_ABI_H
#define SWIMCONT_MODEL_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SWIMCONT_MODEL_ABI_VERSION 1u

enum { SWIMCONT_OK = 0, SWIMCONT_FAILED = 1 };

/* A structural option, fixed when an instance is created (for example the number of links). */
typedef struct swimcont_option_info {
  const char* name;
  const char* doc;
  int64_t default_value;
  int64_t min_value;
  int64_t max_value;
} swimcont_option_info;

/* A continuous parameter: admissible values lie in [lower, upper] (open where flagged). */
typedef struct swimcont_parameter_info {
  const char* name;
  const char* doc;
  double default_value;
  double lower;
  double upper;
  int lower_open;
  int upper_open;
} swimcont_parameter_info;

/* An observable: an integrand g(t, z, p) evaluated along a solution. */
typedef struct swimcont_observable_info {
  const char* name;
  const char* doc;
} swimcont_observable_info;

typedef struct swimcont_model_info {
  size_t state_dimension;
  const char* const* state_names;          /* state_dimension entries */
  size_t parameter_count;
  const swimcont_parameter_info* parameters;
  size_t observable_count;
  const swimcont_observable_info* observables;
  int64_t frequency_parameter;             /* index of omega in parameters; the period is 2 pi / omega */
  /* Index of the first of three observables (v_x, v_y, angular rate) giving the planar
   * rigid-body velocity of the body frame in body coordinates, or -1. When present,
   * swimcont integrates the pose (x, y, theta) and computes the locomotion observables. */
  int64_t body_velocity_observable;
  /* Optional Z2 symmetry f(S z, t + T/2) = S f(z, t) with S = diag(symmetry_sign);
   * NULL when the model has none. For swimmers S = -I. */
  const double* symmetry_sign;
} swimcont_model_info;

typedef struct swimcont_model_instance swimcont_model_instance;

typedef struct swimcont_model_table {
  uint32_t abi_version; /* SWIMCONT_MODEL_ABI_VERSION the plugin was built with */
  uint32_t table_size;  /* sizeof(swimcont_model_table) in the plugin, for later extension */
  const char* name;
  const char* description;
  size_t option_count;
  const swimcont_option_info* options;

  /* Creates an instance from option_count option values; NULL on failure, with a message in error. */
  swimcont_model_instance* (*create)(const int64_t* option_values, char* error, size_t error_size);
  void (*destroy)(swimcont_model_instance* instance);
  const swimcont_model_info* (*info)(const swimcont_model_instance* instance);

  /* Required evaluations. */
  int (*rhs)(const swimcont_model_instance*, double t, const double* z, const double* p, double* f);
  int (*jacobian_state)(const swimcont_model_instance*, double t, const double* z, const double* p,
                        double* dfdz /* n x n */);
  int (*jacobian_parameters)(const swimcont_model_instance*, double t, const double* z, const double* p,
                             double* dfdp /* n x parameter_count, at fixed t */);
  int (*jacobian_time)(const swimcont_model_instance*, double t, const double* z, const double* p,
                       double* dfdt /* n */);
  int (*observables)(const swimcont_model_instance*, double t, const double* z, const double* p,
                     double* g /* observable_count */);
  /* Optional (may be NULL): dg/dz, observable_count x n. */
  int (*observables_jacobian_state)(const swimcont_model_instance*, double t, const double* z,
                                    const double* p, double* dgdz);
  /* Message for the last failed evaluation on this thread. */
  const char* (*last_error)(const swimcont_model_instance*);
  /* Optional (may be NULL): every output at once, sharing the work (as Ceres' Evaluate): any
   * output pointer may be NULL, meaning "not needed". Collocation calls this at every point. */
  int (*evaluate)(const swimcont_model_instance*, double t, const double* z, const double* p, double* f,
                  double* dfdz, double* dfdp, double* dfdt);

  /* Entries added later within version 1: present when table_size covers them (a plugin built
   * before they existed has a shorter table), and each may be NULL. */

  /* Optional: as evaluate, but with df/dp reduced to its single column df/dp[parameter]
   * (state_dimension entries, at fixed t). Continuation in one parameter needs only that
   * column at every collocation point, not the n x parameter_count matrix. */
  int (*evaluate_parameter)(const swimcont_model_instance*, double t, const double* z, const double* p,
                            int64_t parameter, double* f, double* dfdz, double* dfdp_column, double* dfdt);
} swimcont_model_table;

/* The smallest table a version-1 plugin may have (one built before the later entries). */
#define SWIMCONT_MODEL_TABLE_MIN_SIZE offsetof(swimcont_model_table, evaluate_parameter)

typedef uint32_t (*swimcont_model_abi_version_fn)(void);
typedef const swimcont_model_table* (*swimcont_model_table_fn)(void);

#define SWIMCONT_ABI_VERSION_SYMBOL "swimcont_model_abi_version"
#define SWIMCONT_TABLE_SYMBOL "swimcont_model_get_table"

#ifdef __cplusplus
}
#endif

#endif /* SWIMCONT_MODEL_ABI_H */

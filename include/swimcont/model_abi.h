/* swimcont model ABI, version 2: the C boundary between swimcont and a model plugin.
 *
 * A plugin is a shared library exporting two C functions:
 *   uint32_t swimcont_model_abi_version(void);          read first, before anything else
 *   const swimcont_model_table* swimcont_model_get_table(void);
 * The table is a struct of function pointers (as SUNDIALS' N_Vector ops): a C layout
 * survives compiler and standard-library changes that a C++ class boundary would not.
 * Most users never write this by hand: swimcont/model_sdk.hpp fills it from one C++
 * class with a scalar-templated right-hand side (docs/plugin-guide.md).
 *
 * A model is an ODE  z' = f(t, z, p)  of one of two kinds (swimcont_model_kind):
 *   forced:     periodic in t with period 2 pi / p[frequency_parameter];
 *   autonomous: f does not depend on t (equilibria and limit cycles; loaded and described,
 *               the commands refuse it for now).
 * All matrices are dense and column-major. The one required evaluation (evaluate) returns
 * SWIMCONT_OK, or SWIMCONT_FAILED when it cannot evaluate there (last_error then says why).
 *
 * Required and optional (as SUNDIALS' required and optional vector operations): the table's
 * abi_version, table_size, name, create, destroy, info and evaluate are required; description,
 * options and last_error may be NULL. In swimcont_model_info every count may be 0 with its array
 * NULL, every doc and unit may be NULL, and symmetry_sign and body may be NULL. Everything a
 * plugin declares is checked by the loader at load time (core/plugin_loader.hpp), which names
 * the plugin and the field in its message.
 */
#ifndef SWIMCONT_MODEL_ABI_H
#define SWIMCONT_MODEL_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SWIMCONT_MODEL_ABI_VERSION 2u

enum { SWIMCONT_OK = 0, SWIMCONT_FAILED = 1 };

/* What kind of ODE the model is (swimcont_model_info::kind). */
typedef enum swimcont_model_kind {
  SWIMCONT_MODEL_FORCED = 1,    /* period 2 pi / p[frequency_parameter] */
  SWIMCONT_MODEL_AUTONOMOUS = 2 /* no forcing: f independent of t, frequency_parameter = -1 */
} swimcont_model_kind;

/* Flags of a parameter's range (swimcont_parameter_info::bounds): an end not flagged is closed.
 * An infinite end is never attained, flagged or not. */
typedef enum swimcont_bound_flags {
  SWIMCONT_BOUNDS_CLOSED = 0u,
  SWIMCONT_LOWER_OPEN = 1u,
  SWIMCONT_UPPER_OPEN = 2u
} swimcont_bound_flags;

/* Model flags (swimcont_model_info::flags). */
typedef enum swimcont_model_flags {
  SWIMCONT_MODEL_NO_FLAGS = 0u,
  /* evaluate fills dgdz (the observables' state Jacobian); without it a request for dgdz fails. */
  SWIMCONT_MODEL_HAS_OBSERVABLES_JACOBIAN = 1u
} swimcont_model_flags;

/* A structural option, fixed when an instance is created (for example the number of links). */
typedef struct swimcont_option_info {
  const char* name;
  const char* doc; /* optional */
  int64_t default_value;
  int64_t min_value;
  int64_t max_value;
} swimcont_option_info;

/* A continuous parameter: admissible values lie between lower and upper, each end closed unless
 * flagged open in bounds (use -inf / +inf for no bound). The default must be admissible. */
typedef struct swimcont_parameter_info {
  const char* name;
  double default_value;
  double lower;
  double upper;
  uint32_t bounds;  /* swimcont_bound_flags, or-ed */
  const char* unit; /* optional: NULL or "" means dimensionless */
  const char* doc;  /* optional */
} swimcont_parameter_info;

/* An observable: an integrand g(t, z, p) evaluated along a solution. */
typedef struct swimcont_observable_info {
  const char* name;
  const char* doc; /* optional */
} swimcont_observable_info;

/* A state identified modulo `period` (2 pi for an angle): z and z + period e_state are one
 * point of the phase space (docs/plugin-guide.md, angle states). */
typedef struct swimcont_angle_state {
  int64_t state; /* index into the states */
  double period; /* > 0, finite */
} swimcont_angle_state;

/* One term coefficient * z[state] of a link angle. */
typedef struct swimcont_angle_term {
  int64_t state;
  double coefficient;
} swimcont_angle_term;

/* One rigid link of a planar chain, for figures. Its absolute angle (the direction of its axis,
 * pointing towards the head end, in the lab frame) is
 *   pose_coefficient * theta + sum_k terms[k].coefficient * z[terms[k].state]
 * with theta the integrated pose angle (that of the body frame). For the N-link swimmer with
 * reference link r: link i has theta + sum of the joint angles between link r and link i. */
typedef struct swimcont_body_link {
  double length; /* > 0, finite */
  double pose_coefficient;
  size_t term_count;
  const swimcont_angle_term* terms; /* term_count entries (NULL when 0) */
} swimcont_body_link;

/* The body as a chain of links joined end to end, head first: the tail end of links[i] is the
 * head end of links[i + 1]. The centre of links[reference_link] is the pose origin (x, y). */
typedef struct swimcont_body_geometry {
  size_t link_count;
  const swimcont_body_link* links;
  int64_t reference_link; /* 0 .. link_count - 1 */
} swimcont_body_geometry;

typedef struct swimcont_model_info {
  uint32_t kind;  /* swimcont_model_kind */
  uint32_t flags; /* swimcont_model_flags, or-ed */
  size_t state_dimension;
  const char* const* state_names; /* state_dimension entries */
  size_t parameter_count;
  const swimcont_parameter_info* parameters;
  size_t observable_count;
  const swimcont_observable_info* observables;
  /* forced: index of omega in parameters (the period is 2 pi / omega); autonomous: -1. */
  int64_t frequency_parameter;
  /* States identified modulo a period (may be 0 / NULL); each state at most once. */
  size_t angle_state_count;
  const swimcont_angle_state* angle_states;
  /* Index of the state that is the body orientation theta of the pose, or -1. When present, the
   * integrated pose angle starts from its value (docs/model.md, pose measures). */
  int64_t orientation_state;
  /* Index of the first of three observables (v_x, v_y, angular rate) giving the planar
   * rigid-body velocity of the body frame in body coordinates, or -1. When present,
   * swimcont integrates the pose (x, y, theta) and computes the locomotion observables. */
  int64_t body_velocity_observable;
  /* Optional Z2 symmetry f(S z, t + T/2) = S f(z, t) with S = diag(symmetry_sign) (for an
   * autonomous model f(S z) = S f(z)); NULL when the model has none. For swimmers S = -I. */
  const double* symmetry_sign;
  /* Optional: the body's links, for trajectories and sketches; NULL when not described. */
  const swimcont_body_geometry* body;
} swimcont_model_info;

/* One evaluation at (t, z, p). Every output pointer may be NULL, meaning "not needed" (as Ceres'
 * CostFunction::Evaluate): a plugin computes exactly what is asked and may share the work. */
typedef struct swimcont_evaluation {
  double t;
  const double* z; /* state_dimension */
  const double* p; /* parameter_count */
  /* The columns of df/dp asked for: parameter_column_count indices into the parameters. */
  const int64_t* parameter_columns;
  size_t parameter_column_count;
  double* f;    /* state_dimension */
  double* dfdz; /* state_dimension x state_dimension */
  double* dfdp; /* state_dimension x parameter_column_count: column j is df/dp[parameter_columns[j]] at fixed t */
  double* dfdt; /* state_dimension */
  double* g;    /* observable_count */
  double* dgdz; /* observable_count x state_dimension (only with SWIMCONT_MODEL_HAS_OBSERVABLES_JACOBIAN) */
} swimcont_evaluation;

typedef struct swimcont_model_instance swimcont_model_instance;

typedef struct swimcont_model_table {
  uint32_t abi_version; /* SWIMCONT_MODEL_ABI_VERSION the plugin was built with */
  uint32_t table_size;  /* sizeof(swimcont_model_table) in the plugin, for later extension */
  const char* name;
  const char* description; /* optional */
  size_t option_count;
  const swimcont_option_info* options;

  /* Creates an instance from option_count option values; NULL on failure, with a message in error. */
  swimcont_model_instance* (*create)(const int64_t* option_values, char* error, size_t error_size);
  void (*destroy)(swimcont_model_instance* instance);
  /* What the instance is: valid until destroy. */
  const swimcont_model_info* (*info)(const swimcont_model_instance* instance);
  /* The one evaluation entry (required). */
  int (*evaluate)(const swimcont_model_instance* instance, const swimcont_evaluation* evaluation);
  /* Optional: message for the last failed evaluation on this thread. */
  const char* (*last_error)(const swimcont_model_instance* instance);
} swimcont_model_table;

typedef uint32_t (*swimcont_model_abi_version_fn)(void);
typedef const swimcont_model_table* (*swimcont_model_table_fn)(void);

#define SWIMCONT_ABI_VERSION_SYMBOL "swimcont_model_abi_version"
#define SWIMCONT_TABLE_SYMBOL "swimcont_model_get_table"

#ifdef __cplusplus
}
#endif

#endif /* SWIMCONT_MODEL_ABI_H */

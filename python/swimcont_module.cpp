// _swimcont: the compiled half of the Python package (python/swimcont/), a thin pybind11 layer
// over the library API of include/swimcont/swimcont.hpp. It converts, it does not compute: every
// number comes from load_model, simulate, solve_orbit, continue_diagram, follow_pitchfork and
// optimise (docs/python.md). The settings structs are bound field by field, so the Python
// keywords take their defaults from the C++ structs themselves. The GIL is released while the
// library computes; the per-step callbacks take it back to call Python and to poll for Ctrl-C
// (docs/python.md, "Interrupts").
#include <swimcont/swimcont.hpp>

#include "api/sweep.hpp"
#include "continuation/continuation.hpp"
#include "core/did_you_mean.hpp"
#include "core/ode_integrator.hpp"
#include "core/orbit_observables.hpp"
#include "output/branch_table.hpp"
#include "output/orbit_files.hpp"

#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <dlfcn.h>

#include <atomic>
#include <mutex>
#include <thread>
#include <filesystem>
#include <optional>

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace swimcont;

namespace {

// --- Plugin search path --------------------------------------------------------------------------

// This extension's own file (dladdr of a symbol in it).
fs::path module_file() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&module_file), &info) && info.dli_fname) return fs::path(info.dli_fname);
  return {};
}

// The module's default plugin search path, as the binary's (core/plugin_loader.hpp):
// $SWIMCONT_PLUGIN_PATH, the build tree's plugin folder when this module is the build tree's
// (<build>/python/swimcont), then <prefix>/lib/swimcont/plugins of an installed module
// (<prefix>/lib/python3/dist-packages/swimcont) and the configured install folder.
std::vector<fs::path> default_search_path() {
  std::vector<fs::path> path;
  if (const char* env = std::getenv("SWIMCONT_PLUGIN_PATH")) {
    std::string s(env);
    size_t start = 0;
    while (start <= s.size()) {
      const size_t end = s.find(':', start);
      const std::string dir = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!dir.empty()) path.emplace_back(dir);
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  std::error_code ec;
  const fs::path here = fs::weakly_canonical(module_file(), ec).parent_path();
  const fs::path build_module_dir = fs::weakly_canonical(SWIMCONT_PYTHON_BUILD_DIR, ec);
  if (!here.empty() && here == build_module_dir) path.emplace_back(SWIMCONT_BUILD_PLUGIN_DIR);
  // <prefix>/lib/python3/dist-packages/swimcont -> <prefix>/lib/swimcont/plugins
  if (!here.empty()) path.push_back(here.parent_path().parent_path().parent_path() / "swimcont" / "plugins");
  if (std::find(path.begin(), path.end(), fs::path(SWIMCONT_INSTALL_PLUGIN_DIR)) == path.end())
    path.emplace_back(SWIMCONT_INSTALL_PLUGIN_DIR);
  return path;
}

// --- Interrupts and callbacks --------------------------------------------------------------------

// What stops a run from Python: Ctrl-C (a pending KeyboardInterrupt, polled with
// PyErr_CheckSignals at every callback) or an exception raised by the user's callback. Either sets
// `flag`, which the library polls (ContinuationSettings::interrupt and the others): the run stops
// after its current step and returns what it has. Lives outside the GIL-free scope, so that the
// Python error it may hold is released with the GIL held.
// A continuation step for the progress callback (the package's tqdm bar reads lower, upper and
// log_scale for its position): the same dict from `continuation` and `switch_branches`. With the
// GIL held.
py::dict step_report(const StepReport& r, const ContinuationSettings& settings) {
  py::dict report;
  report["branch"] = r.branch;
  report["step"] = r.step;
  report["parameter"] = r.parameter;
  report["norm"] = r.norm;
  report["ds"] = r.ds;
  report["newton_iterations"] = r.newton_iterations;
  report["max_multiplier"] = r.max_multiplier;
  report["stable"] = r.stable;
  report["special"] = r.special ? py::object(py::str(to_string(r.special->type))) : py::object(py::none());
  report["label"] = r.special ? r.special->label : 0;
  report["finished"] = r.finished != nullptr;
  report["stop"] = r.finished ? py::object(py::str(to_string(r.finished->stop))) : py::object(py::none());
  report["lower"] = settings.lower;
  report["upper"] = settings.upper;
  report["log_scale"] = settings.log_scale;
  return report;
}

struct Interruption {
  std::atomic<bool> flag{false};
  bool keyboard = false;
  std::optional<py::error_already_set> error;

  // With the GIL held.
  void poll() {
    if (flag.load()) return;
    if (PyErr_CheckSignals() != 0) {
      if (PyErr_ExceptionMatches(PyExc_KeyboardInterrupt)) {
        PyErr_Clear();
        keyboard = true;
      } else {
        error.emplace();  // fetches the pending error
      }
      flag = true;
    }
  }
  // With the GIL held: calls the user's callback, turning its exceptions into a stop.
  void call(const py::object& callback, const py::object& argument) {
    poll();
    if (flag.load() || callback.is_none()) return;
    try {
      callback(argument);
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_KeyboardInterrupt)) keyboard = true;
      else error.emplace(std::move(e));
      flag = true;
    }
  }
  // After the run, with the GIL held: a callback's own error is raised now.
  void rethrow() {
    if (error) {
      py::error_already_set e = std::move(*error);
      error.reset();
      throw e;
    }
  }
};

// --- One computation at a time per model ---------------------------------------------------------

// A loaded model with the lock of its plugin instance: with the GIL released, two Python threads
// could otherwise evaluate one instance at once (an instance may keep scratch space; Model keeps
// its own). Every LoadedModel this module makes is a ModelInstance. Recursive: a callback may
// use its own model between two steps of the run that called it (never within an evaluation).
struct ModelInstance : LoadedModel {
  explicit ModelInstance(LoadedModel&& m) : LoadedModel(std::move(m)) {}
  std::recursive_mutex busy;
};

// While the library computes: the GIL released, then the model's lock taken (in this order, so
// that a thread waiting for the lock holds no GIL the computing thread's callbacks need).
struct Computing {
  py::gil_scoped_release release;
  std::lock_guard<std::recursive_mutex> lock;
  explicit Computing(const LoadedModel& m) : lock(static_cast<ModelInstance&>(const_cast<LoadedModel&>(m)).busy) {}
};

// A parameter vector or state of the model's size (the library indexes them unchecked).
const Eigen::VectorXd& sized(const Eigen::VectorXd& v, Eigen::Index n, const char* what) {
  if (v.size() != n)
    throw SettingsError(what, "has " + std::to_string(v.size()) + " entries, the model has " + std::to_string(n));
  return v;
}
const Eigen::VectorXd& parameter_vector(const LoadedModel& m, const Eigen::VectorXd& p) {
  return sized(p, m.model->parameter_count(), "parameters");
}

// --- Conversions -------------------------------------------------------------------------------

const char* symmetry_name(OrbitSymmetry s) { return s == OrbitSymmetry::half_period ? "symmetric" : "full"; }

py::dict measures_dict(const OrbitMeasures& m) {
  py::dict d;
  for (size_t i = 0; i < m.names.size(); ++i) d[py::str(m.names[i])] = m.values[i];
  return d;
}

py::dict parameters_dict(const Model& model, const Eigen::VectorXd& p) {
  py::dict d;
  for (size_t i = 0; i < model.parameters().size(); ++i) d[py::str(model.parameters()[i].name)] = p[static_cast<Eigen::Index>(i)];
  return d;
}

// An orbit and the model it belongs to (its CollocationSystem refers to the model, so the
// handle keeps the plugin loaded).
struct OrbitHandle {
  std::shared_ptr<LoadedModel> model;
  Orbit orbit;
};

// A special point with its model (the start of follow_pitchfork).
struct SpecialPointHandle {
  std::shared_ptr<LoadedModel> model;
  SpecialPoint point;
};

OrbitHandle orbit_of(const std::shared_ptr<LoadedModel>& model, const BranchPoint& p) {
  return OrbitHandle{model, Orbit{p.system, p.u, p.p}};
}

py::dict special_point_dict(const std::shared_ptr<LoadedModel>& model, const SpecialPoint& sp, const std::string& parameter) {
  py::dict d;
  d["label"] = sp.label;
  d["type"] = to_string(sp.type);
  d["observable"] = sp.observable;
  d["branch"] = sp.branch;
  d["index"] = sp.index;
  d["parameter"] = sp.point.p[model->model->parameter_index(parameter)];
  d["parameters"] = parameters_dict(*model->model, sp.point.p);
  d["measures"] = measures_dict(sp.point.measures);
  d["multipliers"] = sp.point.multipliers.values;
  d["max_multiplier"] = sp.point.multipliers.values.size() ? sp.point.multipliers.largest_modulus() : 0.0;
  d["stable"] = sp.point.stable;
  d["stable_before"] = sp.stable_before ? py::object(py::bool_(*sp.stable_before)) : py::object(py::none());
  d["stable_after"] = sp.stable_after ? py::object(py::bool_(*sp.stable_after)) : py::object(py::none());
  d["criticality"] = sp.criticality;
  d["note"] = sp.note;
  d["meets_symmetric_branch"] = sp.meets_symmetric_branch;
  d["formulation"] = symmetry_name(sp.point.system->symmetry());
  d["initial_state"] = Eigen::VectorXd(sp.point.system->evaluate(sp.point.u, 0.0));
  d["orbit"] = orbit_of(model, sp.point);
  d["handle"] = SpecialPointHandle{model, sp};
  return d;
}

py::dict branch_dict(const std::shared_ptr<LoadedModel>& model, const Branch& b) {
  const Model& m = *model->model;
  const Eigen::Index n = static_cast<Eigen::Index>(b.points.size());
  const int free = m.parameter_index(b.parameter);
  std::vector<std::string> names = b.points.empty() ? orbit_measure_names(m) : b.points.front().measures.names;
  Eigen::VectorXd parameter(n), norm(n), max_multiplier(n), step(n);
  Eigen::MatrixXd parameters(n, m.parameter_count()), measures(n, static_cast<Eigen::Index>(names.size()));
  Eigen::VectorXi label(n), newton(n), ntst(n);
  py::array_t<bool> stable(n);
  auto stable_view = stable.mutable_unchecked<1>();
  py::list label_type, formulation;
  for (Eigen::Index i = 0; i < n; ++i) {
    const BranchPoint& p = b.points[static_cast<size_t>(i)];
    parameter[i] = p.p[free];
    parameters.row(i) = p.p.transpose();
    norm[i] = orbit_norm(*p.system, p.u);
    max_multiplier[i] = p.multipliers.values.size() ? p.multipliers.largest_modulus() : 0.0;
    stable_view(i) = p.stable;
    step[i] = p.step;
    label[i] = p.label;
    newton[i] = p.newton_iterations;
    ntst[i] = p.system->mesh().ntst();
    label_type.append(p.label_type);
    formulation.append(symmetry_name(p.system->symmetry()));
    for (size_t k = 0; k < names.size(); ++k)
      measures(i, static_cast<Eigen::Index>(k)) = k < p.measures.values.size() && p.measures.names[k] == names[k]
                                                     ? p.measures.values[k]
                                                     : p.measures.has(names[k]) ? p.measures.get(names[k]) : NAN;
  }
  py::dict d;
  d["id"] = b.id;
  d["parent"] = b.parent;
  d["parent_label"] = b.parent_label;
  d["formulation"] = symmetry_name(b.symmetry);
  d["parameter_name"] = b.parameter;
  d["stop"] = to_string(b.stop);
  d["stop_message"] = b.stop_message;
  d["parameter"] = parameter;
  d["parameters"] = parameters;
  d["norm"] = norm;
  d["max_multiplier"] = max_multiplier;
  d["stable"] = stable;
  d["step"] = step;
  d["label"] = label;
  d["label_type"] = label_type;
  d["newton_iterations"] = newton;
  d["ntst"] = ntst;
  d["point_formulation"] = formulation;
  d["measure_names"] = names;
  d["measures"] = measures;
  py::list specials;
  for (const SpecialPoint& sp : b.special_points) specials.append(special_point_dict(model, sp, b.parameter));
  d["special_points"] = specials;
  return d;
}

py::dict curve_dict(const Model& model, const PitchforkCurve& c, const std::string& first, const std::string& second) {
  const Eigen::Index n = static_cast<Eigen::Index>(c.points.size());
  const int i1 = model.parameter_index(first), i2 = model.parameter_index(second);
  Eigen::MatrixXd parameters(n, model.parameter_count());
  Eigen::VectorXd a(n), b(n), test(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& p = c.points[static_cast<size_t>(i)];
    parameters.row(i) = p.p.transpose();
    a[i] = p.p[i1];
    b[i] = p.p[i2];
    test[i] = p.test;
  }
  Eigen::MatrixXd turning(static_cast<Eigen::Index>(c.turning_points.size()), model.parameter_count());
  for (size_t i = 0; i < c.turning_points.size(); ++i) turning.row(static_cast<Eigen::Index>(i)) = c.turning_points[i].transpose();
  py::dict d;
  d["first_name"] = first;
  d["second_name"] = second;
  d["first"] = a;
  d["second"] = b;
  d["parameters"] = parameters;
  d["test"] = test;
  d["turning_points"] = turning;
  d["stop"] = to_string(c.stop);
  d["stop_reason"] = c.stop_message;
  return d;
}

template <class E>
std::vector<std::string> enum_names(int last) {
  std::vector<std::string> out;
  for (int i = 0; i <= last; ++i) out.emplace_back(to_string(static_cast<E>(i)));
  return out;
}

// The error translator raises the package's own classes (python/swimcont/errors.py).
py::object error_class(const char* name) { return py::module_::import("swimcont.errors").attr(name); }

void raise(const char* name, const std::string& message) {
  PyErr_SetObject(error_class(name).ptr(), py::str(message).ptr());
}

// The module's C++ exceptions as the package's Python errors; the output reader; enum names.
void bind_errors(py::module_& m) {
  // --- Errors: SettingsError keeps every violation; the package picks the Python class.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SettingsError& e) {
      py::list violations;
      for (const auto& v : e.violations())
        violations.append(py::make_tuple(v.field, v.problem,
                                         v.kind == SettingsViolation::Kind::unknown_name ? "unknown_name" : "invalid_value"));
      py::object error = error_class("settings_error")(py::str(e.what()), violations);
      PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(error.ptr())), error.ptr());
    } catch (const PluginInstanceError& e) {
      raise("PluginInstanceError", e.what());
    } catch (const PluginError& e) {
      raise("PluginError", e.what());
    } catch (const ModelEvaluationError& e) {
      raise("ModelEvaluationError", e.what());
    } catch (const StepBudgetExceeded& e) {
      raise("StepBudgetExceeded", e.what());
    } catch (const NumericalError& e) {
      raise("NumericalError", e.what());
    } catch (const Error& e) {
      raise("SwimcontError", e.what());
    }
  });

  // branches.csv through the output module's one reader (output/branch_table.hpp): {column: array}
  // in the file's column order; a truncated or foreign file raises with its file and line.
  m.def("read_branch_table", [](const std::filesystem::path& file) {
    const BranchTable t = BranchTable::read(file);
    const auto n = static_cast<py::ssize_t>(t.rows.size());
    auto ints = [&](auto get) {
      py::array_t<long long> a(n);
      for (py::ssize_t i = 0; i < n; ++i) a.mutable_at(i) = get(t.rows[static_cast<size_t>(i)]);
      return a;
    };
    auto reals = [&](auto get) {
      py::array_t<double> a(n);
      for (py::ssize_t i = 0; i < n; ++i) a.mutable_at(i) = get(t.rows[static_cast<size_t>(i)]);
      return a;
    };
    auto texts = [&](auto get) {
      py::list l;
      for (const BranchRow& r : t.rows) l.append(py::str(get(r)));
      return py::module_::import("numpy").attr("array")(l, py::arg("dtype") = "object");
    };
    py::dict out;
    out["branch"] = ints([](const BranchRow& r) { return r.branch; });
    out["point"] = ints([](const BranchRow& r) { return r.point; });
    out["label"] = ints([](const BranchRow& r) { return r.label; });
    out["type"] = texts([](const BranchRow& r) { return r.type; });
    out[py::str(t.parameter)] = reals([](const BranchRow& r) { return r.parameter; });
    out["norm"] = reals([](const BranchRow& r) { return r.norm; });
    for (size_t k = 0; k < t.measure_names.size(); ++k)
      out[py::str(t.measure_names[k])] = reals([k](const BranchRow& r) { return r.measures[k]; });
    out["max_multiplier"] = reals([](const BranchRow& r) { return r.max_multiplier; });
    out["stable"] = ints([](const BranchRow& r) { return r.stable ? 1 : 0; });
    out["newton_iterations"] = ints([](const BranchRow& r) { return r.newton_iterations; });
    out["step"] = reals([](const BranchRow& r) { return r.step; });
    out["formulation"] = texts([](const BranchRow& r) { return formulation_name(r.formulation); });
    return out;
  });

  m.def("did_you_mean", [](const std::string& word, const std::vector<std::string>& candidates) {
    return did_you_mean(word, candidates);
  });
  m.def("closest_match", &closest_match);
  m.def("default_search_path", &default_search_path);
  m.def("special_point_types", [] { return enum_names<SpecialPointType>(static_cast<int>(SpecialPointType::branch_point)); });
  m.def("stop_reasons", [] { return enum_names<StopReason>(static_cast<int>(StopReason::closed_curve)); });
  m.def("orbit_statuses", [] { return enum_names<OrbitStatus>(static_cast<int>(OrbitStatus::interrupted)); });
  m.def("simulation_stops", [] { return enum_names<SimulationStop>(static_cast<int>(SimulationStop::interrupted)); });
  m.def("optimisation_terminations",
        [] { return enum_names<OptimisationTermination>(static_cast<int>(OptimisationTermination::failed)); });
  m.def("is_regular_end", [](const std::string& reason) {
    const auto r = parse_stop_reason(reason);
    if (!r) throw py::value_error("unknown stop reason '" + reason + "'");
    return is_regular_end(*r);
  });
}

// The module's the settings structs, field by field (their defaults are the C++ initialisers).
void bind_settings(py::module_& m) {
  // --- Settings structs, field by field (their defaults are the C++ initialisers).
#define FIELD(cls, name) .def_readwrite(#name, &cls::name)
  py::class_<IntegratorOptions>(m, "IntegratorOptions")
      .def(py::init<>()) FIELD(IntegratorOptions, relative_tolerance) FIELD(IntegratorOptions, absolute_tolerance)
          FIELD(IntegratorOptions, initial_step) FIELD(IntegratorOptions, max_steps)
      .def_property_readonly_static("_fields", [](py::object) {
        return std::vector<std::string>{"relative_tolerance", "absolute_tolerance", "initial_step", "max_steps"};
      });
  py::class_<NewtonOptions>(m, "NewtonOptions")
      .def(py::init<>()) FIELD(NewtonOptions, tolerance) FIELD(NewtonOptions, max_iterations) FIELD(NewtonOptions, linear_solver)
      .def_property_readonly_static("_fields", [](py::object) {
        return std::vector<std::string>{"tolerance", "max_iterations", "linear_solver"};
      });
  py::class_<SimulationOptions>(m, "SimulationOptions")
      .def(py::init<>()) FIELD(SimulationOptions, max_periods) FIELD(SimulationOptions, until_converged)
          FIELD(SimulationOptions, convergence_tolerance) FIELD(SimulationOptions, samples_per_period)
              FIELD(SimulationOptions, statistics_samples_per_period) FIELD(SimulationOptions, keep_all_periods)
                  FIELD(SimulationOptions, integrator)
      .def_property_readonly_static("_fields", [](py::object) {
        return std::vector<std::string>{"max_periods", "until_converged", "convergence_tolerance", "samples_per_period",
                                        "statistics_samples_per_period", "keep_all_periods", "integrator"};
      });
  py::class_<OrbitSettings>(m, "OrbitSettings")
      .def(py::init<>()) FIELD(OrbitSettings, initial_state) FIELD(OrbitSettings, transient_periods)
          FIELD(OrbitSettings, ntst) FIELD(OrbitSettings, ncol) FIELD(OrbitSettings, mesh_tolerance)
              FIELD(OrbitSettings, max_ntst) FIELD(OrbitSettings, newton_max_iterations) FIELD(OrbitSettings, integrator)
      .def_property(
          "symmetry",
          [](const OrbitSettings& s) {
            return s.symmetry == OrbitSymmetryChoice::automatic ? "auto"
                   : s.symmetry == OrbitSymmetryChoice::symmetric ? "symmetric"
                                                                    : "full";
          },
          [](OrbitSettings& s, const std::string& v) {
            if (v == "auto") s.symmetry = OrbitSymmetryChoice::automatic;
            else if (v == "symmetric") s.symmetry = OrbitSymmetryChoice::symmetric;
            else if (v == "full") s.symmetry = OrbitSymmetryChoice::full;
            else throw SettingsError("symmetry", "is '" + v + "'; it must be one of auto, symmetric, full" +
                                                     did_you_mean(v, {"auto", "symmetric", "full"}));
          })
      .def_property_readonly_static("_fields", [](py::object) {
        return std::vector<std::string>{"initial_state", "transient_periods", "symmetry", "ntst", "ncol",
                                        "mesh_tolerance", "max_ntst", "newton_max_iterations", "integrator"};
      });
  py::class_<ContinuationSettings>(m, "ContinuationSettings")
      .def(py::init<>()) FIELD(ContinuationSettings, parameter) FIELD(ContinuationSettings, lower)
          FIELD(ContinuationSettings, upper) FIELD(ContinuationSettings, log_scale) FIELD(ContinuationSettings, direction)
              FIELD(ContinuationSettings, ds) FIELD(ContinuationSettings, ds_min) FIELD(ContinuationSettings, ds_max)
                  FIELD(ContinuationSettings, max_points) FIELD(ContinuationSettings, newton_tolerance)
                      FIELD(ContinuationSettings, newton_max_iterations) FIELD(ContinuationSettings, detect_bifurcations)
                          FIELD(ContinuationSettings, locate_tolerance) FIELD(ContinuationSettings, stability_tolerance)
                              FIELD(ContinuationSettings, zero_observables) FIELD(ContinuationSettings, extremum_observables)
                                  FIELD(ContinuationSettings, user_points) FIELD(ContinuationSettings, adapt_mesh_every)
                                      FIELD(ContinuationSettings, mesh_tolerance) FIELD(ContinuationSettings, max_ntst)
                                          FIELD(ContinuationSettings, linear_solver) FIELD(ContinuationSettings, switch_step)
      .def_property_readonly_static("_fields", [](py::object) {
        return std::vector<std::string>{
            "parameter",   "lower",           "upper",         "log_scale",           "direction",
            "ds",          "ds_min",          "ds_max",        "max_points",          "newton_tolerance",
            "newton_max_iterations", "detect_bifurcations", "locate_tolerance", "stability_tolerance",
            "zero_observables", "extremum_observables", "user_points", "adapt_mesh_every", "mesh_tolerance",
            "max_ntst",    "linear_solver",   "switch_step"};
      });
  m.def("gait_problem_defaults", [] {
    const GaitOptimisationProblem p;
    return py::dict(py::arg("objective") = p.objective, py::arg("maximise") = p.maximise,
                    py::arg("absolute") = p.absolute);
  });
  m.def("continuation_defaults", [](const LoadedModel& model) { return continuation_defaults(*model.model); });
  py::class_<PitchforkCurveSettings>(m, "PitchforkCurveSettings")
      .def(py::init<>()) FIELD(PitchforkCurveSettings, first) FIELD(PitchforkCurveSettings, second)
          FIELD(PitchforkCurveSettings, first_lower) FIELD(PitchforkCurveSettings, first_upper)
              FIELD(PitchforkCurveSettings, second_lower) FIELD(PitchforkCurveSettings, second_upper)
                  FIELD(PitchforkCurveSettings, first_log) FIELD(PitchforkCurveSettings, second_log)
                      FIELD(PitchforkCurveSettings, ds) FIELD(PitchforkCurveSettings, ds_min)
                          FIELD(PitchforkCurveSettings, ds_max) FIELD(PitchforkCurveSettings, max_points)
                              FIELD(PitchforkCurveSettings, tolerance) FIELD(PitchforkCurveSettings, adapt_mesh_every)
                                  FIELD(PitchforkCurveSettings, linear_solver)
      .def_property_readonly_static("_fields", [](py::object) {
        return std::vector<std::string>{"first",      "second",    "first_lower", "first_upper", "second_lower",
                                        "second_upper", "first_log", "second_log", "ds",        "ds_min",
                                        "ds_max",     "max_points", "tolerance", "adapt_mesh_every", "linear_solver"};
      });
  py::class_<GaitOptimisationOptions>(m, "GaitOptimisationOptions")
      .def(py::init<>()) FIELD(GaitOptimisationOptions, tolerance) FIELD(GaitOptimisationOptions, max_iterations)
          FIELD(GaitOptimisationOptions, newton) FIELD(GaitOptimisationOptions, mesh_tolerance)
              FIELD(GaitOptimisationOptions, max_ntst) FIELD(GaitOptimisationOptions, stability_tolerance)
                  FIELD(GaitOptimisationOptions, kkt_tolerance) FIELD(GaitOptimisationOptions, max_restarts)
      .def_property_readonly_static("_fields", [](py::object) {
        return std::vector<std::string>{"tolerance",           "max_iterations", "newton",       "mesh_tolerance",
                                        "max_ntst",            "stability_tolerance", "kkt_tolerance", "max_restarts"};
      });
#undef FIELD
}

// The module's loaded models: parameters, options, evaluation, body geometry.
void bind_models(py::module_& m) {
  // --- Models
  py::class_<LoadedModel, std::shared_ptr<LoadedModel>>(m, "LoadedModel")
      .def_property_readonly("name", [](const LoadedModel& l) { return l.model->name(); })
      .def_property_readonly("description", [](const LoadedModel& l) { return l.plugin.description; })
      .def_property_readonly("library_path", [](const LoadedModel& l) { return l.model->library_path(); })
      .def_property_readonly("state_names", [](const LoadedModel& l) { return l.model->state_names(); })
      .def_property_readonly("parameter_infos",
                             [](const LoadedModel& l) {
                               py::list out;
                               for (size_t i = 0; i < l.model->parameters().size(); ++i) {
                                 const ParameterInfo& p = l.model->parameters()[i];
                                 out.append(py::dict(py::arg("name") = p.name, py::arg("doc") = p.doc,
                                                     py::arg("default") = p.default_value, py::arg("lower") = p.lower,
                                                     py::arg("upper") = p.upper, py::arg("lower_open") = p.lower_open,
                                                     py::arg("upper_open") = p.upper_open,
                                                     py::arg("value") = l.parameters[static_cast<Eigen::Index>(i)],
                                                     py::arg("range") = p.range_text()));
                               }
                               return out;
                             })
      .def_property_readonly("observable_infos",
                             [](const LoadedModel& l) {
                               py::list out;
                               for (const auto& o : l.model->observables())
                                 out.append(py::dict(py::arg("name") = o.name, py::arg("doc") = o.doc));
                               return out;
                             })
      .def_property_readonly("option_infos",
                             [](const LoadedModel& l) {
                               py::list out;
                               for (size_t i = 0; i < l.plugin.options.size(); ++i) {
                                 const OptionInfo& o = l.plugin.options[i];
                                 out.append(py::dict(py::arg("name") = o.name, py::arg("doc") = o.doc,
                                                     py::arg("default") = o.default_value, py::arg("min") = o.min_value,
                                                     py::arg("max") = o.max_value, py::arg("value") = l.options[i].second));
                               }
                               return out;
                             })
      .def_property_readonly("parameter_values", [](const LoadedModel& l) { return l.parameters; })
      .def_property_readonly("measure_names", [](const LoadedModel& l) { return orbit_measure_names(*l.model); })
      .def_property_readonly("has_symmetry", [](const LoadedModel& l) { return l.model->symmetry_sign().has_value(); })
      .def_property_readonly("is_swimmer", [](const LoadedModel& l) { return has_planar_body_velocity(*l.model); })
      // The body geometry for figures, in the shape of the manifest's model.body (apps/model_config.cpp):
      // links head first with length, pose coefficient and angle terms by state name; None without one.
      .def_property_readonly("body",
                             [](const LoadedModel& l) -> py::object {
                               const auto& body = l.model->body();
                               if (!body) return py::none();
                               py::list links;
                               for (const auto& link : body->links) {
                                 py::dict angle;
                                 for (const auto& [state, coefficient] : link.terms) {
                                   const py::str name(l.model->state_names()[static_cast<size_t>(state)]);
                                   const double before = angle.contains(name) ? angle[name].cast<double>() : 0.0;
                                   angle[name] = before + coefficient;
                                 }
                                 links.append(py::dict(py::arg("length") = link.length,
                                                       py::arg("pose") = link.pose_coefficient, py::arg("angle") = angle));
                               }
                               return py::dict(py::arg("links") = links, py::arg("reference_link") = body->reference_link);
                             })
      .def_property_readonly("frequency_parameter",
                             [](const LoadedModel& l) { return l.model->parameters()[l.model->frequency_parameter()].name; })
      .def("period", [](const LoadedModel& l, const Eigen::VectorXd& p) { return l.model->period(parameter_vector(l, p)); })
      .def("parameters_with",
           [](const LoadedModel& l, const std::vector<std::pair<std::string, double>>& values) {
             return parameters_with(*l.model, l.parameters, values);
           })
      .def("parameter_dict",
           [](const LoadedModel& l, const Eigen::VectorXd& p) { return parameters_dict(*l.model, parameter_vector(l, p)); })
      .def("rhs", [](const LoadedModel& l, double t, const Eigen::VectorXd& z, const Eigen::VectorXd& p) {
        sized(z, l.model->state_dimension(), "z");
        parameter_vector(l, p);
        Computing computing(l);
        return Eigen::VectorXd(l.model->rhs(t, z, p));
      });

  m.def(
      "load_model",
      [](const std::string& plugin, const fs::path& plugin_file, const std::vector<std::pair<std::string, int64_t>>& options,
         const std::vector<std::pair<std::string, double>>& parameters, std::vector<fs::path> search_path) {
        ModelSpec spec;
        spec.plugin = plugin;
        spec.plugin_file = plugin_file;
        spec.options = options;
        spec.parameters = parameters;
        spec.search_path = search_path.empty() ? default_search_path() : std::move(search_path);
        py::gil_scoped_release release;
        return std::shared_ptr<LoadedModel>(std::make_shared<ModelInstance>(load_model(spec)));
      },
      py::arg("plugin"), py::arg("plugin_file"), py::arg("options"), py::arg("parameters"), py::arg("search_path"));
}

// The module's orbits and solve_orbit.
void bind_orbits(py::module_& m) {
  // --- Orbits
  py::class_<OrbitHandle>(m, "OrbitHandle")
      .def_property_readonly("model", [](const OrbitHandle& o) { return o.model; })
      .def_property_readonly("parameters", [](const OrbitHandle& o) { return o.orbit.parameters; })
      .def_property_readonly("formulation", [](const OrbitHandle& o) { return symmetry_name(o.orbit.system->symmetry()); })
      .def_property_readonly("ntst", [](const OrbitHandle& o) { return o.orbit.system->mesh().ntst(); })
      .def_property_readonly("ncol", [](const OrbitHandle& o) { return o.orbit.system->mesh().ncol(); })
      .def_property_readonly("period", [](const OrbitHandle& o) { return o.model->model->period(o.orbit.parameters); })
      // k per state: z(T) = z(0) + 2 pi k on the angle states (a rotating orbit); zeros otherwise.
      .def_property_readonly("winding", [](const OrbitHandle& o) {
        const Eigen::VectorXi& k = o.orbit.system->winding();
        return k.size() ? Eigen::VectorXi(k) : Eigen::VectorXi(Eigen::VectorXi::Zero(o.orbit.system->state_dimension()));
      })
      .def("measures",
           [](const OrbitHandle& o) {
             OrbitMeasures measures;
             {
               Computing computing(*o.model);
               measures = measures_of(o.orbit);
             }
             return measures_dict(measures);
           })
      .def("multipliers",
           [](const OrbitHandle& o) {
             Computing computing(*o.model);
             return Eigen::VectorXcd(multipliers_of(o.orbit).values);
           })
      // The orbit at normalised times s in [0, 1] of the full period, one row per time.
      .def("evaluate", [](const OrbitHandle& o, const Eigen::VectorXd& s) {
        for (Eigen::Index i = 0; i < s.size(); ++i)
          if (!(s[i] >= 0.0 && s[i] <= 1.0)) throw SettingsError("s", "normalised times must lie in [0, 1]");
        Eigen::MatrixXd z(s.size(), o.model->model->state_dimension());
        for (Eigen::Index i = 0; i < s.size(); ++i) z.row(i) = o.orbit.system->evaluate(o.orbit.u, s[i]).transpose();
        return z;
      });

  // A labelled orbit of an output folder (profiles/label_<k>.json, output/orbit_files.hpp), with
  // the label's parameters: what `start: {run, label}` gives the command line.
  m.def("read_orbit", [](const std::shared_ptr<LoadedModel>& model, const fs::path& folder, int64_t label) {
    return OrbitHandle{model, read_labelled_orbit(folder, label, *model->model, model->parameters)};
  });

  m.def("solve_orbit", [](const std::shared_ptr<LoadedModel>& model, const Eigen::VectorXd& parameters,
                          OrbitSettings settings) {
    parameter_vector(*model, parameters);
    Interruption interruption;
    settings.interrupt = &interruption.flag;
    OrbitSolution s;
    {
      Computing computing(*model);
      s = solve_orbit(*model->model, parameters, settings);
    }
    py::object orbit = s.converged() ? py::cast(OrbitHandle{model, s.orbit}) : py::none();
    return py::make_tuple(to_string(s.status), s.message, orbit, s.mesh_error);
  });
}

// The module's simulate and its per-period records.
void bind_simulation(py::module_& m) {
  // --- Simulation: the per-period records as arrays (the columns of periods.csv), the
  // trajectory samples when asked for.
  m.def("simulate", [](const std::shared_ptr<LoadedModel>& model, const Eigen::VectorXd& parameters,
                       const Eigen::VectorXd& initial_state, const SimulationOptions& options, bool trajectory,
                       const py::object& callback) {
    const Model& mdl = *model->model;
    parameter_vector(*model, parameters);
    if (auto violations = validate_simulation(mdl, parameters, initial_state, options); !violations.empty())
      throw SettingsError(std::move(violations));
    Interruption interruption;
    SimulationOptions opts = options;
    opts.integrator.interrupt = &interruption.flag;
    std::vector<double> times, samples;
    SimulationObserver observer;
    if (trajectory)
      observer.on_sample = [&](double t, const Eigen::VectorXd& z, const Eigen::Vector3d& pose) {
        times.push_back(t);
        samples.insert(samples.end(), z.data(), z.data() + z.size());
        samples.insert(samples.end(), pose.data(), pose.data() + 3);
      };
    std::vector<PeriodRecord> records;
    observer.on_period = [&](const PeriodRecord& r) {
      if (!opts.keep_all_periods) records.push_back(r);
      py::gil_scoped_acquire acquire;
      py::dict report;
      report["period"] = r.index;
      report["max_periods"] = opts.max_periods;
      report["map_change"] = r.map_change;
      interruption.call(callback, report);
      return !interruption.flag.load();
    };
    SimulationResult result;
    {
      Computing computing(*model);
      result = simulate(mdl, parameters, initial_state, opts, observer);
    }
    interruption.rethrow();
    if (opts.keep_all_periods) records = result.periods;
    const Eigen::Index np = static_cast<Eigen::Index>(records.size()), n = mdl.state_dimension(),
                       ng = mdl.observable_count();
    Eigen::VectorXi index(np);
    Eigen::VectorXd t_start(np), t_end(np), change(np), d(np), V(np), theta_bar(np), delta_theta(np), kappa(np);
    Eigen::MatrixXd start(np, n), end(np, n), mean(np, n), amplitude(np, n), observable_mean(np, ng), pose_end(np, 3);
    for (Eigen::Index i = 0; i < np; ++i) {
      const PeriodRecord& r = records[static_cast<size_t>(i)];
      index[i] = static_cast<int>(r.index);
      t_start[i] = r.t_start;
      t_end[i] = r.t_end;
      change[i] = r.map_change;
      start.row(i) = r.state_start.transpose();
      end.row(i) = r.state_end.transpose();
      mean.row(i) = r.state_mean.transpose();
      amplitude.row(i) = r.state_amplitude.transpose();
      if (ng) observable_mean.row(i) = r.observable_mean.transpose();
      pose_end.row(i) = r.pose_end.transpose();
      d[i] = r.d;
      V[i] = r.V_bar;
      theta_bar[i] = r.theta_bar;
      delta_theta[i] = r.delta_theta;
      kappa[i] = r.kappa;
    }
    py::dict out;
    out["period"] = result.period;
    out["converged"] = result.converged;
    out["stop"] = interruption.keyboard ? "interrupted" : to_string(result.stop);
    out["final_state"] = result.final_state;
    out["final_pose"] = Eigen::VectorXd(result.final_pose);
    out["index"] = index;
    out["t_start"] = t_start;
    out["t_end"] = t_end;
    out["map_change"] = change;
    out["state_start"] = start;
    out["state_end"] = end;
    out["state_mean"] = mean;
    out["state_amplitude"] = amplitude;
    out["observable_mean"] = observable_mean;
    out["pose_end"] = pose_end;
    out["d"] = d;
    out["V_bar"] = V;
    out["theta_bar"] = theta_bar;
    out["delta_theta"] = delta_theta;
    out["kappa"] = kappa;
    out["has_locomotion"] = has_planar_body_velocity(mdl);
    if (trajectory) {
      const Eigen::Index k = static_cast<Eigen::Index>(times.size());
      out["t"] = Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(times.data(), k));
      out["samples"] = Eigen::MatrixXd(Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(samples.data(), k, n + 3));
    }
    return out;
  });
}

// The module's continuation, switch_branches, follow_pitchfork.
void bind_continuation(py::module_& m) {
  // --- Continuation
  py::class_<SpecialPointHandle>(m, "SpecialPointHandle");

  m.def("continuation", [](const OrbitHandle& start, ContinuationSettings continuation, bool trace_up, bool trace_down,
                           bool switch_at_pitchforks, std::optional<PitchforkCurveSettings> follow,
                           const py::object& callback) {
    const std::shared_ptr<LoadedModel> model = start.model;
    Interruption interruption;
    DiagramSettings s;
    s.continuation = std::move(continuation);
    s.continuation.interrupt = &interruption.flag;
    s.trace_up = trace_up;
    s.trace_down = trace_down;
    s.switch_at_pitchforks = switch_at_pitchforks;
    s.follow = std::move(follow);
    if (s.follow) s.follow->interrupt = &interruption.flag;
    DiagramObserver observer;
    observer.on_step = [&](const StepReport& r) {
      py::gil_scoped_acquire acquire;
      interruption.call(callback, step_report(r, s.continuation));
    };
    Diagram d;
    {
      Computing computing(*model);
      d = continue_diagram(*model->model, start.orbit, s, observer);
    }
    interruption.rethrow();
    py::list branches, curves;
    for (const Branch& b : d.branches) branches.append(branch_dict(model, b));
    for (const FollowedCurve& c : d.curves) {
      py::dict cd = curve_dict(*model->model, c.curve, s.continuation.parameter, s.follow->second);
      cd["from_label"] = c.from_label;
      cd["direction"] = c.direction;
      curves.append(cd);
    }
    py::dict out;
    out["parameter"] = d.parameter;
    out["branches"] = branches;
    out["curves"] = curves;
    out["complete"] = d.complete();
    out["interrupted"] = interruption.flag.load();
    out["keyboard_interrupt"] = interruption.keyboard;
    return out;
  });

  m.def("follow_pitchfork", [](const SpecialPointHandle& pitchfork, PitchforkCurveSettings settings, int direction) {
    if (pitchfork.point.type != SpecialPointType::pitchfork)
      throw SettingsError("point", std::string("is a ") + to_string(pitchfork.point.type) + ", not a pitchfork");
    if (pitchfork.point.point.system->symmetry() != OrbitSymmetry::half_period)
      throw SettingsError("point", "is a pitchfork of a full-period branch; follow one of a symmetric branch");
    Interruption interruption;
    settings.interrupt = &interruption.flag;
    PitchforkCurve c;
    {
      Computing computing(*pitchfork.model);
      c = follow_pitchfork(*pitchfork.model->model, pitchfork.point, settings, direction);
    }
    py::dict cd = curve_dict(*pitchfork.model->model, c, settings.first, settings.second);
    cd["from_label"] = pitchfork.point.label;
    cd["direction"] = direction;
    return cd;
  });

  // Branch switching at a pitchfork of a symmetric branch (ContinuationRun::switch_at, as
  // continue_diagram does after tracing): the two full-period branches, traced in a run of their
  // own; the other pitchforks of the diagram are made known so that a branch reaching one ends
  // there, as in the diagram's own run (docs/theory.md section 8).
  m.def("switch_branches", [](const SpecialPointHandle& pitchfork, ContinuationSettings settings,
                              const std::vector<SpecialPointHandle>& known, const py::object& callback) {
    if (pitchfork.point.type != SpecialPointType::pitchfork)
      throw SettingsError("point", std::string("is a ") + to_string(pitchfork.point.type) + ", not a pitchfork");
    if (pitchfork.point.point.system->symmetry() != OrbitSymmetry::half_period)
      throw SettingsError("point", "is a pitchfork of a full-period branch; switch at one of a symmetric branch");
    const std::shared_ptr<LoadedModel> model = pitchfork.model;
    Interruption interruption;
    settings.interrupt = &interruption.flag;
    const auto on_step = [&](const StepReport& r) {
      py::gil_scoped_acquire acquire;
      interruption.call(callback, step_report(r, settings));
    };
    std::vector<Branch> branches;
    {
      Computing computing(*model);
      ContinuationRun run(*model->model, pitchfork.point.point.p, settings, on_step);
      for (const SpecialPointHandle& k : known)
        if (k.point.label != pitchfork.point.label && k.point.type == SpecialPointType::pitchfork) run.add_known_pitchfork(k.point);
      const std::vector<int> ids = run.switch_at(pitchfork.point);
      for (const int id : ids)
        for (const Branch& b : run.branches())
          if (b.id == id) branches.push_back(b);
    }
    interruption.rethrow();
    py::list out;
    for (const Branch& b : branches) out.append(branch_dict(model, b));
    py::dict d;
    d["parameter"] = settings.parameter;
    d["branches"] = out;
    d["curves"] = py::list();
    d["interrupted"] = interruption.flag.load();
    d["keyboard_interrupt"] = interruption.keyboard;
    return d;
  });
}

// The module's sweep: the library's sweep engine over outer values.
void bind_sweep(py::module_& m) {
  // A sweep through the library's engine (api/sweep.hpp): every cell of the outer values (grid or
  // zip) with the job (orbit or continue), on `jobs` worker threads with a model each.
  m.def("sweep", [](const std::shared_ptr<LoadedModel>& model, const std::string& job_kind,
                    const std::vector<std::pair<std::string, std::vector<double>>>& outer_values, bool zip,
                    OrbitSettings start, std::optional<ContinuationSettings> continuation, bool trace_up,
                    bool trace_down, bool switch_at_pitchforks, std::optional<PitchforkCurveSettings> follow,
                    int jobs, const py::object& callback) {
    const Model& mdl = *model->model;
    SweepJob job;
    if (job_kind == "orbit") job.kind = SweepJobKind::orbit;
    else if (job_kind == "continue") job.kind = SweepJobKind::continuation;
    else throw SettingsError("job", "is '" + job_kind + "'; swimcont.sweep runs 'orbit' or 'continue' cells");
    job.start = std::move(start);
    if (continuation) {
      job.diagram.continuation = *continuation;
      job.diagram.trace_up = trace_up;
      job.diagram.trace_down = trace_down;
      job.diagram.switch_at_pitchforks = switch_at_pitchforks;
      job.diagram.follow = follow;
    }
    std::vector<OuterParameter> outer;
    std::vector<int> outer_index;
    for (const auto& [name, values] : outer_values) {
      outer.push_back({name, values});
      outer_index.push_back(mdl.parameter_index(name));
    }
    const std::vector<SweepCell> cells = sweep_cells(outer, zip ? SweepCombination::zip : SweepCombination::grid);
    std::vector<long> pending(cells.size());
    for (size_t k = 0; k < cells.size(); ++k) pending[k] = static_cast<long>(k);
    const int workers = std::max(1, jobs > 0 ? jobs : static_cast<int>(std::thread::hardware_concurrency()));
    std::vector<std::unique_ptr<Model>> clones;
    std::vector<const Model*> models{&mdl};
    for (int w = 1; w < workers && w < static_cast<int>(cells.size()); ++w) {
      clones.push_back(mdl.clone());
      models.push_back(clones.back().get());
    }
    Interruption interruption;
    std::vector<std::optional<CellResult>> results(cells.size());
    SweepControl control;
    control.stop = &interruption.flag;
    long finished = 0;
    control.on_result = [&](long k, const CellResult& r) {
      results[static_cast<size_t>(k)] = r;
      ++finished;
      py::gil_scoped_acquire acquire;
      py::dict report;
      report["cell"] = k;
      report["done"] = finished;
      report["cells"] = static_cast<long>(cells.size());
      report["status"] = to_string(r.status);
      interruption.call(callback, report);
    };
    {
      Computing computing(*model);
      run_cells(models, job, model->parameters, outer_index, cells, pending, control);
    }
    interruption.rethrow();
    py::list rows;
    for (size_t k = 0; k < cells.size(); ++k) {
      py::dict row;
      row["cell"] = static_cast<long>(k);
      row["values"] = cells[k].values;
      if (const auto& r = results[k]) {
        row["status"] = to_string(r->status);
        row["failure"] = to_string(r->failure);  // "none" for a completed cell, as cells.csv
        row["message"] = r->message;
        row["measures"] = r->values;
        row["lists"] = r->lists;
      } else {
        row["status"] = "not_run";
      }
      rows.append(row);
    }
    py::dict out;
    std::vector<std::string> names;
    for (const auto& o : outer) names.push_back(o.name);
    out["outer"] = names;
    out["columns"] = sweep_columns(mdl, job);
    out["lists"] = sweep_list_columns(mdl, job);
    out["job"] = to_string(job.kind);
    out["cells"] = rows;
    out["interrupted"] = interruption.flag.load();
    out["keyboard_interrupt"] = interruption.keyboard;
    return out;
  });
}

// The module's optimise.
void bind_optimisation(py::module_& m) {
  // --- Optimisation
  m.def("optimise", [](const OrbitHandle& start, const std::string& objective, bool maximise, bool absolute,
                       const std::vector<std::tuple<std::string, double, double>>& variables,
                       const std::vector<std::tuple<std::string, double, double>>& constraints,
                       GaitOptimisationOptions options, const py::object& callback) {
    GaitOptimisationProblem problem;
    problem.objective = objective;
    problem.maximise = maximise;
    problem.absolute = absolute;
    for (const auto& [name, lo, hi] : variables) problem.variables.push_back({name, lo, hi});
    for (const auto& [name, lo, hi] : constraints) problem.constraints.push_back({name, lo, hi});
    Interruption interruption;
    options.interrupt = &interruption.flag;
    OptimisationCallback on_iterate = [&](const OptimisationIterate& it) {
      py::gil_scoped_acquire acquire;
      py::dict report;
      report["iteration"] = it.iteration;
      report["ntst"] = it.ntst;
      report["variables"] = it.variables;
      report["objective"] = it.objective;
      report["dual_infeasibility"] = it.dual_infeasibility;
      report["primal_infeasibility"] = it.primal_infeasibility;
      interruption.call(callback, report);
    };
    GaitOptimum g;
    {
      Computing computing(*start.model);
      g = optimise(start.orbit, problem, options, on_iterate);
    }
    interruption.rethrow();
    const Model& mdl = *start.model->model;
    const Eigen::Index nh = static_cast<Eigen::Index>(g.history.size()), nv = static_cast<Eigen::Index>(variables.size());
    Eigen::VectorXi h_iter(nh), h_ntst(nh), h_orbits(nh);
    Eigen::VectorXd h_obj(nh), h_du(nh), h_pr(nh);
    Eigen::MatrixXd h_vars(nh, nv);
    for (Eigen::Index i = 0; i < nh; ++i) {
      const auto& it = g.history[static_cast<size_t>(i)];
      h_iter[i] = it.iteration;
      h_ntst[i] = it.ntst;
      h_orbits[i] = it.orbits_solved;
      h_obj[i] = it.objective;
      h_du[i] = it.dual_infeasibility;
      h_pr[i] = it.primal_infeasibility;
      if (it.variables.size() == nv) h_vars.row(i) = it.variables.transpose();
    }
    py::dict history;
    history["iteration"] = h_iter;
    history["ntst"] = h_ntst;
    history["orbits_solved"] = h_orbits;
    history["objective"] = h_obj;
    history["dual_infeasibility"] = h_du;
    history["primal_infeasibility"] = h_pr;
    history["variables"] = h_vars;
    py::dict out;
    out["termination"] = interruption.keyboard ? "interrupted" : to_string(g.termination);
    out["message"] = g.message;
    out["converged"] = g.converged;
    out["ipopt_status"] = g.ipopt_status;
    out["parameters"] = parameters_dict(mdl, g.parameters.size() ? g.parameters : start.orbit.parameters);
    out["variables"] = g.variables;
    out["objective"] = g.objective;
    out["gradient"] = g.gradient;
    out["constraint_values"] = g.constraint_values;
    out["variables_at_bound"] = g.variables_at_bound;
    out["measures"] = measures_dict(g.measures);
    out["multipliers"] = g.multipliers.values;
    out["stable"] = g.stable;
    out["mesh_error"] = g.mesh_error;
    out["iterations"] = g.iterations;
    out["orbits_solved"] = g.orbits_solved;
    out["optimality_passed"] = g.optimality.passed;
    out["optimality_reason"] = g.optimality.reason;
    out["history"] = history;
    out["orbit"] = g.system ? py::cast(OrbitHandle{start.model, Orbit{g.system, g.u, g.parameters}}) : py::object(py::none());
    return out;
  });
}

}  // namespace

PYBIND11_MODULE(_swimcont, m) {
  m.doc() = "swimcont's library API (include/swimcont/swimcont.hpp); use the package `swimcont`, not this module";

  bind_errors(m);
  bind_settings(m);
  bind_models(m);
  bind_orbits(m);
  bind_simulation(m);
  bind_continuation(m);
  bind_sweep(m);
  bind_optimisation(m);
}

// The library API (include/swimcont/swimcont.hpp) alone, no command line and no files: a whole
// case-4 diagram gives the special points of the example examples/case4_continue.yaml (its
// expected file holds the values and tolerances, read here); an interrupted diagram goes on in
// its memory store to the same diagram (run_diagram, include/swimcont/diagram_run.hpp); bad
// settings raise SettingsError naming every violated field.
#include <swimcont/diagram_run.hpp>
#include <swimcont/swimcont.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <fstream>
#include <map>

namespace swimcont {
namespace {

ModelSpec case4_spec() {
  ModelSpec spec;
  spec.plugin = "nlink";
  spec.options = {{"links", 3}};
  spec.parameters = {{"omega", 2}, {"A_1", 0.5}, {"A_2", 0}, {"k_1", 0.01}, {"k_2", 1}};
  spec.search_path = {SWIMCONT_BUILD_PLUGIN_DIR};
  return spec;
}

// The expected file's check at `key` (value with tolerances, or equals).
nlohmann::json expected_check(const std::string& key) {
  std::ifstream in(std::string(SWIMCONT_SOURCE_DIR) + "/examples/case4_continue.expected.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  return j.at("expect").at("summary.json").at(key);
}

void expect_close(double actual, const nlohmann::json& check, const std::string& what) {
  const double value = check.at("value").get<double>();
  const double tol = check.value("abs_tol", 0.0) + check.value("rel_tol", 0.0) * std::abs(value);
  EXPECT_NEAR(actual, value, tol) << what;
}

// The case-4 run of the example, its start orbit and settings.
struct Case4Run {
  LoadedModel m = load_model(case4_spec());
  OrbitSolution start;
  DiagramSettings settings;
  Case4Run() {
    OrbitSettings o;
    o.symmetry = OrbitSymmetryChoice::symmetric;
    o.transient_periods = 5;
    o.ntst = 50;
    o.ncol = 4;
    start = solve_orbit(*m.model, m.parameters, o);
    settings.continuation = continuation_defaults(*m.model);
    settings.continuation.parameter = "omega";
    settings.continuation.lower = 0.085;
    settings.continuation.upper = 10;
    settings.continuation.log_scale = true;
    settings.continuation.user_points = {2};
  }
};

TEST(LibraryApi, Case4DiagramHasTheExamplesSpecialPoints) {
  const Case4Run run;
  const LoadedModel& m = run.m;
  ASSERT_TRUE(run.start.converged()) << to_string(run.start.status) << ": " << run.start.message;
  const Diagram d = continue_diagram(*m.model, run.start.orbit, run.settings);

  // The symmetric branch (up and down) and the two mirror-image asymmetric ones.
  ASSERT_EQ(d.branches.size(), 4u);
  EXPECT_TRUE(d.complete());
  for (const Branch& b : d.branches) EXPECT_TRUE(is_regular_end(b.stop)) << b.id << ": " << b.stop_message;
  EXPECT_TRUE(d.special_points(SpecialPointType::fold).empty());

  std::vector<const SpecialPoint*> pitchforks = d.special_points(SpecialPointType::pitchfork);
  std::erase_if(pitchforks, [](const SpecialPoint* p) { return p->meets_symmetric_branch; });
  ASSERT_EQ(pitchforks.size(), 2u);
  std::sort(pitchforks.begin(), pitchforks.end(),
            [](const SpecialPoint* a, const SpecialPoint* b) { return a->point.p[0] < b->point.p[0]; });
  const int omega = m.model->parameter_index("omega");
  for (int i = 0; i < 2; ++i) {
    const std::string key = "pitchfork[" + std::to_string(i) + "]";
    expect_close(pitchforks[i]->point.p[omega], expected_check(key + ".omega"), key);
    EXPECT_EQ(pitchforks[i]->criticality, expected_check(key + ".criticality").at("equals").get<std::string>());
  }

  // At omega = 2 the asymmetric branches pass through the example's two initial states.
  std::vector<Eigen::VectorXd> asymmetric_at_2;
  for (const SpecialPoint* u : d.special_points(SpecialPointType::user)) {
    EXPECT_DOUBLE_EQ(u->point.p[omega], 2.0);
    if (u->point.system->symmetry() == OrbitSymmetry::none) asymmetric_at_2.push_back(u->point.system->evaluate(u->point.u, 0.0));
  }
  ASSERT_EQ(asymmetric_at_2.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const nlohmann::json check = expected_check("user[" + std::to_string(i) + "].initial_state");
    const std::vector<double> value = check.at("value").get<std::vector<double>>();
    const double tol = check.at("abs_tol").get<double>();
    bool found = false;
    for (const Eigen::VectorXd& z : asymmetric_at_2)
      found = found || (std::abs(z[0] - value[0]) <= tol && std::abs(z[1] - value[1]) <= tol);
    EXPECT_TRUE(found) << "no asymmetric orbit at omega = 2 through (" << value[0] << ", " << value[1] << ")";
  }
  // Every labelled point can be found by its label.
  for (const SpecialPoint* p : d.special_points()) EXPECT_NE(d.labelled(p->label), nullptr) << p->label;
}

// The special points of a diagram by (type, branch, k-th of its type on the branch): labels differ
// after a resume (the interrupted branch's old end keeps its label).
std::map<std::tuple<std::string, int, int>, double> special_omegas(const Diagram& d, int omega) {
  std::map<std::tuple<std::string, int, int>, double> out;
  std::map<std::pair<std::string, int>, int> count;
  for (const SpecialPoint* sp : d.special_points()) {
    const int k = count[{to_string(sp->type), sp->branch}]++;
    out[{to_string(sp->type), sp->branch, k}] = sp->point.p[omega];
  }
  return out;
}

TEST(LibraryApi, AnInterruptedDiagramGoesOnInItsMemoryStoreToTheSameDiagram) {
  Case4Run run;
  ASSERT_TRUE(run.start.converged()) << run.start.message;
  const Diagram reference = continue_diagram(*run.m.model, run.start.orbit, run.settings);
  const int omega = run.m.model->parameter_index("omega");

  // Interrupted after 60 steps (on the branch down from the start: the one up has about 40).
  std::atomic<bool> stop{false};
  DiagramSettings settings = run.settings;
  settings.continuation.interrupt = &stop;
  int steps = 0, starts = 0;
  DiagramRunObserver observer;
  observer.on_step = [&](const StepReport& r) {
    if (!r.special && !r.finished && ++steps == 60) stop = true;
  };
  auto start = [&] {
    ++starts;
    return run.start.orbit;
  };
  MemoryDiagramStore store(*run.m.model, "omega");
  run_diagram(*run.m.model, run.start.orbit.parameters, settings, store, start, observer);
  const Diagram partial = store.diagram();
  ASSERT_LT(partial.branches.size(), reference.branches.size());
  ASSERT_FALSE(partial.branches.empty());
  EXPECT_EQ(partial.branches.back().stop, StopReason::interrupted);
  EXPECT_FALSE(partial.complete());

  // Again on the same store: the interrupted branch goes on from its last point, the rest is
  // done, the start is not needed again.
  stop = false;
  run_diagram(*run.m.model, run.start.orbit.parameters, settings, store, start, observer);
  EXPECT_EQ(starts, 1);
  const Diagram resumed = store.diagram();
  ASSERT_EQ(resumed.branches.size(), reference.branches.size());
  EXPECT_TRUE(resumed.complete());
  for (size_t i = 0; i < reference.branches.size(); ++i) {
    const Branch &b = resumed.branches[i], &e = reference.branches[i];
    EXPECT_EQ(b.stop, e.stop) << b.id;
    EXPECT_EQ(b.symmetry, e.symmetry) << b.id;
    // The resumed branch starts its step control again at the initial step (as --resume does),
    // so it may take a few more points than the uninterrupted one, never fewer (give or take the
    // step that straddles the interruption).
    EXPECT_GE(b.points.size() + 2, e.points.size()) << b.id;
    EXPECT_LE(b.points.size(), e.points.size() + e.points.size() / 5) << b.id;
  }
  const auto found = special_omegas(resumed, omega), expected = special_omegas(reference, omega);
  ASSERT_EQ(found.size(), expected.size());
  for (const auto& [key, value] : expected) {
    ASSERT_TRUE(found.count(key)) << std::get<0>(key) << " on branch " << std::get<1>(key);
    EXPECT_NEAR(found.at(key), value, 1e-6 * value) << std::get<0>(key) << " on branch " << std::get<1>(key);  // located to 1e-8
  }
}

TEST(LibraryApi, ModelSpecMistakesAreSettingsErrorsNamingEachField) {
  ModelSpec spec = case4_spec();
  spec.parameters = {{"omgea", 1.0}, {"k_1", -1.0}};
  try {
    load_model(spec);
    FAIL() << "accepted an unknown parameter";
  } catch (const SettingsError& e) {
    ASSERT_EQ(e.violations().size(), 2u);
    EXPECT_EQ(e.violations()[0].field, "parameters.omgea");
    EXPECT_EQ(e.violations()[0].kind, SettingsViolation::Kind::unknown_name);
    EXPECT_NE(e.violations()[0].problem.find("did you mean 'omega'"), std::string::npos) << e.violations()[0].problem;
    EXPECT_EQ(e.violations()[1].field, "parameters.k_1");
    EXPECT_EQ(e.violations()[1].kind, SettingsViolation::Kind::invalid_value);
  }
  spec = case4_spec();
  spec.options = {{"lniks", 3}};
  EXPECT_THROW(load_model(spec), SettingsError);
  spec = case4_spec();
  spec.plugin = "nlnik";
  try {
    load_model(spec);
    FAIL() << "found a plugin that does not exist";
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'nlink'"), std::string::npos) << e.what();
  }
}

TEST(LibraryApi, InvalidDiagramSettingsListEveryViolation) {
  const LoadedModel m = load_model(case4_spec());
  DiagramSettings s;
  s.continuation.ds_min = 1.0;  // above ds: "ds" is outside [ds_min, ds_max]
  s.continuation.lower = 3;
  s.continuation.upper = 1;     // empty range
  s.trace_up = s.trace_down = false;
  const auto violations = s.validate();
  std::vector<std::string> fields;
  for (const auto& v : violations) fields.push_back(v.field);
  EXPECT_NE(std::find(fields.begin(), fields.end(), "continuation.ds"), fields.end());
  EXPECT_NE(std::find(fields.begin(), fields.end(), "continuation.lower"), fields.end());
  EXPECT_NE(std::find(fields.begin(), fields.end(), "trace_up"), fields.end());
  Orbit nothing;
  EXPECT_THROW(continue_diagram(*m.model, nothing, s), SettingsError);

  OrbitSettings o;
  o.ntst = 0;
  o.initial_state = Eigen::VectorXd::Zero(5);  // the model has 2 states
  try {
    solve_orbit(*m.model, m.parameters, o);
    FAIL() << "accepted ntst = 0";
  } catch (const SettingsError& e) {
    ASSERT_EQ(e.violations().size(), 2u);
    EXPECT_EQ(e.violations()[0].field, "ntst");
    EXPECT_EQ(e.violations()[1].field, "initial_state");
  }
}

TEST(LibraryApi, SolveOrbitReportsNewtonFailureAsAStatus) {
  const LoadedModel m = load_model(case4_spec());
  OrbitSettings o;
  o.transient_periods = 0;
  o.ntst = 2;  // far too coarse for Newton from a zero state...
  o.ncol = 2;
  o.newton_max_iterations = 1;  // ...in one iteration
  o.initial_state = Eigen::Vector2d(3.0, -3.0);
  const OrbitSolution s = solve_orbit(*m.model, m.parameters, o);
  EXPECT_EQ(s.status, OrbitStatus::not_converged);
  EXPECT_FALSE(s.converged());
  EXPECT_FALSE(s.message.empty());
}

// A six-link full-period orbit at low frequency with a free joint (k_1 = 0) winding it far: on
// the default NTST 50 its measures were off by up to 2.3e-5 relative. solve_orbit re-solves it on
// finer meshes until the error estimate is within mesh_tolerance (docs/theory.md section 2).
// Expected values: an independent implementation of the model (resistive force theory as
// docs/model.md states it, in Python with SciPy: DOP853 at rtol 1e-12 to the periodic state,
// Newton on the period map), held to 2e-7 relative (the mesh tolerance with a margin).
TEST(LibraryApi, SolveOrbitRefinesTheMeshToItsTolerance) {
  ModelSpec spec;
  spec.plugin = "nlink";
  spec.options = {{"links", 6}, {"body_link", 5}};
  spec.parameters = {{"omega", 0.4097580348530407}, {"psi", -0.40066668029136476}, {"drag_ratio", 1.8774977663722865},
                     {"A_1", 0.9210814807411634},  {"k_1", 0.0},                  {"gamma_1", 0.27637434381763226},
                     {"A_2", -0.796065637126447},  {"k_2", 0.8067927578606024},   {"gamma_2", 0.6487397868056761},
                     {"A_3", 1.0486994941987966},  {"k_3", 0.01},                 {"gamma_3", 0.8803210957738212},
                     {"A_4", 0.0},                 {"k_4", 2.8755436935315317},   {"gamma_4", -0.4247492443396137},
                     {"A_5", -0.8971715384218695}, {"k_5", 1.1498465680850327},   {"gamma_5", 2.4311680255548245}};
  spec.search_path = {SWIMCONT_BUILD_PLUGIN_DIR};
  const LoadedModel m = load_model(spec);
  OrbitSettings o;
  o.transient_periods = 100;
  o.initial_state.resize(5);
  o.initial_state << 0.3356760923639591, 0.4333577853920362, -0.05409435837675158, 0.23008591447430238,
      -0.06930421321372704;
  const OrbitSolution refined = solve_orbit(*m.model, m.parameters, o);
  ASSERT_TRUE(refined.converged()) << refined.message;
  EXPECT_LE(refined.mesh_error, o.mesh_tolerance);
  EXPECT_GT(refined.orbit.system->mesh().ntst(), o.ntst);
  const OrbitMeasures measures = measures_of(refined.orbit);
  const std::map<std::string, double> independent = {{"d", -0.08957046890444438},
                                                     {"theta_bar", -0.15140084792930258},
                                                     {"delta_theta", -0.13133469128952444},
                                                     {"mean_phi_3", -0.5819394458279691}};
  for (const auto& [name, value] : independent) EXPECT_NEAR(measures.get(name), value, 2e-7 * std::abs(value)) << name;
  EXPECT_NEAR(multipliers_of(refined.orbit).largest_modulus(), 0.9002078021756964, 2e-7);
  // Without the error control the mesh stays, and its estimate says it is too coarse.
  o.mesh_tolerance = 0.0;
  const OrbitSolution fixed = solve_orbit(*m.model, m.parameters, o);
  ASSERT_TRUE(fixed.converged());
  EXPECT_EQ(fixed.orbit.system->mesh().ntst(), o.ntst);
  EXPECT_GT(fixed.mesh_error, 1e-7);
  EXPECT_GT(std::abs(measures_of(fixed.orbit).get("mean_phi_3") - independent.at("mean_phi_3")), 1e-6);
}

}  // namespace
}  // namespace swimcont

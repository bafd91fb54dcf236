// Rotating orbits, z(T) = z(0) + 2 pi k e_i in angle states (docs/theory.md section 12), on the
// phase oscillator theta' = nu + eps sin(omega t - theta), y' = -y + cos(theta)
// (models/phase_oscillator), whose 1:1 locked orbit is known in closed form: theta = omega t + phi,
// sin(phi) = (nu - omega) / eps, y = Re(e^{i(omega t + phi)} / (1 + i omega)), multipliers
// exp(-eps cos(phi) T) and exp(-T). Collocation against it, its Jacobian against central
// differences with k = 1, its multipliers against shooting's variational equations, its measures,
// and the windings the constructors refuse.
#include "core/collocation.hpp"
#include "core/errors.hpp"
#include "core/floquet.hpp"
#include "core/orbit_observables.hpp"
#include "core/plugin_loader.hpp"
#include "core/shooting.hpp"
#include "core/simulation.hpp"
#include "output/orbit_files.hpp"

#include <swimcont/swimcont.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <numbers>

namespace swimcont {
namespace {

constexpr double kPi = std::numbers::pi;

std::unique_ptr<Model> load_model(const std::string& name) {
  PluginLoader loader({SWIMCONT_BUILD_PLUGIN_DIR});
  return PluginLoader::instantiate(loader.open(name), {});
}

struct Locked {
  double omega = 1.0, nu = 1.2, eps = 0.5;
  Eigen::VectorXd p() const { return (Eigen::VectorXd(3) << omega, nu, eps).finished(); }
  double period() const { return 2.0 * kPi / omega; }
  double phi() const { return std::asin((nu - omega) / eps); }  // cos(phi) > 0: the stable one
  Eigen::VectorXd z(double t) const {
    const std::complex<double> i(0.0, 1.0);
    Eigen::VectorXd out(2);
    out << omega * t + phi(), (std::exp(i * (omega * t + phi())) / (1.0 + i * omega)).real();
    return out;
  }
};

Eigen::VectorXi winding_one() { return (Eigen::VectorXi(2) << 1, 0).finished(); }

TEST(RotatingOrbit, CollocationConvergesToTheLockedOrbit) {
  auto model = load_model("phase_oscillator");
  const Locked locked;
  const CollocationSystem system(*model, CollocationMesh(40, 4, 1.0), OrbitSymmetry::none, winding_one());
  EXPECT_TRUE(system.rotating());
  EXPECT_DOUBLE_EQ(system.boundary_offset()[0], 2.0 * kPi);
  // A guess off the orbit (phase and filter perturbed), as a simulation would give.
  Eigen::VectorXd u = system.discretise([&](double s) {
    Eigen::VectorXd z = locked.z(s * locked.period());
    z[0] += 0.3 * std::cos(2.0 * kPi * s) + 0.2;
    z[1] *= 0.7;
    return z;
  });
  const NewtonReport report = solve_collocation(system, locked.p(), u);
  ASSERT_TRUE(report.converged);
  double error = 0.0;
  for (double s = 0.0; s <= 1.0 + 1e-12; s += 0.01)
    error = std::max(error, (system.evaluate(u, s) - locked.z(s * locked.period())).lpNorm<Eigen::Infinity>());
  EXPECT_LT(error, 1e-8);
  // Past the end of the lap the orbit goes on shifted by the winding.
  EXPECT_NEAR(system.evaluate(u, 1.25)[0] - system.evaluate(u, 0.25)[0], 2.0 * kPi, 1e-12);
  // The same guess on an orbit without winding does not converge: z(T) = z(0) has no solution near it.
  const CollocationSystem plain(*model, CollocationMesh(20, 4, 1.0), OrbitSymmetry::none);
  Eigen::VectorXd v = plain.discretise([&](double s) { return locked.z(s * locked.period()); });
  EXPECT_FALSE(solve_collocation(plain, locked.p(), v).converged);
}

TEST(RotatingOrbit, JacobianMatchesCentralDifferencesWithWinding) {
  auto model = load_model("phase_oscillator");
  const Locked locked;
  const CollocationSystem system(*model, CollocationMesh(6, 3, 1.0), OrbitSymmetry::none, winding_one());
  // Not an orbit: the Jacobian is checked at a generic point.
  Eigen::VectorXd u = system.discretise([&](double s) {
    Eigen::VectorXd z = locked.z(s * locked.period());
    z[0] += 0.4 * std::sin(4.0 * kPi * s);
    z[1] += 0.1;
    return z;
  });
  Eigen::SparseMatrix<double> jacobian;
  Eigen::VectorXd r0;
  system.linearise(u, locked.p(), -1, nullptr, jacobian, r0);
  Eigen::VectorXd r_check;
  system.residual(u, locked.p(), r_check);
  EXPECT_LT((r0 - r_check).lpNorm<Eigen::Infinity>(), 1e-14);
  const Eigen::MatrixXd dense(jacobian);
  const double h = 1e-6;
  double worst = 0.0;
  for (int col = 0; col < system.size(); ++col) {
    Eigen::VectorXd up = u, down = u, rp, rm;
    up[col] += h;
    down[col] -= h;
    system.residual(up, locked.p(), rp);
    system.residual(down, locked.p(), rm);
    worst = std::max(worst, ((rp - rm) / (2 * h) - dense.col(col)).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(worst, 1e-8);
  // The residual's dependence on the winding: the last interval's equations see the end node
  // 2 pi higher. Its Gauss-point rows change, the others do not.
  const CollocationSystem plain(*model, CollocationMesh(6, 3, 1.0), OrbitSymmetry::none);
  Eigen::VectorXd r_plain;
  plain.residual(u, locked.p(), r_plain);
  const int last_rows = 2 * 3;
  EXPECT_EQ((r_plain - r0).head(system.size() - last_rows).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_GT((r_plain - r0).tail(last_rows).lpNorm<Eigen::Infinity>(), 1.0);
}

TEST(RotatingOrbit, MultipliersMatchTheVariationalEquationsAndTheClosedForm) {
  auto model = load_model("phase_oscillator");
  const Locked locked;
  const CollocationSystem system(*model, CollocationMesh(20, 4, 1.0), OrbitSymmetry::none, winding_one());
  Eigen::VectorXd u = system.discretise([&](double s) { return locked.z(s * locked.period()); });
  ASSERT_TRUE(solve_collocation(system, locked.p(), u).converged);
  const FloquetMultipliers collocation = floquet_multipliers_of_map(system.period_map_jacobian(u, locked.p()), false);
  // Shooting with the same winding, from a perturbed start: the variational equations' monodromy.
  ShootingOptions options;
  options.winding = winding_one();
  const ShootingResult shot =
      shoot_periodic_orbit(*model, locked.p(), locked.z(0.0) + Eigen::Vector2d(0.2, -0.1), OrbitSymmetry::none, options);
  ASSERT_TRUE(shot.converged);
  EXPECT_LT((shot.initial_state - u.head(2)).lpNorm<Eigen::Infinity>(), 1e-9);
  const FloquetMultipliers variational = floquet_multipliers_of_map(shot.map_jacobian, false);
  const double theta_multiplier = std::exp(-locked.eps * std::cos(locked.phi()) * locked.period());
  const double y_multiplier = std::exp(-locked.period());
  std::vector<double> expected{theta_multiplier, y_multiplier};
  std::sort(expected.rbegin(), expected.rend());
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(collocation.values[i].real(), expected[i], 1e-9 * expected[i] + 1e-12);
    EXPECT_NEAR(collocation.values[i].real(), variational.values[i].real(), 1e-8 * expected[i] + 1e-12);
    EXPECT_NEAR(collocation.values[i].imag(), 0.0, 1e-12);
  }
}

TEST(RotatingOrbit, MeasuresAreThoseOfTheLapOnTheLift) {
  auto model = load_model("phase_oscillator");
  const Locked locked;
  const CollocationSystem system(*model, CollocationMesh(40, 4, 1.0), OrbitSymmetry::none, winding_one());
  Eigen::VectorXd u = system.discretise([&](double s) { return locked.z(s * locked.period()); });
  ASSERT_TRUE(solve_collocation(system, locked.p(), u).converged);
  const OrbitMeasures m = measure_orbit(system, u, locked.p());
  // theta = omega t + phi over [0, T]: mean phi + pi, half range pi; the filter's mean is 0 (its
  // input cos(theta) has none) and its amplitude 1 / |1 + i omega|.
  EXPECT_NEAR(m.get("mean_theta"), locked.phi() + kPi, 1e-9);
  EXPECT_NEAR(m.get("amplitude_theta"), kPi, 1e-9);
  EXPECT_NEAR(m.get("mean_y"), 0.0, 1e-9);
  EXPECT_NEAR(m.get("amplitude_y"), 1.0 / std::sqrt(1.0 + locked.omega * locked.omega), 1e-9);
  // The observable theta' averages to omega on a 1:1 locked orbit.
  EXPECT_NEAR(m.get("mean_rate"), locked.omega, 1e-9);
}

TEST(RotatingOrbit, WindingsThatCannotBeAreRefused) {
  auto model = load_model("phase_oscillator");
  const CollocationMesh mesh(6, 3, 1.0);
  auto message = [](const Model& on, const Eigen::VectorXi& k, OrbitSymmetry symmetry,
                    const CollocationMesh& m) -> std::string {
    try {
      CollocationSystem(on, m, symmetry, k);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(*model, winding_one(), OrbitSymmetry::none, mesh), "");
  EXPECT_NE(message(*model, (Eigen::VectorXi(2) << 0, 1).finished(), OrbitSymmetry::none, mesh).find("'y'"),
            std::string::npos);
  EXPECT_NE(message(*model, Eigen::VectorXi::Ones(3), OrbitSymmetry::none, mesh).find("one entry per state"),
            std::string::npos);
  auto linear = load_model("linear_oscillator");  // no angle states
  EXPECT_NE(message(*linear, Eigen::VectorXi::Ones(2), OrbitSymmetry::none, mesh).find("not an angle state"),
            std::string::npos);
  EXPECT_EQ(winding_between(*model, Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(0.1 + 4 * kPi + 0.3, 5.0)),
            (Eigen::VectorXi(2) << 2, 0).finished());
  EXPECT_EQ(winding_between(*linear, Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(10.0, 5.0)), Eigen::VectorXi::Zero(2));
  auto magnetic = load_model("magnetic");  // symmetric, theta_1 an angle state
  const Eigen::VectorXi k = (Eigen::VectorXi(3) << 1, 0, 0).finished();
  EXPECT_EQ(message(*magnetic, k, OrbitSymmetry::none, mesh), "");
  EXPECT_NE(message(*magnetic, k, OrbitSymmetry::half_period, CollocationMesh(6, 3, 0.5)).find("half a period"),
            std::string::npos);
}

// --- From simulation to a rotating orbit ---------------------------------------------------------

LoadedModel load(const std::string& plugin, std::vector<std::pair<std::string, int64_t>> options,
                 std::vector<std::pair<std::string, double>> parameters) {
  ModelSpec spec;
  spec.plugin = plugin;
  spec.options = std::move(options);
  spec.parameters = std::move(parameters);
  spec.search_path = {SWIMCONT_BUILD_PLUGIN_DIR};
  return load_model(spec);
}

TEST(RotatingOrbit, SimulationReportsTheWindingAndSolveOrbitPicksItUp) {
  const LoadedModel m = load("phase_oscillator", {}, {});
  const Locked locked;
  SimulationOptions options;
  options.max_periods = 200;
  options.convergence_tolerance = 1e-9;
  const SimulationResult sim = simulate(*m.model, m.parameters, Eigen::Vector2d(0.0, 0.0), options);
  ASSERT_TRUE(sim.converged);  // modulo the winding: z(kT) - z((k-1)T) = (2 pi, 0)
  EXPECT_EQ(sim.periods.back().winding, winding_one());
  // The period mean of theta = omega t + phi + 2 pi m over any period is phi + pi modulo 2 pi.
  EXPECT_NEAR(std::remainder(sim.periods.back().state_mean[0] - locked.phi() - kPi, 2.0 * kPi), 0.0, 1e-7);
  OrbitSettings settings;
  settings.ntst = 20;
  settings.transient_periods = 20;
  const OrbitSolution orbit = solve_orbit(*m.model, m.parameters, settings);
  ASSERT_TRUE(orbit.converged()) << orbit.message;
  EXPECT_EQ(orbit.orbit.system->winding(), winding_one());
  // theta_0 is the locked phase modulo 2 pi.
  EXPECT_NEAR(std::remainder(orbit.orbit.u[0] - locked.phi(), 2.0 * kPi), 0.0, 1e-8);
  EXPECT_NEAR(orbit.orbit.u[1], locked.z(0.0)[1], 1e-8);
  EXPECT_NEAR(measures_of(orbit.orbit).get("mean_rate"), locked.omega, 1e-9);
  // Unlocked (|nu - omega| > eps) the phase drifts and no period has a whole winding: no orbit.
  const LoadedModel drifting = load("phase_oscillator", {}, {{"nu", 2.0}, {"eps", 0.3}});
  EXPECT_FALSE(solve_orbit(*drifting.model, drifting.parameters, settings).converged());
}

// The locked orbits of the phase oscillator in omega form a circle, sin(phi) = (nu - omega) / eps:
// stable for cos(phi) > 0, unstable beyond the folds at omega = nu -+ eps, and after one loop the
// lift's phase has grown by 2 pi. Continued as rotating orbits, the branch passes both folds and
// ends where it closes modulo 2 pi.
TEST(RotatingOrbit, LockedBranchPassesBothFoldsAndClosesModuloTwoPi) {
  const LoadedModel m = load("phase_oscillator", {}, {});
  const Locked locked;
  OrbitSettings start;
  start.ntst = 20;
  start.transient_periods = 20;
  const OrbitSolution orbit = solve_orbit(*m.model, m.parameters, start);
  ASSERT_TRUE(orbit.converged()) << orbit.message;
  DiagramSettings settings;
  settings.continuation.parameter = "omega";
  settings.continuation.lower = 0.2;
  settings.continuation.upper = 3.0;
  settings.continuation.ds_max = 0.1;
  settings.trace_down = false;
  const Diagram diagram = continue_diagram(*m.model, orbit.orbit, settings);
  ASSERT_EQ(diagram.branches.size(), 1u);
  const Branch& branch = diagram.branches[0];
  EXPECT_EQ(branch.stop, StopReason::closes_modulo_2pi) << branch.stop_message;
  EXPECT_TRUE(is_regular_end(branch.stop));
  // omega increasing lowers sin(phi): phi falls through -pi/2 (fold at nu + eps) and -3 pi/2
  // (fold at nu - eps) back to its start less 2 pi.
  EXPECT_NE(branch.stop_message.find("-1 x 6.28319 in theta"), std::string::npos) << branch.stop_message;
  const auto folds = diagram.special_points(SpecialPointType::fold);
  ASSERT_EQ(folds.size(), 2u);
  std::vector<double> at{folds[0]->point.p[0], folds[1]->point.p[0]};
  std::sort(at.begin(), at.end());
  EXPECT_NEAR(at[0], locked.nu - locked.eps, 1e-6);
  EXPECT_NEAR(at[1], locked.nu + locked.eps, 1e-6);
  for (const BranchPoint& point : branch.points) {
    EXPECT_EQ(point.system->winding(), winding_one());
    EXPECT_NEAR(point.measures.get("mean_rate"), point.p[0], 1e-8);  // 1:1 locked at every point
  }
  // The last point is the first one's orbit, its phase 2 pi further on.
  const BranchPoint& first = branch.points.front();
  const BranchPoint& last = branch.points.back();
  EXPECT_NEAR(last.p[0], first.p[0], 0.1);
  EXPECT_NEAR(last.measures.get("mean_theta") - first.measures.get("mean_theta"), -2.0 * kPi, 0.3);
  EXPECT_LT(branch.points.size(), 200u);
}

// A labelled rotating orbit (profiles/label_<k>.json) keeps its winding, so `start: {run, label}`
// restarts it; a winding the model cannot have is refused naming the file.
TEST(RotatingOrbit, ALabelledRotatingOrbitIsReadBackWithItsWinding) {
  const LoadedModel m = load("phase_oscillator", {}, {});
  OrbitSettings start;
  start.ntst = 20;
  start.transient_periods = 20;
  const OrbitSolution orbit = solve_orbit(*m.model, m.parameters, start);
  ASSERT_TRUE(orbit.converged()) << orbit.message;
  ASSERT_EQ(orbit.orbit.system->winding(), winding_one());
  BranchPoint point;
  point.system = orbit.orbit.system;
  point.u = orbit.orbit.u;
  point.p = orbit.orbit.parameters;
  point.label = 1;
  point.label_type = "start";
  const std::filesystem::path folder = std::filesystem::path(testing::TempDir()) / "rotating_labelled";
  std::filesystem::create_directories(folder / "profiles");
  nlohmann::ordered_json profile = profile_json(point, *m.model, 1);
  std::ofstream(folder / "profiles" / "label_1.json") << profile.dump();
  const Orbit read = read_labelled_orbit(folder, 1, *m.model, m.parameters, {});
  EXPECT_EQ(read.system->winding(), winding_one());
  EXPECT_EQ(read.u, orbit.orbit.u);
  // Its residual is zero as written: the winding is part of the equations.
  Eigen::VectorXd r;
  read.system->residual(read.u, read.parameters, r);
  EXPECT_LT(r.lpNorm<Eigen::Infinity>(), 1e-9);

  profile["winding"] = {0, 1};  // y is no angle state
  std::ofstream(folder / "profiles" / "label_2.json") << profile.dump();
  try {
    read_labelled_orbit(folder, 2, *m.model, m.parameters, {});
    ADD_FAILURE() << "a winding on a state that is no angle was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("label_2.json"), std::string::npos) << e.what();
  }
}

// The user's run (docs/model.md, the magnetic swimmer): continued in b, the branches switched at
// the subcritical pitchfork wind theta_1 by 2 pi and come back to the pitchfork shifted: each ends
// closes_modulo_2pi, one +2 pi and one -2 pi, in a few dozen points.
TEST(RotatingOrbit, MagneticContinuationInBEndsWhereItClosesModuloTwoPi) {
  const LoadedModel m = load("magnetic", {{"links", 3}}, {{"omega", 1}, {"m_B0", 1}, {"b", 1}, {"k_1", 1}, {"k_2", 1}});
  OrbitSettings start;
  start.symmetry = OrbitSymmetryChoice::symmetric;
  start.ntst = 40;
  start.transient_periods = 30;
  const OrbitSolution orbit = solve_orbit(*m.model, m.parameters, start);
  ASSERT_TRUE(orbit.converged()) << orbit.message;
  DiagramSettings settings;
  settings.continuation = continuation_defaults(*m.model);
  settings.continuation.parameter = "b";
  settings.continuation.lower = 0.5;
  settings.continuation.upper = 4.0;
  const Diagram diagram = continue_diagram(*m.model, orbit.orbit, settings);
  EXPECT_TRUE(diagram.complete());
  int closed = 0;
  std::vector<std::string> shifts;
  for (const Branch& b : diagram.branches) {
    if (b.symmetry == OrbitSymmetry::half_period) {
      EXPECT_EQ(b.stop, StopReason::range_end) << b.stop_message;
      continue;
    }
    EXPECT_EQ(b.stop, StopReason::closes_modulo_2pi) << b.stop_message;
    EXPECT_LT(b.points.size(), 150u);
    if (b.stop != StopReason::closes_modulo_2pi) continue;
    ++closed;
    const double drift = b.points.back().measures.get("mean_theta_1") - b.points.front().measures.get("mean_theta_1");
    EXPECT_NEAR(std::abs(drift), 2.0 * kPi, 0.05) << drift;
    shifts.push_back(drift > 0 ? "+" : "-");
    // Where it closes: at the pitchfork's b.
    EXPECT_NEAR(b.points.back().p[m.model->parameter_index("b")], b.points.front().p[m.model->parameter_index("b")], 1e-3);
  }
  EXPECT_EQ(closed, 2);
  std::sort(shifts.begin(), shifts.end());
  EXPECT_EQ(shifts, (std::vector<std::string>{"+", "-"}));
}

// At b = 3 the magnetic swimmer settles with its head against the field's mean direction: an orbit
// symmetric about theta_1 = pi, not 0. Its theta_bar (the period mean of the orientation state) is
// the same from `simulate`'s last period and from the collocation orbit's measures (those of every
// point of `continue`), pi, and the next period starts where the orbit does.
TEST(RotatingOrbit, MagneticThetaBarAgreesBetweenSimulationAndCollocation) {
  const LoadedModel m = load("magnetic", {{"links", 3}}, {{"omega", 1}, {"m_B0", 1}, {"b", 3}, {"k_1", 1}, {"k_2", 1}});
  SimulationOptions options;
  options.max_periods = 400;
  options.convergence_tolerance = 1e-10;
  options.integrator.relative_tolerance = 1e-10;
  options.integrator.absolute_tolerance = 1e-12;
  const SimulationResult sim = simulate(*m.model, m.parameters, Eigen::Vector3d::Zero(), options);
  ASSERT_TRUE(sim.converged);
  const PeriodRecord& last = sim.periods.back();
  EXPECT_EQ(last.winding, Eigen::VectorXi::Zero(3));
  OrbitSettings settings;
  settings.ntst = 60;
  settings.initial_state = last.state_end;
  settings.transient_periods = 1;
  const OrbitSolution orbit = solve_orbit(*m.model, m.parameters, settings);
  ASSERT_TRUE(orbit.converged()) << orbit.message;
  const OrbitMeasures measures = measures_of(orbit.orbit);
  EXPECT_NEAR(last.theta_bar, kPi, 1e-6);
  EXPECT_NEAR(measures.get("theta_bar"), last.theta_bar, 1e-8);
  EXPECT_NEAR(measures.get("d"), last.d, 1e-8);
  EXPECT_NEAR(measures.get("delta_theta"), 0.0, 1e-9);
}

// Paper case 3 (k_1 = 0, docs/model.md): the gaits about phi_1 = pi and -pi, one orbit once
// phi_1 is an angle state (nlink option free_joint: 1), two in the lift.
TEST(RotatingOrbit, Case3GaitsAreOneModuloTwoPi) {
  const std::vector<std::pair<std::string, double>> parameters{{"omega", 1}, {"A_1", 0.5}, {"A_2", 0}, {"k_2", 1}};
  const LoadedModel free = load("nlink", {{"links", 3}, {"free_joint", 1}}, parameters);
  ASSERT_EQ(free.model->angle_states().size(), 1u);
  EXPECT_EQ(free.model->angle_states()[0].state, 0);
  EXPECT_EQ(free.parameters[free.model->parameter_index("k_1")], 0.0);
  OrbitSettings settings;
  settings.symmetry = OrbitSymmetryChoice::full;
  settings.ntst = 40;
  settings.transient_periods = 300;
  auto gait = [&](const LoadedModel& m, double phi_1) {
    settings.initial_state = Eigen::Vector2d(phi_1, 0.0);
    OrbitSolution s = solve_orbit(*m.model, m.parameters, settings);
    EXPECT_TRUE(s.converged()) << s.message;
    return s.orbit;
  };
  const Orbit plus = gait(free, 2.8), minus = gait(free, -2.8);
  ASSERT_TRUE(plus.system && minus.system);
  EXPECT_NEAR(measures_of(plus).get("mean_phi_1"), kPi, 1e-6);
  EXPECT_NEAR(measures_of(minus).get("mean_phi_1"), -kPi, 1e-6);
  EXPECT_FALSE(plus.system->rotating());
  EXPECT_LT(distance_modulo_angles(*plus.system, plus.u, *minus.system, minus.u), 1e-7);
  // Without the declaration (k_1 = 0 as a value) the same two gaits are 2 pi apart.
  const LoadedModel sprung = load("nlink", {{"links", 3}}, {{"omega", 1}, {"A_1", 0.5}, {"A_2", 0}, {"k_1", 0}, {"k_2", 1}});
  const Orbit lift_plus = gait(sprung, 2.8), lift_minus = gait(sprung, -2.8);
  ASSERT_TRUE(lift_plus.system && lift_minus.system);
  EXPECT_NEAR(distance_modulo_angles(*lift_plus.system, lift_plus.u, *lift_minus.system, lift_minus.u), 2.0 * kPi, 0.5);
}

}  // namespace
}  // namespace swimcont

// The N-link swimmer plugin (models/nlink): resistance matrix, frame and reference-link
// invariance, exact Jacobians, mirror symmetry, power balance, and the two sign conventions
// fixed against the paper (case 4 orbit point, case 1 swimming direction). docs/model.md
// describes each check.
#include "core/errors.hpp"
#include "core/ode_integrator.hpp"
#include "core/plugin_loader.hpp"
#include "models/nlink/nlink_reference.hpp"
#include "models/nlink/nlink_swimmer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace swimcont {
namespace {

constexpr double kPi = 3.14159265358979323846;
namespace ref = nlink::reference;

std::unique_ptr<Model> load_nlink(int links, int body_link = 0) {
  auto library = PluginLoader({SWIMCONT_BUILD_PLUGIN_DIR}).open("nlink");
  return PluginLoader::instantiate(library, {{"links", links}, {"body_link", body_link}});
}

void set(const Model& model, Eigen::VectorXd& p, const std::string& name, double value) {
  p[model.parameter_index(name)] = value;
}

// Random torque parameters (every joint forced, phases and stiffnesses varied).
Eigen::VectorXd random_parameters(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd p = model.default_parameters();
  const int joints = model.state_dimension();
  set(model, p, "omega", 1.3);
  set(model, p, "drag_ratio", 2.0 + 0.5 * unit(rng));
  set(model, p, "psi", 0.4);
  for (int i = 1; i <= joints; ++i) {
    set(model, p, "A_" + std::to_string(i), unit(rng));
    set(model, p, "k_" + std::to_string(i), 1.0 + 0.5 * unit(rng));
    set(model, p, "gamma_" + std::to_string(i), 3.0 * unit(rng));
  }
  return p;
}

Eigen::VectorXd random_shape(int joints, double amplitude, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd phi(joints);
  for (int k = 0; k < joints; ++k) phi[k] = amplitude * unit(rng);
  return phi;
}

Eigen::Matrix2d rotation(double angle) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}

Eigen::VectorXd torques(int joints, double t, const Eigen::VectorXd& phi, const Eigen::VectorXd& p) {
  Eigen::VectorXd tau(joints);
  nlink::joint_torques(joints, t, phi.data(), p.data(), tau.data());
  return tau;
}

const IntegratorOptions kTight{1e-12, 1e-13, 1e-4};

// Swimmer state with pose: (phi, x, y, theta, integral of theta), qdot = Rot(theta) (v_x, v_y, thetadot) (eq. 3).
struct Swim {
  std::vector<double> times;
  std::vector<Eigen::VectorXd> states;
};

Swim swim(const Model& model, const Eigen::VectorXd& p, const Eigen::VectorXd& phi0, const Eigen::Vector3d& pose0,
          double t0, double t1, int samples) {
  const int n = model.state_dimension();
  const int bv = model.body_velocity_observable();
  Eigen::VectorXd g(model.observable_count());
  OdeSystem system = [&](double t, const double* y, double* dy) {
    model.rhs(t, y, p.data(), dy);
    model.observables(t, y, p.data(), g.data());
    const double theta = y[n + 2];
    dy[n] = std::cos(theta) * g[bv] - std::sin(theta) * g[bv + 1];
    dy[n + 1] = std::sin(theta) * g[bv] + std::cos(theta) * g[bv + 1];
    dy[n + 2] = g[bv + 2];
    dy[n + 3] = theta;
  };
  Eigen::VectorXd y(n + 4);
  y << phi0, pose0, 0.0;
  Swim out;
  for (int s = 0; s <= samples; ++s) out.times.push_back(t0 + (t1 - t0) * s / samples);
  integrate(system, y, out.times, [&](double, const Eigen::VectorXd& state) { out.states.push_back(state); }, kTight);
  return out;
}

// Symmetric periodic orbit by Newton on the half-period map: z0 = -z(T/2; z0) (docs/theory.md section 5).
struct SymmetricOrbit {
  Eigen::VectorXd initial_state;
  Eigen::MatrixXd half_monodromy;
};

SymmetricOrbit symmetric_orbit(const Model& model, const Eigen::VectorXd& p, Eigen::VectorXd z) {
  const double T = model.period(p);
  const int n = model.state_dimension();
  for (int iteration = 0; iteration < 40; ++iteration) {
    const Flow flow = integrate_flow(model, p, z, 0.0, T / 2, true, kTight);
    const Eigen::VectorXd residual = z + flow.state;
    const Eigen::MatrixXd jacobian = Eigen::MatrixXd::Identity(n, n) + flow.sensitivity;
    const Eigen::VectorXd step = jacobian.lu().solve(-residual);
    z += step;
    if (step.norm() < 1e-12 * (1.0 + z.norm()))
      return {z, integrate_flow(model, p, z, 0.0, T / 2, true, kTight).sensitivity};
  }
  throw NumericalError("half-period Newton did not converge");
}

// d = Delta r . (cos theta_bar, sin theta_bar) over one period from t = 0 (paper section 4).
struct PeriodDisplacement {
  double d;
  double delta_theta;
  double excursion;  // largest distance of the reference centre from its start during the period
};

PeriodDisplacement displacement_over_period(const Model& model, const Eigen::VectorXd& p, const Eigen::VectorXd& z0) {
  const int n = model.state_dimension();
  const double T = model.period(p);
  const Swim path = swim(model, p, z0, Eigen::Vector3d::Zero(), 0.0, T, 200);
  const Eigen::VectorXd& end = path.states.back();
  const double theta_bar = end[n + 3] / T;
  PeriodDisplacement out{end[n] * std::cos(theta_bar) + end[n + 1] * std::sin(theta_bar), end[n + 2], 0.0};
  for (const auto& s : path.states) out.excursion = std::max(out.excursion, std::hypot(s[n], s[n + 1]));
  return out;
}

TEST(NLinkModel, DescribesStatesParametersAndObservables) {
  auto model = load_nlink(4);
  EXPECT_EQ(model->name(), "nlink");
  EXPECT_EQ(model->state_names(), (std::vector<std::string>{"phi_1", "phi_2", "phi_3"}));
  const std::vector<std::string> expected = {"omega", "drag_ratio", "psi", "A_1", "A_2", "A_3",
                                             "k_1", "k_2", "k_3", "gamma_1", "gamma_2", "gamma_3"};
  ASSERT_EQ(model->parameter_count(), static_cast<int>(expected.size()));
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(model->parameters()[i].name, expected[i]);
  const Eigen::VectorXd p = model->default_parameters();
  EXPECT_EQ(p[model->parameter_index("omega")], 1.0);
  EXPECT_EQ(p[model->parameter_index("drag_ratio")], 2.0);
  EXPECT_EQ(p[model->parameter_index("k_2")], 1.0);
  EXPECT_EQ(p[model->parameter_index("A_2")], 0.0);
  EXPECT_FALSE(model->parameters()[model->parameter_index("k_1")].admits(-0.1));
  EXPECT_FALSE(model->parameters()[model->parameter_index("omega")].admits(0.0));
  EXPECT_EQ(model->frequency_parameter(), model->parameter_index("omega"));
  EXPECT_EQ(model->body_velocity_observable(), model->observable_index("body_velocity_x"));
  EXPECT_EQ(model->observable_index("body_velocity_y"), model->body_velocity_observable() + 1);
  EXPECT_EQ(model->observable_index("body_angular_velocity"), model->body_velocity_observable() + 2);
  EXPECT_GE(model->observable_index("input_power"), 0);
  ASSERT_TRUE(model->symmetry_sign().has_value());
  EXPECT_EQ((*model->symmetry_sign() - Eigen::VectorXd::Constant(3, -1.0)).norm(), 0.0);
}

TEST(NLinkModel, ReferenceLinkDefaultsToPaperChoice) {
  EXPECT_EQ(nlink::NLinkSwimmer<>(3, 0).reference_link(), 2);  // middle link
  EXPECT_EQ(nlink::NLinkSwimmer<>(5, 0).reference_link(), 3);
  EXPECT_EQ(nlink::NLinkSwimmer<>(6, 0).reference_link(), 1);  // head
  EXPECT_EQ(nlink::NLinkSwimmer<>(6, 4).reference_link(), 4);
  EXPECT_THROW(load_nlink(3, 4), std::exception);
  EXPECT_THROW(load_nlink(1), std::exception);
}

// R symmetric positive definite; and equal to the independent world-frame reference
// (automatic differentiation of the chain walk) after rotating the body axes by theta.
TEST(NLinkModel, ResistanceMatrixIsSymmetricPositiveDefiniteAndMatchesReference) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int links : {2, 3, 6, 10}) {
    for (int body_link = 1; body_link <= links; body_link += std::max(1, links / 3)) {
      nlink::NLinkSwimmer<> swimmer(links, body_link);
      for (int trial = 0; trial < 5; ++trial) {
        SCOPED_TRACE("links " + std::to_string(links) + ", body link " + std::to_string(body_link));
        const Eigen::VectorXd phi = random_shape(links - 1, 2.0, rng);
        const double drag_ratio = 2.0 + unit(rng);
        const Eigen::MatrixXd R = swimmer.resistance(phi.data(), drag_ratio);
        EXPECT_LE((R - R.transpose()).norm(), 1e-14 * R.norm());
        const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(R).eigenvalues();
        EXPECT_GT(eig.minCoeff(), 1e-8 * eig.maxCoeff());
        // World frame with the reference link at (x, y, theta): R_w = T^T R T, T = diag(Rot(-theta), I).
        Eigen::VectorXd q(links + 2);
        q << unit(rng), unit(rng), kPi * unit(rng), phi;
        Eigen::MatrixXd to_body = Eigen::MatrixXd::Identity(links + 2, links + 2);
        to_body.topLeftCorner(2, 2) = rotation(-q[2]);
        const Eigen::MatrixXd Rw = ref::world_resistance(links, body_link - 1, q, drag_ratio);
        EXPECT_LE((Rw - to_body.transpose() * R * to_body).norm(), 1e-12 * R.norm());
      }
    }
  }
}

// Rotating the whole swimmer rotates every link velocity and leaves the body velocity as it
// is: the plugin's body velocity equals Rot(-theta) (xdot, ydot) from world frames at two angles.
TEST(NLinkModel, BodyVelocityIsUnchangedByRigidRotation) {
  std::mt19937 rng(11);
  for (int links : {2, 3, 6}) {
    auto model = load_nlink(links);
    const int r = nlink::resolve_body_link(links, 0) - 1;
    const int bv = model->body_velocity_observable();
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd p = random_parameters(*model, rng);
      const Eigen::VectorXd phi = random_shape(links - 1, 1.5, rng);
      const double t = 0.3 * trial, drag = p[model->parameter_index("drag_ratio")];
      const Eigen::VectorXd g = model->observables(t, phi, p);
      const Eigen::VectorXd tau = torques(links - 1, t, phi, p);
      std::vector<std::vector<Eigen::Vector3d>> link_velocity;
      const double angles[2] = {0.4, -2.1};
      for (double angle : angles) {
        Eigen::VectorXd q(links + 2);
        q << 0.5, -1.0, angle, phi;
        const Eigen::VectorXd qdot = ref::world_velocity(links, r, q, tau, drag);
        const Eigen::Vector2d body = rotation(-angle) * qdot.head(2);
        EXPECT_NEAR(body[0], g[bv], 1e-12 * (1 + std::abs(g[bv])));
        EXPECT_NEAR(body[1], g[bv + 1], 1e-12 * (1 + std::abs(g[bv + 1])));
        EXPECT_NEAR(qdot[2], g[bv + 2], 1e-12 * (1 + std::abs(g[bv + 2])));
        EXPECT_LE((qdot.tail(links - 1) - model->rhs(t, phi, p)).norm(), 1e-12 * (1 + qdot.norm()));
        const auto jac = ref::link_jacobians(links, r, q);
        link_velocity.emplace_back();
        for (const auto& J : jac) link_velocity.back().push_back(J * qdot);
      }
      for (int i = 0; i < links; ++i) {
        const Eigen::Vector3d& a = link_velocity[0][i];
        const Eigen::Vector3d& b = link_velocity[1][i];
        EXPECT_LE((rotation(angles[1] - angles[0]) * a.head<2>() - b.head<2>()).norm(), 1e-12 * (1 + a.norm()));
        EXPECT_NEAR(a[2], b[2], 1e-12 * (1 + std::abs(a[2])));
      }
    }
  }
}

// Every link's world trajectory is the same whichever link carries the body frame.
TEST(NLinkModel, ReferenceLinkChangesNothingPhysical) {
  const int links = 3;
  std::mt19937 rng(5);
  auto head_model = load_nlink(links, 1);
  const Eigen::VectorXd p = random_parameters(*head_model, rng);
  const Eigen::VectorXd phi0 = random_shape(links - 1, 1.0, rng);
  const double T = head_model->period(p);
  const Eigen::Vector3d head_pose0(0.3, -0.2, 0.4);
  // World centres and angles of all links along a path computed with reference link r (1-based).
  auto world_links = [&](int body_link, const Eigen::Vector3d& pose0) {
    auto model = load_nlink(links, body_link);
    nlink::NLinkSwimmer<> geometry(links, body_link);
    const Swim path = swim(*model, p, phi0, pose0, 0.0, 3 * T, 60);
    std::vector<Eigen::MatrixXd> out;  // per sample: 3 x links (x, y, angle)
    for (const auto& s : path.states) {
      std::vector<double> beta(links), centres(2 * links);
      geometry.body_frame_links(s.data(), beta.data(), centres.data());
      Eigen::MatrixXd world(3, links);
      for (int i = 0; i < links; ++i) {
        world.col(i).head<2>() = s.segment<2>(links - 1) + rotation(s[links + 1]) * Eigen::Vector2d(centres[2 * i], centres[2 * i + 1]);
        world(2, i) = s[links + 1] + beta[i];
      }
      out.push_back(world);
    }
    return out;
  };
  // The middle link's initial pose from the head's, by the reference chain walk.
  Eigen::VectorXd q(links + 2);
  q << head_pose0, phi0;
  const auto poses = ref::link_poses<double>(links, 0, q.data());
  const auto from_head = world_links(1, head_pose0);
  const auto from_middle = world_links(2, Eigen::Vector3d(poses[1].x, poses[1].y, poses[1].angle));
  const auto from_tail = world_links(3, Eigen::Vector3d(poses[2].x, poses[2].y, poses[2].angle));
  ASSERT_EQ(from_head.size(), from_middle.size());
  double travelled = (from_head.back() - from_head.front()).topRows(2).norm();
  EXPECT_GT(travelled, 1e-3);  // the swimmer moves, so the comparison means something
  for (size_t s = 0; s < from_head.size(); ++s) {
    EXPECT_LE((from_head[s] - from_middle[s]).cwiseAbs().maxCoeff(), 1e-8) << "sample " << s;
    EXPECT_LE((from_head[s] - from_tail[s]).cwiseAbs().maxCoeff(), 1e-8) << "sample " << s;
  }
}

// Analytic Jacobians against central differences: |J - J_fd|_max <= 1e-6 max(1, |J|_max).
TEST(NLinkModel, ExactJacobiansMatchCentralDifferences) {
  std::mt19937 rng(3);
  for (int links : {2, 3, 6}) {
    for (int body_link : {0, 1, links}) {
      auto model = load_nlink(links, body_link);
      const int n = model->state_dimension(), np = model->parameter_count();
      for (int trial = 0; trial < 4; ++trial) {
        SCOPED_TRACE("links " + std::to_string(links) + ", body link " + std::to_string(body_link));
        const Eigen::VectorXd p = random_parameters(*model, rng);
        const Eigen::VectorXd z = random_shape(n, 1.5, rng);
        const double t = 0.77 * trial + 0.1, h = 1e-5;
        const Eigen::MatrixXd J = model->jacobian_state(t, z, p);
        const Eigen::MatrixXd Jp = model->jacobian_parameters(t, z, p);
        Eigen::VectorXd Jt(n);
        model->jacobian_time(t, z.data(), p.data(), Jt.data());
        Eigen::MatrixXd fd(n, n), fdp(n, np);
        for (int k = 0; k < n; ++k) {
          Eigen::VectorXd dz = Eigen::VectorXd::Zero(n);
          dz[k] = h;
          fd.col(k) = (model->rhs(t, z + dz, p) - model->rhs(t, z - dz, p)) / (2 * h);
        }
        for (int k = 0; k < np; ++k) {
          Eigen::VectorXd dp = Eigen::VectorXd::Zero(np);
          dp[k] = h;
          fdp.col(k) = (model->rhs(t, z, p + dp) - model->rhs(t, z, p - dp)) / (2 * h);
        }
        const Eigen::VectorXd fdt = (model->rhs(t + h, z, p) - model->rhs(t - h, z, p)) / (2 * h);
        EXPECT_LE((J - fd).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, J.cwiseAbs().maxCoeff()));
        EXPECT_LE((Jp - fdp).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, Jp.cwiseAbs().maxCoeff()));
        EXPECT_LE((Jt - fdt).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, Jt.cwiseAbs().maxCoeff()));
      }
    }
  }
}

// phi -> -phi with the forcing half a period later is the mirror image: y -> -y, theta -> -theta.
TEST(NLinkModel, MirrorSymmetry) {
  std::mt19937 rng(13);
  for (int links : {3, 6}) {
    auto model = load_nlink(links);
    const int n = links - 1;
    const Eigen::VectorXd p = random_parameters(*model, rng);
    const Eigen::VectorXd phi0 = random_shape(n, 1.0, rng);
    const double T = model->period(p);
    const Swim a = swim(*model, p, phi0, Eigen::Vector3d(0.2, 0.5, 0.3), 0.0, 2 * T, 40);
    const Swim b = swim(*model, p, -phi0, Eigen::Vector3d(0.2, -0.5, -0.3), T / 2, T / 2 + 2 * T, 40);
    double largest_move = 0.0;
    for (size_t s = 0; s < a.states.size(); ++s) {
      const Eigen::VectorXd& za = a.states[s];
      const Eigen::VectorXd& zb = b.states[s];
      EXPECT_LE((za.head(n) + zb.head(n)).cwiseAbs().maxCoeff(), 1e-9) << "sample " << s;
      EXPECT_NEAR(za[n], zb[n], 1e-9);
      EXPECT_NEAR(za[n + 1], -zb[n + 1], 1e-9);
      EXPECT_NEAR(za[n + 2], -zb[n + 2], 1e-9);
      largest_move = std::max(largest_move, std::hypot(za[n] - 0.2, za[n + 1] - 0.5));
    }
    EXPECT_GT(largest_move, 1e-3);  // it moved, so the comparison means something
  }
}

// The input power tau . phidot equals the viscous dissipation sum over links (and xi^T R xi).
TEST(NLinkModel, InputPowerEqualsDissipation) {
  std::mt19937 rng(17);
  for (int links : {2, 3, 6, 10}) {
    auto model = load_nlink(links);
    const int r = nlink::resolve_body_link(links, 0) - 1;
    const int power = model->observable_index("input_power");
    nlink::NLinkSwimmer<> swimmer(links, 0);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd p = random_parameters(*model, rng);
      const Eigen::VectorXd phi = random_shape(links - 1, 1.5, rng);
      const double t = 0.9 * trial, drag = p[model->parameter_index("drag_ratio")];
      const double input = model->observables(t, phi, p)[power];
      const Eigen::VectorXd xi = swimmer.generalized_velocity(t, phi.data(), p.data());
      const double quadratic = xi.dot(swimmer.resistance(phi.data(), drag) * xi);
      Eigen::VectorXd q(links + 2);
      q << 0.0, 0.0, 0.7, phi;
      const Eigen::VectorXd tau = torques(links - 1, t, phi, p);
      const double dissipated = ref::dissipation(links, r, q, ref::world_velocity(links, r, q, tau, drag), drag);
      EXPECT_GT(input, 0.0);
      EXPECT_NEAR(input, quadratic, 1e-12 * input);
      EXPECT_NEAR(input, dissipated, 1e-11 * input);
    }
  }
}

// Case 4 (paper eq. case 4): the unstable symmetric orbit passes through phi(0) ~ (-1.154, 0.048).
// This fixes the chain convention phi_i = theta_{i+1} - theta_i; measuring phi_1 from the
// middle link instead (phi_1' = -phi_1, torque -tau_1) gives the same |phi| with phi_2(0) < 0.
TEST(NLinkModel, Case4UnstableSymmetricOrbitPoint) {
  auto model = load_nlink(3);
  Eigen::VectorXd p = model->default_parameters();
  set(*model, p, "omega", 2.0);
  set(*model, p, "A_1", 0.5);
  set(*model, p, "A_2", 0.0);
  set(*model, p, "k_1", 0.01);
  set(*model, p, "k_2", 1.0);
  const SymmetricOrbit orbit = symmetric_orbit(*model, p, Eigen::VectorXd::Zero(2));
  EXPECT_NEAR(orbit.initial_state[0], -1.154, 0.01);
  EXPECT_NEAR(orbit.initial_state[1], 0.048, 0.005);
  // Unstable: a full-period multiplier (square of an eigenvalue of M_h) outside the unit circle.
  const Eigen::VectorXcd half_multipliers = orbit.half_monodromy.eigenvalues();
  EXPECT_GT(half_multipliers.cwiseAbs().maxCoeff(), 1.0 + 1e-3);

  // The other convention's swimmer is this one with A_1 -> -A_1, read as (-phi_1, phi_2):
  // same phi_1(0), opposite phi_2(0), so the case-4 point tells the two apart.
  Eigen::VectorXd middle_convention = p;
  set(*model, middle_convention, "A_1", -0.5);
  const SymmetricOrbit other = symmetric_orbit(*model, middle_convention, Eigen::VectorXd::Zero(2));
  EXPECT_NEAR(-other.initial_state[0], -1.154, 0.01);
  EXPECT_NEAR(other.initial_state[1], -0.048, 0.005);
}

// Case 1: phi_1 lags phi_2 and the swimmer moves towards joint 2, d < 0 (paper section 4).
// The direction of motion is physics (from the chain convention); its sign d < 0 fixes the
// axis convention t_i -> head (kAxisSign = -1).
TEST(NLinkModel, Case1SwimsTowardsJoint2WithNegativeD) {
  auto model = load_nlink(3);
  Eigen::VectorXd p = model->default_parameters();
  set(*model, p, "omega", 1.0);
  set(*model, p, "A_1", 0.5);
  set(*model, p, "A_2", 0.5);
  set(*model, p, "k_1", 1.0);
  set(*model, p, "k_2", 1.0);
  set(*model, p, "gamma_2", kPi / 2);  // tau_2 = A_2 cos(omega t) - k_2 phi_2
  const SymmetricOrbit orbit = symmetric_orbit(*model, p, Eigen::VectorXd::Zero(2));
  const PeriodDisplacement swim_period = displacement_over_period(*model, p, orbit.initial_state);
  EXPECT_LT(swim_period.d, -1e-3);
  EXPECT_NEAR(swim_period.delta_theta, 0.0, 1e-9);  // a symmetric orbit swims straight
  // Towards joint 2: along the body axis from the head link's centre to the tail link's
  // (the straight shape), which is the direction from joint 1 to joint 2.
  nlink::NLinkSwimmer<> geometry(3, 0);
  std::vector<double> beta(3), centres(6);
  const double straight[2] = {0.0, 0.0};
  geometry.body_frame_links(straight, beta.data(), centres.data());
  const double head_to_tail_x = centres[4] - centres[0];
  EXPECT_GT(swim_period.d * head_to_tail_x, 0.0);
}

// Scallop theorem: two links have one shape variable, so a periodic stroke is reciprocal and
// the swimmer returns to where it started: d = 0 up to integration error.
TEST(NLinkModel, TwoLinkSwimmerDoesNotSwim) {
  auto model = load_nlink(2);
  Eigen::VectorXd p = model->default_parameters();
  set(*model, p, "A_1", 1.0);
  set(*model, p, "k_1", 0.5);
  set(*model, p, "gamma_1", 0.3);
  const SymmetricOrbit orbit = symmetric_orbit(*model, p, Eigen::VectorXd::Zero(1));
  const PeriodDisplacement swim_period = displacement_over_period(*model, p, orbit.initial_state);
  EXPECT_GT(swim_period.excursion, 1e-2);
  EXPECT_LE(std::abs(swim_period.d), 1e-9 * swim_period.excursion);
  EXPECT_LE(std::abs(swim_period.delta_theta), 1e-9);
}

// The plugin's bound on links (nlink_plugin.cpp, kMaxLinks = 128, docs/model.md): a chain at
// the bound loads with its reference link and free joint at theirs and evaluates; one link
// more is refused with an error naming the option and the range.
TEST(NLinkModel, LoadsChainsUpToItsBoundAndRefusesLonger) {
  auto library = PluginLoader({SWIMCONT_BUILD_PLUGIN_DIR}).open("nlink");
  auto model = PluginLoader::instantiate(library, {{"links", 128}, {"body_link", 128}, {"free_joint", 127}});
  ASSERT_EQ(model->state_dimension(), 127);
  Eigen::VectorXd p = model->default_parameters();
  set(*model, p, "A_1", 1.0);
  const Eigen::VectorXd z = Eigen::VectorXd::LinSpaced(127, -0.3, 0.3);
  Eigen::VectorXd f(127);
  model->rhs(0.4, z.data(), p.data(), f.data());
  EXPECT_TRUE(f.allFinite());
  EXPECT_GT(f.norm(), 0.0);
  try {
    PluginLoader::instantiate(library, {{"links", 129}});
    ADD_FAILURE() << "129 links accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("option 'links' = 129 is outside [2, 128]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swimcont

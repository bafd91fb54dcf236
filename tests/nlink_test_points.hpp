// Random evaluation points of the N-link swimmer for its tests (nlink_long_chain_test.cpp,
// nlink_small_chain_test.cpp): a state and parameters with every joint forced and the phases and
// stiffnesses varied, within half-widths each test chooses.
#pragma once

#include "models/nlink/nlink_chain.hpp"

#include <Eigen/Core>

#include <random>

namespace swimcont_test {

struct NLinkPoint {
  double t;
  Eigen::VectorXd z, p;
};

// Half-widths of the uniform spreads: t in [-t, t], omega in 1.3 +- omega, drag_ratio in
// 2 +- drag_ratio, psi in [-psi, psi], each phi_j in [-shape, shape].
struct PointSpread {
  double t, omega, drag_ratio, psi, shape;
};

inline NLinkPoint random_point(int links, std::mt19937& rng, const PointSpread& spread) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const swimcont::nlink::ParameterLayout at{links - 1};
  NLinkPoint x{spread.t * unit(rng), Eigen::VectorXd(links - 1), Eigen::VectorXd::Zero(at.count())};
  x.p[at.omega] = 1.3 + spread.omega * unit(rng);
  x.p[at.drag_ratio] = 2.0 + spread.drag_ratio * unit(rng);
  x.p[at.psi] = spread.psi * unit(rng);
  for (int j = 0; j < links - 1; ++j) {
    x.z[j] = spread.shape * unit(rng);
    x.p[at.amplitude(j)] = unit(rng);
    x.p[at.stiffness(j)] = 1.0 + 0.5 * unit(rng);
    x.p[at.phase(j)] = 3.0 * unit(rng);
  }
  return x;
}

}  // namespace swimcont_test

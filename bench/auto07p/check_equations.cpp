// Checks that bench/auto07p/case4.f90 is the swimmer of models/nlink: its FUNC against
// NLinkSwimmer<3> (docs/model.md) at random states, parameters and times: f, df/dphi, df/dp
// (A_i, k_i, drag ratio) and df/dt (through the oscillator state x = sin(omega t)). Built and
// run by compare.py before the timing (not part of the test suite):
//   gfortran -c case4.f90 && g++ -std=c++20 -I models/nlink -I /usr/include/eigen3 \
//       check_equations.cpp case4.o -lgfortran && ./a.out
// Prints the largest difference relative to max(1, |value|); exit status 1 above 1e-12.
#include "nlink_swimmer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

extern "C" void func_(const int* ndim, const double* u, const int* icp, const double* par, const int* ijac, double* f,
                      double* dfdu, double* dfdp);

int main() {
  swimcont::nlink::NLinkSwimmer<3> swimmer(3, 0);
  std::mt19937 generator(20261216);
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  double worst = 0.0;
  auto compare = [&](double fortran, double reference) {
    worst = std::max(worst, std::abs(fortran - reference) / std::max(1.0, std::abs(reference)));
  };
  for (int trial = 0; trial < 200; ++trial) {
    const double omega = 0.05 + std::abs(uniform(generator)) * 5, t = 10 * uniform(generator);
    const double a1 = uniform(generator), a2 = uniform(generator), k1 = std::abs(uniform(generator)),
                 k2 = std::abs(uniform(generator)), cn = 1.0 + std::abs(uniform(generator));
    const double phi[2] = {2 * uniform(generator), 2 * uniform(generator)};
    // swimcont's parameter order: omega, drag_ratio, psi, A_1, A_2, k_1, k_2, gamma_1, gamma_2.
    const double p[9] = {omega, cn, 0.0, a1, a2, k1, k2, 0.0, 0.0};
    double f[2], fz[4], fp[18], ft[2];
    swimmer.evaluate(t, phi, p, f, fz, -1, fp, ft);

    const int ndim = 4, icp[2] = {1, 11}, ijac = 2;
    const double x = std::sin(omega * t), y = std::cos(omega * t);
    const double u[4] = {phi[0], phi[1], x, y};
    double par[36] = {omega, a1, a2, k1, k2, cn};
    double F[4], DU[16], DP[4 * 36];
    func_(&ndim, u, icp, par, &ijac, F, DU, DP);
    for (int i = 0; i < 2; ++i) {
      compare(F[i], f[i]);
      for (int k = 0; k < 2; ++k) compare(DU[i + 4 * k], fz[i + 2 * k]);
      compare(DU[i + 4 * 2] * omega * y, ft[i]);  // df/dt = df/dx dx/dt
      compare(DP[i + 4 * 1], fp[i + 2 * 3]);      // A_1
      compare(DP[i + 4 * 2], fp[i + 2 * 4]);      // A_2
      compare(DP[i + 4 * 3], fp[i + 2 * 5]);      // k_1
      compare(DP[i + 4 * 4], fp[i + 2 * 6]);      // k_2
      compare(DP[i + 4 * 5], fp[i + 2 * 1]);      // drag ratio
    }
    // The oscillator on its cycle: x' = omega y, y' = -omega x.
    compare(F[2], omega * y);
    compare(F[3], -omega * x);
  }
  std::printf("case4.f90 against NLinkSwimmer<3>, 200 random points: largest relative difference %.2e\n", worst);
  return worst <= 1e-12 ? 0 : 1;
}

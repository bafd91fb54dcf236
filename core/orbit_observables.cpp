#include "core/orbit_observables.hpp"

#include "core/errors.hpp"
#include "core/thread_pool.hpp"

#include <cmath>
#include <algorithm>
#include <complex>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

namespace swimcont {

double OrbitMeasures::get(std::string_view name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return values[i];
  throw Error("unknown orbit measure '" + std::string(name) + "'");
}

bool OrbitMeasures::has(std::string_view name) const {
  for (const auto& n : names)
    if (n == name) return true;
  return false;
}

// mean_<observable>, or observable_mean_<observable> when a state already owns mean_<name>
// (as periods.csv of `simulate` names it).
static std::string observable_mean_name(const Model& model, int i) {
  const std::string name = model.observables()[i].name;
  for (const auto& s : model.state_names())
    if (s == name) return "observable_mean_" + name;
  return "mean_" + name;
}

std::vector<std::string> orbit_measure_names(const Model& model) {
  std::vector<std::string> names{"period"};
  const bool locomotion = model.body_velocity_observable() >= 0;
  if (locomotion)
    for (const char* n : {"d", "V_bar", "theta_bar", "delta_theta", "kappa"}) names.emplace_back(n);
  for (const auto& s : model.state_names()) names.push_back("mean_" + s);
  for (const auto& s : model.state_names()) names.push_back("amplitude_" + s);
  if (model.state_dimension() >= 2) names.emplace_back("phase_difference");
  for (int i = 0; i < model.observable_count(); ++i) {
    const int b = model.body_velocity_observable();
    if (locomotion && i >= b && i < b + 3) continue;
    names.push_back(observable_mean_name(model, i));
  }
  return names;
}

namespace {

// Coefficients a(c, m) = integral_0^{sigma_c} l_m(sigma) d sigma of the Lagrange basis on the
// Gauss points: the Butcher matrix of the Gauss-Legendre method, used to integrate a
// quadrature along the orbit at the collocation points.
Eigen::MatrixXd gauss_integration_matrix(const Eigen::VectorXd& gauss, const Eigen::VectorXd& weights) {
  const int m = static_cast<int>(gauss.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, m);
  for (int c = 0; c < m; ++c)
    for (int q = 0; q < m; ++q) {
      const double x = gauss[c] * gauss[q];  // quadrature node of [0, sigma_c]
      for (int k = 0; k < m; ++k) {
        double l = 1.0;
        for (int r = 0; r < m; ++r)
          if (r != k) l *= (x - gauss[r]) / (gauss[k] - gauss[r]);
        a(c, k) += gauss[c] * weights[q] * l;
      }
    }
  return a;
}

constexpr int kMaxNodes = 8;  // ncol + 1 for the largest NCOL (7)

// Node l of interval j of the span, in place; the right end of the last interval is `end`,
// B z(0) + c (a rotating orbit's states are measured on its continuous lift over one lap).
const double* node_of(const CollocationSystem& system, const Eigen::VectorXd& u, int j, int l,
                      const Eigen::VectorXd& end) {
  const int n = system.state_dimension(), ncol = system.mesh().ncol(), ntst = system.mesh().ntst();
  if (l < ncol) return u.data() + n * (j * ncol + l);
  return j + 1 < ntst ? u.data() + n * (j + 1) * ncol : end.data();
}

// The derivative and second derivative in sigma of sum_l c_l L_l(sigma), L_l the Lagrange
// polynomial of node x_l: each L_l a product of the linear factors (sigma - x_m) / (x_l - x_m),
// differentiated by the product rule (O(ncol^2), no allocation).
void derivatives(const Eigen::VectorXd& x, const double* c, double sigma, double& first, double& second) {
  const int nodes = static_cast<int>(x.size());
  first = second = 0.0;
  for (int l = 0; l < nodes; ++l) {
    double v = 1.0, d = 0.0, dd = 0.0;
    for (int m = 0; m < nodes; ++m) {
      if (m == l) continue;
      const double a = 1.0 / (x[l] - x[m]), f = (sigma - x[m]) * a;
      dd = dd * f + 2.0 * d * a;
      d = d * f + v * a;
      v *= f;
    }
    first += c[l] * d;
    second += c[l] * dd;
  }
}

// A zero of the polynomial's derivative in [a, b], where it changes sign (da its value at a):
// Newton safeguarded by the bracket (bisection when a step leaves it or does not
// halve the last but one). Stops when the value at the root cannot move by more than rounding
// (|p''| step^2 / 2 <= eps * scale, scale the nodes' size: at an extremum the value is flat in
// sigma), or when the bracket is as narrow as the rounding of sigma.
double derivative_zero(const Eigen::VectorXd& x, const double* c, double scale, double a, double b, double da) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  double sigma = 0.5 * (a + b), step = b - a, step_before = step;
  for (int it = 0; it < 60 && b - a > 4.0 * eps; ++it) {
    double d = 0.0, dd = 0.0;
    derivatives(x, c, sigma, d, dd);
    if (d == 0.0) break;
    if ((d > 0) == (da > 0)) a = sigma, da = d;
    else b = sigma;
    double next = sigma - d / dd;
    if (!(next > a && next < b) || std::abs(next - sigma) > 0.5 * std::abs(step_before)) next = 0.5 * (a + b);
    step_before = step;
    step = next - sigma;
    sigma = next;
    if (0.5 * std::abs(dd) * step * step <= eps * scale) break;
  }
  return sigma;
}

}  // namespace

// Range of each component over the full period (a half-period orbit extended by its symmetry,
// so the intervals g = ntst..2 ntst - 1 are S times the first ntst): the piecewise polynomial
// sampled at 2 ncol + 1 equally spaced points of each interval, then the extremum beside each
// best sample (within one sample spacing, in the same or the neighbouring interval, across
// s = 0 when the component is periodic, not winding) by a zero of its derivative.
void orbit_state_range(const CollocationSystem& system, const Eigen::VectorXd& u, Eigen::VectorXd& lo,
                       Eigen::VectorXd& hi) {
  const CollocationMesh& mesh = system.mesh();
  const int n = system.state_dimension(), ncol = mesh.ncol(), ntst = mesh.ntst();
  const int samples = 2 * ncol;
  const bool half = system.symmetry() == OrbitSymmetry::half_period;
  const int intervals = (half ? 2 : 1) * ntst;
  const Eigen::VectorXd sign = half ? *system.model().symmetry_sign() : Eigen::VectorXd::Ones(n);
  const Eigen::VectorXd& offset = system.boundary_offset();
  const Eigen::VectorXd& x = mesh.nodes();
  // at_sample(l, k): node l's Lagrange polynomial at sigma = k / samples.
  Eigen::MatrixXd at_sample(ncol + 1, samples + 1);
  for (int k = 0; k <= samples; ++k) mesh.basis(static_cast<double>(k) / samples, at_sample.col(k).data());
  const Eigen::VectorXd end = sign.cwiseProduct(u.head(n)) + offset;
  auto node = [&](int j, int l) { return node_of(system, u, j, l, end); };
  // Interval g of the full period: interval g mod ntst of the span, times S beyond it.
  auto image_sign = [&](int g, int i) { return g >= ntst ? sign[i] : 1.0; };
  struct Sample {
    double value;
    int g, k;
  };
  std::vector<Sample> low(n, {std::numeric_limits<double>::infinity(), 0, 0});
  std::vector<Sample> high(n, {-std::numeric_limits<double>::infinity(), 0, 0});
  // values(i, k): component i at sample k of interval j of the span, S times it on the image.
  Eigen::MatrixXd values(n, samples + 1);
  for (int j = 0; j < ntst; ++j) {
    const double* z[kMaxNodes];
    for (int l = 0; l <= ncol; ++l) z[l] = node(j, l);
    for (int k = 0; k <= samples; ++k) {
      const double* w = at_sample.col(k).data();
      for (int i = 0; i < n; ++i) {
        double sum = 0.0;
        for (int l = 0; l <= ncol; ++l) sum += w[l] * z[l][i];
        values(i, k) = sum;
      }
    }
    for (int g = j; g < intervals; g += ntst) {
      // k = samples is the next interval's k = 0, except at the end of the period.
      const int last = g + 1 < intervals ? samples - 1 : samples;
      for (int i = 0; i < n; ++i) {
        const double s_i = image_sign(g, i);
        Sample& lo_i = low[i];
        Sample& hi_i = high[i];
        for (int k = 0; k <= last; ++k) {
          const double value = s_i * values(i, k);
          if (value < lo_i.value) lo_i = {value, g, k};
          if (value > hi_i.value) hi_i = {value, g, k};
        }
      }
    }
  }
  // The extremum of component i in the sample spacing [k0, k0 + 1] of interval g, if its
  // derivative changes sign there; else the best sample.
  Eigen::VectorXd c(ncol + 1), b(ncol + 1);
  auto refine = [&](int i, const Sample& best, bool maximum) {
    const bool periodic = offset[i] == 0.0;
    double extremum = best.value;
    auto search = [&](int g, int k0) {
      for (int l = 0; l <= ncol; ++l) c[l] = image_sign(g, i) * node(g % ntst, l)[i];
      const double a = static_cast<double>(k0) / samples, e = static_cast<double>(k0 + 1) / samples;
      double da = 0.0, de = 0.0, unused = 0.0;
      derivatives(x, c.data(), a, da, unused);
      derivatives(x, c.data(), e, de, unused);
      if ((da > 0) == (de > 0)) return;
      const double sigma = derivative_zero(x, c.data(), c.cwiseAbs().maxCoeff(), a, e, da);
      mesh.basis(sigma, b.data());
      const double v = b.dot(c);
      extremum = maximum ? std::max(extremum, v) : std::min(extremum, v);
    };
    // Left of the sample, then right of it (k = samples is the end of a winding component:
    // a periodic one's end repeats s = 0, the sample kept).
    if (best.k > 0) search(best.g, best.k - 1);
    else if (best.g > 0) search(best.g - 1, samples - 1);
    else if (periodic) search(intervals - 1, samples - 1);
    if (best.k < samples) search(best.g, best.k);
    return extremum;
  };
  lo.resize(n);
  hi.resize(n);
  for (int i = 0; i < n; ++i) {
    lo[i] = refine(i, low[i], false);
    hi[i] = refine(i, high[i], true);
  }
}

OrbitMeasures measure_orbit(const CollocationSystem& system, const Eigen::VectorXd& u, const Eigen::VectorXd& p,
                            bool with_amplitudes) {
  const Model& model = system.model();
  const CollocationMesh& mesh = system.mesh();
  const int n = model.state_dimension();
  const int ng = model.observable_count();
  const int ncol = mesh.ncol();
  const double T = model.period(p);
  const bool half = system.symmetry() == OrbitSymmetry::half_period;
  const Eigen::VectorXd sign = half ? *model.symmetry_sign() : Eigen::VectorXd::Ones(n);
  const int b = model.body_velocity_observable();
  const bool locomotion = b >= 0;

  const Eigen::VectorXd& gauss = mesh.gauss_points();
  const Eigen::VectorXd& gw = mesh.gauss_weights();
  const Eigen::MatrixXd A = gauss_integration_matrix(gauss, gw);

  // Accumulators over the full period (both halves of a symmetric orbit).
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd obs_mean = Eigen::VectorXd::Zero(ng);
  Eigen::VectorXcd harmonic = Eigen::VectorXcd::Zero(n);
  // The pose angle starts from the orientation state when the model declares one (its body
  // orientation is then a state: docs/plugin-guide.md), else from 0 (docs/theory.md section 9).
  const int orientation = model.orientation_state();
  double theta = orientation >= 0 ? u[orientation] : 0.0, theta_integral = 0.0, x = 0.0, y = 0.0;
  const double theta_start = theta;
  Eigen::VectorXd rate(ncol);
  const Eigen::MatrixXd& basis = mesh.basis_at_gauss();  // (gauss point, node)
  const int halves = half ? 2 : 1;
  const int ntst = mesh.ntst();
  const std::shared_ptr<const IntervalExecutor> parallel = system.executor();
  // Runs body(worker's model, first interval, end) over the intervals hj = h ntst + j of both
  // halves, in parallel on the system's executor (each worker with its own model instance).
  auto for_intervals = [&](const auto& body) {
    if (parallel)
      parallel->for_chunks(halves * ntst, [&](int worker, int begin, int stop) { body(parallel->model(worker), begin, stop); });
    else
      body(model, 0, halves * ntst);
  };
  // Collocation point q = (h ntst + j) ncol + c is at s = mesh point j + width gauss c, plus 1/2
  // on the second half.
  auto point_s = [&](int hj, int c) { return mesh.points()[hj % ntst] + mesh.width(hj % ntst) * gauss[c] + 0.5 * (hj / ntst); };
  // Everything per collocation point that does not depend on the points before it (the orbit, the
  // observables, the first harmonic's e^{-2 pi i s}) is computed in parallel; the sums are then
  // taken in the order of the points, so that they are the same with any thread count.
  const int points = halves * ntst * ncol;
  Eigen::MatrixXd z_at(n, points), g_at(ng, points);
  std::vector<std::complex<double>> phase(points);
  const Eigen::VectorXd end = sign.cwiseProduct(u.head(n)) + system.boundary_offset();
  for_intervals([&](const Model& worker_model, int begin, int stop) {
    const double* nodes[kMaxNodes];
    for (int hj = begin; hj < stop; ++hj) {
      const int h = hj / ntst, j = hj % ntst;
      for (int l = 0; l <= ncol; ++l) nodes[l] = node_of(system, u, j, l, end);
      for (int c = 0; c < ncol; ++c) {
        const int q = hj * ncol + c;
        double* z = z_at.col(q).data();
        for (int i = 0; i < n; ++i) z[i] = 0.0;
        for (int l = 0; l <= ncol; ++l) {
          const double w = basis(c, l);
          for (int i = 0; i < n; ++i) z[i] += w * nodes[l][i];
        }
        if (h == 1)
          for (int i = 0; i < n; ++i) z[i] = sign[i] * z[i];
        const double s = point_s(hj, c);
        worker_model.observables(T * s, z, p.data(), g_at.col(q).data());
        phase[q] = std::polar(1.0, -2.0 * std::numbers::pi * s);
      }
    }
  });
  // theta at the Gauss points (Gauss collocation of theta' = T omega_b): a running sum.
  std::vector<double> theta_at(locomotion ? points : 0);
  for (int hj = 0; hj < halves * ntst; ++hj) {
    const double width = mesh.width(hj % ntst);
    for (int c = 0; c < ncol; ++c) {
      const int q = hj * ncol + c;
      const double w = width * gw[c];
      for (int i = 0; i < n; ++i) {
        mean[i] += w * z_at(i, q);
        const double a = w * z_at(i, q);
        harmonic[i] += std::complex<double>(a * phase[q].real(), a * phase[q].imag());
      }
      obs_mean += w * g_at.col(q);
      if (locomotion) rate[c] = g_at(b + 2, q);
    }
    if (!locomotion) continue;
    for (int c = 0; c < ncol; ++c) {
      theta_at[hj * ncol + c] = theta + width * T * A.row(c).dot(rate);
      theta_integral += width * gw[c] * theta_at[hj * ncol + c];
    }
    theta += width * T * gw.dot(rate);
  }
  if (locomotion) {
    // The displacement: the body velocity turned by theta, in parallel, then summed in order.
    std::vector<double> dx(points), dy(points);
    for_intervals([&](const Model&, int begin, int stop) {
      for (int hj = begin; hj < stop; ++hj) {
        const double width = mesh.width(hj % ntst);
        for (int c = 0; c < ncol; ++c) {
          const int q = hj * ncol + c;
          const double ct = std::cos(theta_at[q]), st = std::sin(theta_at[q]);
          const double vx = g_at(b, q), vy = g_at(b + 1, q);
          dx[q] = width * T * gw[c] * (ct * vx - st * vy);
          dy[q] = width * T * gw[c] * (st * vx + ct * vy);
        }
      }
    });
    for (int q = 0; q < points; ++q) {
      x += dx[q];
      y += dy[q];
    }
  }

  OrbitMeasures out;
  out.mean_state = mean;
  if (with_amplitudes) {
    Eigen::VectorXd lo, hi;
    orbit_state_range(system, u, lo, hi);
    out.amplitude_state = 0.5 * (hi - lo);
  } else {
    out.amplitude_state = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
  }
  out.has_locomotion = locomotion;
  auto add = [&](std::string name, double value) {
    out.names.push_back(std::move(name));
    out.values.push_back(value);
  };
  add("period", T);
  if (locomotion) {
    // Paper section 4: theta_bar is the period mean of theta, d = Delta r . (cos, sin)(theta_bar).
    const double theta_bar = theta_integral;
    const double d = x * std::cos(theta_bar) + y * std::sin(theta_bar);
    add("d", d);
    add("V_bar", d / T);
    add("theta_bar", theta_bar);
    add("delta_theta", theta - theta_start);
    add("kappa", (theta - theta_start) / d);
  }
  for (int i = 0; i < n; ++i) add("mean_" + model.state_names()[i], mean[i]);
  for (int i = 0; i < n; ++i) add("amplitude_" + model.state_names()[i], out.amplitude_state[i]);
  if (n >= 2) {
    // Lag of the first state's first harmonic behind the second's, in [0, 2 pi).
    double lag = std::arg(harmonic[1]) - std::arg(harmonic[0]);
    lag = std::fmod(lag, 2.0 * std::numbers::pi);
    if (lag < 0) lag += 2.0 * std::numbers::pi;
    add("phase_difference", lag);
  }
  for (int i = 0; i < ng; ++i) {
    if (locomotion && i >= b && i < b + 3) continue;
    add(observable_mean_name(model, i), obs_mean[i]);
  }
  return out;
}

}  // namespace swimcont

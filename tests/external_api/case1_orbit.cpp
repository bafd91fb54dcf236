// Paper case 1 (section 3) through the installed library API alone: Purcell's three-link
// swimmer with A_1 = A_2 = 0.5, k_1 = k_2 = 1, omega = 1, gamma_2 = pi/2 (examples/
// case1_simulate.yaml), its periodic orbit by collocation from a simulated transient, and the
// distance d it swims per period (docs/model.md). Prints "d = <value>" (17 digits), or the
// reason it could not, with exit status 1.
#include <swimcont/swimcont.hpp>

#include <cstdio>
#include <numbers>

int main() {
  try {
    const swimcont::LoadedModel m = swimcont::load_model(
        {.plugin = "nlink",
         .options = {{"links", 3}},
         .parameters = {{"omega", 1.0}, {"A_1", 0.5}, {"A_2", 0.5}, {"k_1", 1.0}, {"k_2", 1.0},
                        {"gamma_2", std::numbers::pi / 2}}});
    swimcont::OrbitSettings settings;
    settings.initial_state = Eigen::Vector2d(2.0, 0.0);
    const swimcont::OrbitSolution s = swimcont::solve_orbit(*m.model, m.parameters, settings);
    if (!s.converged()) {
      std::fprintf(stderr, "no orbit (%s): %s\n", swimcont::to_string(s.status), s.message.c_str());
      return 1;
    }
    std::printf("d = %.17g\n", swimcont::measures_of(s.orbit).get("d"));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

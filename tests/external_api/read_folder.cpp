// An output folder of `swimcont continue` read through the installed output module alone
// (output/run_folder.hpp, output/orbit_files.hpp): the branches as the manifest lists them, the
// located pitchforks, and the orbit of the first user point, its measure d recomputed. Prints
// one line each ("branches = 4", "pitchfork = <omega>", "user d = <value> (file <value>)"), or
// the reason it could not, with exit status 1. Usage: read_folder FOLDER (the run's model: case 4).
#include "output/orbit_files.hpp"
#include "output/run_folder.hpp"

#include <swimcont/swimcont.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: read_folder FOLDER\n");
    return 1;
  }
  try {
    const swimcont::RunFolder run = swimcont::read_run_folder(argv[1]);
    std::printf("branches = %zu\n", run.manifest_branches.size());
    for (const swimcont::SpecialPointRecord& p : run.special_points)
      if (p.type == swimcont::SpecialPointType::pitchfork && p.formulation == swimcont::OrbitSymmetry::half_period)
        std::printf("pitchfork = %.17g\n", p.parameter);
    if (run.user_points.empty()) {
      std::fprintf(stderr, "the run has no user point\n");
      return 1;
    }
    const swimcont::LoadedModel m = swimcont::load_model(
        {.plugin = "nlink",
         .options = {{"links", 3}},
         .parameters = {{"omega", 2.0}, {"A_1", 0.5}, {"A_2", 0.0}, {"k_1", 0.01}, {"k_2", 1.0}}});
    const swimcont::SpecialPointRecord& user = run.user_points.front();
    const swimcont::Orbit orbit = swimcont::read_labelled_orbit(argv[1], user.label, *m.model, m.parameters);
    std::printf("user d = %.17g (file %.17g)\n", swimcont::measures_of(orbit).get("d"), user.entry.at("d").get<double>());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

// Steps one scene with the chosen scheme for a fixed number of steps, outside Simulation (no
// output file, no stability checks), and prints one JSON line: particle count, steps, wall
// time, particle-steps per second, pressure-solve iterations (ISPH) and the memory held by the
// run's data structures and the process's peak resident set. A benchmark tool for
// tests/bench/speed_accuracy.py and for profiling (perf record / valgrind --tool=callgrind);
// never run by ctest.
//   mitralsph_step_profile SCENE.json [--steps N] [--threads T]
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/schemes/isph_scheme.hpp"
#include "mitralsph/schemes/wcsph_scheme.hpp"
#include "mitralsph/sim/particle_builder.hpp"
#include "mitralsph/sim/time_step.hpp"
#include "mitralsph/sim/world.hpp"

using namespace mitralsph;

namespace {

// The peak resident set of this program's image (VmHWM; reset by exec). getrusage's
// ru_maxrss is not: it keeps the peak of the process before exec, so under a Python harness
// that forked us it read the interpreter's ~100 MB and the figure above the start came out 0.
double peakRssBytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return 1024.0 * std::atof(line.c_str() + 6);
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return 1024.0 * static_cast<double>(u.ru_maxrss);
}

template <class V>
double bytes(const V& v) {
  return static_cast<double>(v.capacity() * sizeof(typename V::value_type));
}

double particleBytes(const ParticleSet& ps) {
  return bytes(ps.x) + bytes(ps.v) + bytes(ps.rho) + bytes(ps.p) + bytes(ps.m) + bytes(ps.kind) +
         bytes(ps.id) + bytes(ps.owner) + bytes(ps.image_sign) + bytes(ps.wall_normal) +
         bytes(ps.wall_depth) + bytes(ps.wall_velocity) + bytes(ps.body);
}

double neighbourBytes(const NeighborList& nl) {
  double found = 0;
  for (const auto& f : nl.found) found += bytes(f);
  return bytes(nl.offset) + bytes(nl.j) + bytes(nl.rij) + bytes(nl.W) + bytes(nl.F) + found;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENE.json [--steps N] [--threads T]\n", argv[0]);
    return 2;
  }
  long steps = 100;
  int threads = 1;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--steps") steps = std::atol(argv[i + 1]);
    if (a == "--threads") threads = std::atoi(argv[i + 1]);
  }
  omp_set_num_threads(threads);
  std::ifstream in(argv[1]);
  const Scene scene = loadScene(nlohmann::json::parse(in));
  const double rss0 = peakRssBytes();
  World w(scene, buildParticles(scene));
  if (scene.fluid)
    for (Index i = 0; i < w.ps.n_real; ++i)
      if (w.ps.kind[i] == Kind::fluid)
        w.ps.v[i] = scene.fluid->initial_velocity.at(w.ps.x[i], scene.domain);
  const bool wc = scene.method.scheme == Method::Scheme::wcsph;
  std::unique_ptr<IsphScheme> isph;
  std::unique_ptr<WcsphScheme> wcsph;
  if (wc)
    wcsph = std::make_unique<WcsphScheme>(w);
  else
    isph = std::make_unique<IsphScheme>(w);

  const long n0 = w.ps.n_real;
  long particle_steps = 0, iterations = 0, max_iterations = 0;
  double dt_sum = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long s = 0; s < steps; ++s) {
    Real dt = stableTimeStep(w).dt;
    if (wc) dt = std::min(dt, wcsph->acousticTimeStep(w));
    const long n = w.ps.n_real;
    const StepReport rep = wc ? wcsph->step(w, dt, false) : isph->step(w, dt, false);
    if (!rep.pressure.converged) {
      std::fprintf(stderr, "pressure solve failed at step %ld\n", s);
      return 1;
    }
    particle_steps += n;
    dt_sum += dt;
    iterations += rep.pressure.iterations;
    max_iterations = std::max<long>(max_iterations, rep.pressure.iterations);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double ps_b = particleBytes(w.ps), nl_b = neighbourBytes(w.nl);
  const double pr_b = isph ? static_cast<double>(isph->pressureSolver().memoryBytes()) : 0;
  const double sc_b = static_cast<double>(isph ? isph->scratchBytes() : wcsph->scratchBytes());
  const double rss = peakRssBytes();
  nlohmann::json out = {
      {"scheme", wc ? "wcsph" : "isph"},
      {"threads", threads},
      {"particles", n0},
      {"steps", steps},
      {"dt_mean", dt_sum / steps},
      {"sim_time", w.t},
      {"wall_s", wall},
      {"particle_steps_per_s", particle_steps / wall},
      {"pressure_iterations_mean", steps ? static_cast<double>(iterations) / steps : 0},
      {"pressure_iterations_max", max_iterations},
      {"sound_speed", wc ? wcsph->soundSpeed() : 0},
      {"neighbour_pairs", w.nl.pairs()},
      {"bytes",
       {{"particles", ps_b},
        {"neighbour_list", nl_b},
        {"pressure_matrix", pr_b},
        {"scheme_scratch", sc_b},
        {"per_particle_structures", (ps_b + nl_b + sc_b) / n0},
        {"peak_rss_above_start", rss - rss0},
        {"per_particle_peak_rss", (rss - rss0) / n0}}},
  };
  std::cout << out.dump() << "\n";
  return 0;
}

#pragma once
// The solver's one door: a Simulation is built from a scene, run (stepped, observed, stopped)
// and summarised. It knows no jobs, no HTTP, no database.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>

#include "mitralsph/scene/scene.hpp"
#include "mitralsph/sim/diagnosis.hpp"

namespace mitralsph {

struct RunOptions {
  std::filesystem::path output;       // the HDF5 result file (the .xmf goes beside it)
  int threads = 0;                    // OpenMP threads for this run; 0: leave as is
  std::filesystem::path checkpoint;   // empty: no checkpoints
  double checkpoint_interval_s = 60;  // wall-clock seconds between checkpoints
  // Velocity at t = 0 of fluid and elastic particles (default: rest), from the particle's body
  // index (-1 for fluid) and position; clamped solid particles stay at rest. Not applied on
  // resume. For initial conditions the scene format has no field for, such as the oscillating
  // plate's bending mode (tests/validation/oscillating_plate).
  std::function<Vec2(int body, const Vec2& x)> initial_velocity;
};

struct RunLimits {
  double wall_time_s = 0;  // 0: unlimited
};

struct Progress {
  Real sim_time = 0, end_time = 0;
  double fraction = 0;  // 0..1
  long step = 0;
  double steps_per_s = 0;
  double eta_s = 0;
  long particles = 0;
};

struct FrameInfo {
  int index = 0;
  Real time = 0;
  long step = 0;
};

struct RunSummary {
  enum class Outcome { finished, cancelled, diverged, wall_time_exceeded };
  Outcome outcome = Outcome::finished;
  std::optional<Diagnosis> diagnosis;  // when diverged
  long steps = 0;
  Real sim_time = 0;
  double wall_s = 0;
  long particles = 0;
  double particle_steps_per_s = 0;
};

// Receives what a run produces; called on the run's own thread, must not block for long.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void onProgress(const Progress&) {}
  virtual void onFrame(const FrameInfo&) {}
  virtual void onCheckpoint(const std::filesystem::path&) {}
};

struct SceneEstimate {
  long particles = 0;  // all real particles at t = 0
  long fluid_particles = 0;
  double memory_bytes = 0;  // estimated peak memory of a run
  Real h = 0;               // smoothing length
  Real dt_estimate = 0;     // first time step
  long steps_estimate = 0;  // steps to time.end at that step
};

class SimulationState;  // the evolving state, private to the solver

class Simulation {
 public:
  // Samples the scene on lattices. Throws SceneError for scenes the solver cannot run.
  Simulation(const Scene& scene, RunOptions options);
  // Resumes from a checkpoint written by an earlier run of the same scene; continues the
  // result file after its last frame before the checkpoint.
  static std::unique_ptr<Simulation> resume(const Scene& scene, RunOptions options);
  ~Simulation();

  // Runs to scene.time.end, or until stop is requested (then writes a checkpoint when
  // options.checkpoint is set and returns cancelled), the wall-time limit, or instability.
  RunSummary run(const RunLimits& limits, std::stop_token stop, RunObserver& observer);

  // Writes a restart point now (also done every checkpoint_interval_s during run()).
  void writeCheckpoint(const std::filesystem::path& path) const;

  Real time() const;
  long step() const;
  long particleCount() const;
  // Elastic bodies in a fluid, since t = 0: fluid particles that crossed a body's mid-surface
  // (boundaries/leaflet_guard.hpp; zero is the requirement), fluid particles the step had
  // left inside a body or behind it and put back on its face (method.no_penetration) and
  // solid sub-steps taken.
  long leafletCrossings() const;
  long leafletPutBack() const;
  long solidSubsteps() const;
  // Open sides: the largest |rho / rho0 - 1| of the fluid in their exchange layers since t = 0
  // (a run stops above StabilityLimits::max_exchange_density_error).
  Real exchangeDensityPeak() const;

 private:
  Simulation() = default;
  std::unique_ptr<SimulationState> state_;
  RunOptions options_;
  Scene scene_;
};

// Throws SceneError (pointer, rule "not_supported") for a valid scene that this solver version
// cannot run yet, e.g. an elastic body in a fluid before the coupling lands.
void checkRunnable(const Scene& scene);

// Particle counts and memory without running (for `mitralsph check` and submit-time caps).
SceneEstimate estimateScene(const Scene& scene);

}  // namespace mitralsph

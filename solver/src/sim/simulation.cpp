#include "mitralsph/sim/simulation.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>

#include "mitralsph/io/checkpoint_file.hpp"
#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/schemes/solid_scheme.hpp"
#include "mitralsph/schemes/solid_substepper.hpp"
#include "mitralsph/sim/frame_output.hpp"
#include "mitralsph/sim/stability_checks.hpp"
#include "mitralsph/sim/time_step.hpp"
#include "mitralsph/sim/world_checkpoint.hpp"
#include "simulation_state.hpp"

namespace mitralsph {

namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

void checkRunnable(const Scene& scene) {
  std::vector<SceneProblem> problems;
  bool any_elastic = false;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    if (scene.bodies[b].kind != Body::Kind::elastic) continue;
    any_elastic = true;
    const Body& body = scene.bodies[b];
    if (scene.fluid && body.material && body.material->poisson_ratio < 0.5)
      problems.push_back({"/bodies/" + std::to_string(b) + "/material/poisson_ratio",
                          "not_supported",
                          "an elastic body in a fluid must be incompressible (poisson_ratio "
                          "0.5, the paper's leaflet: its pressure comes from the fluid's "
                          "projection in ISPH, the equation of state in WCSPH); a compressible "
                          "solid in a fluid is not supported yet"});
    if (scene.fluid && body.material &&
        body.material->formulation == Material::Formulation::total_lagrangian)
      problems.push_back({"/bodies/" + std::to_string(b) + "/material/formulation", "not_supported",
                          "the total-Lagrangian solid runs in solid-only scenes (\"fluid\": "
                          "null) for now; an elastic body in a fluid uses \"formulation\": "
                          "\"updated_lagrangian\""});
  }
  for (std::size_t b = 0; b < scene.bodies.size() && !scene.fluid; ++b) {
    const Body& body = scene.bodies[b];
    if (body.kind == Body::Kind::elastic && body.material && body.material->poisson_ratio >= 0.5)
      problems.push_back({"/bodies/" + std::to_string(b) + "/material/poisson_ratio",
                          "not_supported",
                          "an incompressible solid (poisson_ratio 0.5) takes its pressure from "
                          "the fluid's projection, so it needs a fluid; in a solid-only scene "
                          "give a compressible material (poisson_ratio < 0.5, e.g. 0.49)"});
  }
  // WCSPH's default c0 = 10 U_ref takes U_ref from the speeds the scene declares, and past a
  // leaflet the flow is much faster than its inlet: with the paper's inlet (0.1 m/s, c0 = 1 m/s)
  // the fluid upstream of the leaflet compressed by 3.6% instead of moving it (no flow past it
  // at t = 0.06 s, test resolution). So with elastic bodies the scene names its c0.
  if (scene.fluid && any_elastic && scene.method.scheme == Method::Scheme::wcsph &&
      scene.method.sound_speed <= 0)
    problems.push_back(
        {"/method/sound_speed", "required",
         "the wcsph scheme with elastic bodies in the fluid needs an explicit sound speed c0 "
         "(m/s): the default 10 x the scene's declared speeds is too low for the flow past a "
         "body (the paper's leaflet: the fluid upstream compressed by 3.6% instead of moving "
         "it); 20-40 m/s ran the paper's case within 1.0-0.5 mm of ISPH's tip at t = 0.06 s"});
  if (!scene.fluid && !any_elastic)
    problems.push_back({"/fluid", "not_supported",
                        "a solid-only scene (\"fluid\": null) needs at least one elastic body"});
  if (!problems.empty()) throw SceneError(std::move(problems));
}

namespace {

Real frameTime(const Scene& s, int k) {
  return std::min(s.time.end, k * s.time.output_interval);
}

}  // namespace

Simulation::Simulation(const Scene& scene, RunOptions options)
    : options_(std::move(options)), scene_(scene) {
  checkRunnable(scene);
  state_ = std::make_unique<SimulationState>(scene, buildParticles(scene));
  if (scene.fluid && scene.fluid->initial_velocity.type != InitialVelocity::Type::rest) {
    World& w = state_->world;
    for (Index i = 0; i < w.ps.n_real; ++i)
      if (w.ps.kind[i] == Kind::fluid)
        w.ps.v[i] = scene.fluid->initial_velocity.at(w.ps.x[i], scene.domain);
  }
  if (options_.initial_velocity) {
    World& w = state_->world;
    for (Index i = 0; i < w.ps.n_real; ++i) {
      if (w.ps.kind[i] != Kind::fluid && w.ps.kind[i] != Kind::elastic) continue;
      const bool held = !w.solid.empty() && w.solid.clamped[i];
      w.ps.v[i] = held ? Vec2::Zero() : options_.initial_velocity(w.ps.body[i], w.ps.x[i]);
    }
  }
}

Simulation::~Simulation() = default;

std::unique_ptr<Simulation> Simulation::resume(const Scene& scene, RunOptions options) {
  auto sim = std::make_unique<Simulation>(scene, options);
  const CheckpointData cp = readCheckpointFile(options.checkpoint);
  restoreWorld(sim->state_->world, cp);
  sim->state_->next_frame = cp.meta.at("next_frame").get<int>();
  sim->state_->dt0 = cp.meta.at("dt0").get<Real>();
  sim->state_->writer =
      ResultWriter::reopen(options.output, sim->state_->next_frame, sim->state_->world.t);
  return sim;
}

void Simulation::writeCheckpoint(const std::filesystem::path& path) const {
  CheckpointData cp = snapshotWorld(state_->world);
  cp.meta["next_frame"] = state_->next_frame;
  cp.meta["dt0"] = state_->dt0;
  writeCheckpointFile(path, cp);
}

Real Simulation::time() const {
  return state_->world.t;
}
long Simulation::step() const {
  return state_->world.step;
}
long Simulation::particleCount() const {
  return state_->world.ps.n_real;
}
long Simulation::leafletCrossings() const {
  return state_->world.leaflet_crossings;
}
long Simulation::leafletPutBack() const {
  return state_->world.leaflet_put_back;
}
Real Simulation::exchangeDensityPeak() const {
  return state_->world.exchange_density_peak;
}
long Simulation::solidSubsteps() const {
  return state_->world.solid_substeps;
}

RunSummary Simulation::run(const RunLimits& limits, std::stop_token stop, RunObserver& observer) {
  if (options_.threads > 0) omp_set_num_threads(options_.threads);
  SimulationState& S = *state_;
  World& w = S.world;
  const Scene& scene = w.scene;
  if (!S.writer && !options_.output.empty())
    S.writer = std::make_unique<ResultWriter>(options_.output, scene.source, kindCodes());
  if (S.dt0 == 0) {
    S.dt0 = stableTimeStep(w).dt;
    if (S.solid) S.dt0 = std::min(S.dt0, S.solid->solidTimeStep(w));
    if (S.wcsph) S.dt0 = std::min(S.dt0, S.wcsph->acousticTimeStep(w));
  }
  const StabilityLimits lim = stabilityLimits(w, S.dt0);

  RunSummary sum;
  const auto start = Clock::now();
  auto last_progress = start, last_checkpoint = start;
  const long start_step = w.step;
  long particle_steps = 0;
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  auto progress = [&](bool force) {
    const auto now = Clock::now();
    if (!force && now - last_progress < std::chrono::milliseconds(250)) return;
    last_progress = now;
    Progress p;
    p.sim_time = w.t;
    p.end_time = scene.time.end;
    p.fraction = std::clamp(w.t / scene.time.end, 0.0, 1.0);
    p.step = w.step;
    const double el = elapsed();
    p.steps_per_s = el > 0 ? (w.step - start_step) / el : 0;
    const double rate = el > 0 && w.t > 0 ? (w.t - 0) / el : 0;
    p.eta_s = rate > 0 ? (scene.time.end - w.t) / rate : 0;
    p.particles = w.ps.n_real;
    observer.onProgress(p);
  };
  auto emitFrame = [&](const std::vector<Vec2>& forces) {
    if (S.writer) {
      writeFrame(*S.writer, w, forces);
    }
    observer.onFrame({S.next_frame, w.t, w.step});
    ++S.next_frame;
  };
  auto finish = [&](RunSummary::Outcome o) {
    sum.outcome = o;
    sum.steps = w.step;
    sum.sim_time = w.t;
    sum.wall_s = elapsed();
    sum.particles = w.ps.n_real;
    sum.particle_steps_per_s = sum.wall_s > 0 ? particle_steps / sum.wall_s : 0;
    if (S.writer) S.writer->flush();
    progress(true);
    return sum;
  };

  if (S.next_frame == 0) {
    // Frame 0: the initial state, with density and forces from a neighbourhood at t = 0.
    w.rebuildNeighbourhood();
    w.ps.dropImages();
    emitFrame(std::vector<Vec2>(scene.bodies.size(), Vec2::Zero()));
  }
  const Real eps_t = 1e-9 * scene.time.output_interval;
  while (w.t < scene.time.end - eps_t) {
    if (stop.stop_requested()) {
      if (!options_.checkpoint.empty()) {
        writeCheckpoint(options_.checkpoint);
        observer.onCheckpoint(options_.checkpoint);
      }
      return finish(RunSummary::Outcome::cancelled);
    }
    if (limits.wall_time_s > 0 && elapsed() > limits.wall_time_s)
      return finish(RunSummary::Outcome::wall_time_exceeded);

    TimeStepLimits tl = stableTimeStep(w);
    if (S.solid) {
      const Real dts = S.solid->solidTimeStep(w);
      if (dts < tl.dt) tl.dt = dts, tl.binding = "solid_wave_speed";
    }
    // Elastic bodies in the fluid are sub-stepped inside the fluid step, unless the scene
    // turns that off: then every step is a solid step with its own projection.
    if (const SolidSubstepper* sub = S.substepper();
        sub && scene.method.solid_substeps == Method::SolidSubsteps::off && sub->timeStep() < tl.dt)
      tl.dt = sub->timeStep(), tl.binding = "solid_wave_speed";
    if (S.wcsph) {
      const Real dta = S.wcsph->acousticTimeStep(w);
      if (dta < tl.dt) tl.dt = dta, tl.binding = "acoustic";
    }
    const Real t_out = frameTime(scene, S.next_frame);
    // Equal steps up to the next output time: a last sliver of a step would scale the
    // density-invariant source (rho0 - rho*)/(rho0 dt^2) by 1/dt^2 and kick the velocity.
    const long steps_left = static_cast<long>(std::ceil((t_out - w.t) / tl.dt - 1e-9));
    const Real dt = steps_left <= 1 ? t_out - w.t : (t_out - w.t) / steps_left;
    const bool at_output = steps_left <= 1;
    const long n_before = w.ps.n_real;
    StepReport rep = S.solid   ? S.solid->step(w, dt, at_output)
                     : S.wcsph ? S.wcsph->step(w, dt, at_output)
                               : S.isph->step(w, dt, at_output);
    particle_steps += n_before;
    std::optional<Diagnosis> diag;
    if (!rep.pressure.converged) {
      Diagnosis d;
      d.reason = "pressure_solver_failed";
      d.limit = "BiCGSTAB relative residual <= 1e-8 within 2000 iterations";
      d.message = "the pressure equation did not converge (residual " +
                  std::to_string(rep.pressure.error) + " after " +
                  std::to_string(rep.pressure.iterations) + " iterations)";
      d.step = w.step;
      d.time = w.t;
      diag = d;
    } else {
      diag = checkStability(w, tl.dt, lim);
      if (!diag && S.solid) diag = S.solid->checkSolid(w);
      if (!diag && S.substepper()) diag = S.substepper()->check(w);
      if (!w.open.empty())
        w.exchange_density_peak =
            std::max(w.exchange_density_peak, exchangeLayerDensityError(w, lim.exchange_layer));
      w.leaflet_crossings += rep.crossings;
      w.leaflet_put_back += rep.put_back;
      w.solid_substeps += rep.solid_substeps;
    }
    if (diag) {
      if (S.writer) S.writer->writeDiagnosis(*diag);
      sum.diagnosis = diag;
      return finish(RunSummary::Outcome::diverged);
    }
    if (at_output) {
      w.t = t_out;  // land exactly on the output time
      emitFrame(rep.body_forces);
    }
    progress(false);
    // Periodic checkpoints wait for a step that rebuilds the particle order and the pressure
    // preconditioner anyway, so a run resumed from one repeats the uninterrupted run exactly.
    if (!options_.checkpoint.empty() && w.step % World::kReorderInterval == 0 &&
        Clock::now() - last_checkpoint >
            std::chrono::duration<double>(options_.checkpoint_interval_s)) {
      writeCheckpoint(options_.checkpoint);
      observer.onCheckpoint(options_.checkpoint);
      last_checkpoint = Clock::now();
    }
  }
  return finish(RunSummary::Outcome::finished);
}

SceneEstimate estimateScene(const Scene& scene) {
  BuiltScene b = buildParticles(scene);
  SceneEstimate e;
  e.particles = b.particles.n_real;
  for (Index i = 0; i < b.particles.n_real; ++i)
    if (b.particles.kind[i] == Kind::fluid) ++e.fluid_particles;
  e.h = b.disc.h;
  World w(scene, std::move(b));
  e.dt_estimate = stableTimeStep(w).dt;
  // The solid's explicit limit, for scenes the solid scheme can run (see checkRunnable).
  if (!scene.fluid) {
    try {
      e.dt_estimate = std::min(e.dt_estimate, SolidScheme(w).solidTimeStep(w));
    } catch (const SceneError&) {
    }
  }
  if (scene.fluid && scene.method.scheme == Method::Scheme::wcsph)
    e.dt_estimate = std::min(e.dt_estimate, WcsphScheme(w).acousticTimeStep(w));
  e.steps_estimate = static_cast<long>(std::ceil(scene.time.end / e.dt_estimate));
  e.memory_bytes = static_cast<double>(e.particles) * kBytesPerParticleEstimate + 16e6;
  return e;
}

}  // namespace mitralsph

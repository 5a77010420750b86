#pragma once
// The run's HDF5 result file (layout: api/hdf5-layout.md) and its XDMF sidecar.
// All HDF5 calls of the process go through io/ (one global lock, see hdf5_lock.hpp).
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mitralsph/core/types.hpp"
#include "mitralsph/sim/diagnosis.hpp"

namespace mitralsph {

// One output frame, as flat arrays of N particles (views; the writer copies).
struct FrameData {
  Real time = 0;
  long step = 0;
  std::span<const Real> position;      // N*2, x0 y0 x1 y1 ...
  std::span<const Real> velocity;      // N*2
  std::span<const Real> pressure;      // N
  std::span<const Real> density;       // N
  std::span<const std::int32_t> kind;  // N
  std::span<const std::int64_t> id;    // N
  std::span<const Real> stress;        // N*4 (Sxx, Sxy, Syy, Szz) or empty
  // Elastic bodies in a fluid (has_leaflet_counts): since t = 0, fluid particles that crossed
  // a body's mid-surface and those put back out of a body (sim/world.hpp).
  bool has_leaflet_counts = false;
  long leaflet_crossings = 0, leaflet_put_back = 0;
  // Open sides (has_exchange_peak): the largest |rho / rho0 - 1| of the fluid within 2h of an
  // inlet or outlet since t = 0 (sim/stability_checks.hpp).
  bool has_exchange_peak = false;
  Real exchange_density_peak = 0;
};

// One sample of a body's time series.
struct BodySample {
  Real time = 0;
  Vec2 force = Vec2::Zero();  // the fluid's force on the body, N/m (2D: per unit depth)
  // Elastic bodies (solid = true) also write tip, max_von_mises and energy.
  bool solid = false;
  Vec2 tip = Vec2::Zero();  // m: the tip particle's position (sim/body_metrics.hpp)
  Real max_von_mises = 0;   // Pa
  Real kinetic_energy = 0;  // J/m (per unit depth)
  Real elastic_energy = 0;  // J/m
};

// One sample of a probe's time series (scene.hpp Probe): a point's pressure and velocity, or
// a section's flow rate.
struct ProbeSample {
  enum class Type { point, section };
  Type type = Type::point;
  Real time = 0;
  Real pressure = 0;             // Pa
  Vec2 velocity = Vec2::Zero();  // m/s
  Real flow_rate = 0;            // m^2/s
};

class ResultWriter {
 public:
  // Creates (truncates) `path`, writes root attributes, /scene, and the XDMF sidecar name.
  // `kinds` maps kind names to codes.
  ResultWriter(const std::filesystem::path& path, const nlohmann::json& scene,
               const std::map<std::string, int>& kinds);
  // Reopens an existing result file to continue a resumed run: keeps frames with index
  // < next_frame and body samples with time <= last_time, drops anything later, and
  // repairs or rebuilds the file if a crash left it unreadable (keeping what is readable).
  static std::unique_ptr<ResultWriter> reopen(const std::filesystem::path& path, int next_frame,
                                              Real last_time);
  ~ResultWriter();
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  // Writes /snapshots/NNNNNN (NNNNNN = frameCount()) and flushes; updates the .xmf sidecar.
  int writeFrame(const FrameData& frame);
  int frameCount() const;
  // Appends to /bodies/NAME (created at the first sample with that sample's columns).
  void appendBodySample(const std::string& body, const BodySample& sample);
  // Appends to /probes/NAME: time, pressure, velocity (points) or time, flow_rate (sections).
  void appendProbeSample(const std::string& probe, const ProbeSample& sample);
  void writeDiagnosis(const Diagnosis& d);
  void flush();
  void close();

  struct Impl;

 private:
  ResultWriter() = default;
  std::unique_ptr<Impl> impl_;
};

// Reading back (the server serves frames from files that may still be written).
struct FrameSummary {
  int index = 0;
  Real time = 0;
  long step = 0;
  // Elastic bodies in a fluid: FrameData's counts since t = 0 (-1 where the frame has none).
  long leaflet_crossings = -1, leaflet_put_back = -1;
  // Open sides: FrameData's exchange_density_peak (-1 where the frame has none).
  Real exchange_density_peak = -1;
};
std::vector<FrameSummary> listFrames(const std::filesystem::path& path);

struct FrameArrays {
  FrameSummary info;
  std::vector<Real> position, velocity, pressure, density, stress;
  std::vector<std::int32_t> kind;
  std::vector<std::int64_t> id;
};
// Reads one frame; `fields` selects datasets by name (empty: all). Throws std::out_of_range
// when the frame does not exist.
FrameArrays readFrame(const std::filesystem::path& path, int frame,
                      const std::vector<std::string>& fields = {});

// The XDMF sidecar's path for a result path (same stem, .xmf).
std::filesystem::path xdmfPathFor(const std::filesystem::path& h5);

}  // namespace mitralsph

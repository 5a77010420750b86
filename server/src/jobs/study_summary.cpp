#include "jobs/study_summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include "mitralsph/io/result_series.hpp"
#include "mitralsph/io/result_writer.hpp"
#include "mitralsph/particles/particle_kind.hpp"
#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph::server::jobs {

using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

json orNull(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? json(*v) : json(nullptr);
}

// What frame 0 tells about one elastic body: its clamp anchor (the centroid of the particles
// inside the clamp, which never move) and the particle farthest from the clamp.
struct BodyStart {
  std::optional<Vec2> anchor;
  std::int64_t tip_id = -1;
  double tip_distance = -std::numeric_limits<double>::infinity();
  Vec2 anchor_sum = Vec2::Zero();
  long anchor_count = 0;
};

// Elastic particles belong to the body whose shape they lie in (or nearest to, for the
// surface layer that sampling can put a hair outside).
int owningBody(const std::vector<const Body*>& bodies, const Vec2& x) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const double d = bodies[b]->shape.signedDistance(x);
    if (d < best_d) best_d = d, best = static_cast<int>(b);
  }
  return best;
}

struct Track {
  std::vector<Vec2> tip;  // tip(t) per sample
};

// The tip's path: /bodies/NAME/tip where the writer stores it, else the id-matched particle
// followed through the snapshots.
std::map<std::string, Track> tipTracks(const std::filesystem::path& result,
                                       const std::vector<const Body*>& bodies,
                                       std::vector<BodyStart>& starts) {
  std::map<std::string, Track> tracks;
  const auto frames = listFrames(result);
  if (!frames.empty()) {
    const FrameArrays f0 = readFrame(result, frames.front().index, {"position", "kind", "id"});
    for (std::size_t i = 0; i < f0.id.size(); ++i) {
      if (f0.kind[i] != static_cast<int>(Kind::elastic)) continue;
      const Vec2 x(f0.position[2 * i], f0.position[2 * i + 1]);
      const int b = owningBody(bodies, x);
      if (b < 0 || !bodies[b]->clamp) continue;
      BodyStart& s = starts[b];
      const double d = bodies[b]->clamp->signedDistance(x);
      if (d <= 0) s.anchor_sum += x, ++s.anchor_count;
      if (d > s.tip_distance) s.tip_distance = d, s.tip_id = f0.id[i];
    }
    for (auto& s : starts)
      if (s.anchor_count > 0) s.anchor = s.anchor_sum / static_cast<double>(s.anchor_count);
  }
  std::vector<std::size_t> from_frames;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto tip = readResultSeries(result, "bodies/" + bodies[b]->name + "/tip");
    if (tip && tip->cols() == 2) {
      Track& t = tracks[bodies[b]->name];
      for (std::size_t k = 0; k < tip->rows(); ++k)
        t.tip.emplace_back(tip->values[2 * k], tip->values[2 * k + 1]);
    } else if (starts[b].tip_id >= 0) {
      from_frames.push_back(b);
    }
  }
  if (from_frames.empty()) return tracks;
  for (const FrameSummary& fs : frames) {
    const FrameArrays f = readFrame(result, fs.index, {"position", "id"});
    for (std::size_t b : from_frames)
      for (std::size_t i = 0; i < f.id.size(); ++i)
        if (f.id[i] == starts[b].tip_id) {
          tracks[bodies[b]->name].tip.emplace_back(f.position[2 * i], f.position[2 * i + 1]);
          break;
        }
  }
  return tracks;
}

std::optional<double> peakForce(const std::filesystem::path& result, const std::string& body) {
  const auto force = readResultSeries(result, "bodies/" + body + "/force");
  if (!force || force->rows() == 0 || force->cols() != 2) return std::nullopt;
  double peak = 0;
  for (std::size_t k = 0; k < force->rows(); ++k)
    peak = std::max(peak, std::hypot(force->values[2 * k], force->values[2 * k + 1]));
  return peak;
}

// The largest |p1(t) - p2(t)| between the scene's first two point probes, sample by sample.
std::optional<double> peakPressureDrop(const std::filesystem::path& result, const json& scene) {
  if (!scene.contains("probes") || !scene["probes"].is_array()) return std::nullopt;
  std::vector<std::string> names;
  for (const json& p : scene["probes"])
    if (p.is_object() && p.value("type", "") == "point" && p.contains("name") &&
        p["name"].is_string())
      names.push_back(p["name"].get<std::string>());
  if (names.size() < 2) return std::nullopt;
  const auto a = readResultSeries(result, "probes/" + names[0] + "/pressure");
  const auto b = readResultSeries(result, "probes/" + names[1] + "/pressure");
  if (!a || !b) return std::nullopt;
  const std::size_t n = std::min(a->values.size(), b->values.size());
  if (n == 0) return std::nullopt;
  // A probe without fluid in its kernel's support reads NaN; such samples are skipped.
  std::optional<double> peak;
  for (std::size_t k = 0; k < n; ++k)
    if (const double d = std::abs(a->values[k] - b->values[k]); std::isfinite(d))
      peak = std::max(peak.value_or(0.0), d);
  return peak;
}

}  // namespace

json summarizeResult(const std::filesystem::path& result, const json& scene_json) {
  const Scene scene = sceneFromJson(scene_json);
  std::vector<const Body*> elastic;
  for (const Body& b : scene.bodies)
    if (b.kind == Body::Kind::elastic) elastic.push_back(&b);
  std::vector<BodyStart> starts(elastic.size());
  const auto tracks = tipTracks(result, elastic, starts);

  json bodies = json::object();
  for (const Body& b : scene.bodies) {
    json entry = {{"kind", b.kind == Body::Kind::elastic ? "elastic" : "wall"},
                  {"peak_force", orNull(peakForce(result, b.name))}};
    if (b.kind == Body::Kind::elastic) {
      std::optional<double> max_disp, max_angle;
      const auto it = tracks.find(b.name);
      const std::size_t index =
          static_cast<std::size_t>(std::find(elastic.begin(), elastic.end(), &b) - elastic.begin());
      if (it != tracks.end() && !it->second.tip.empty()) {
        const auto& tip = it->second.tip;
        max_disp = 0;
        for (const Vec2& x : tip) max_disp = std::max(*max_disp, (x - tip.front()).norm());
        if (const auto& anchor = starts[index].anchor) {
          const Vec2 c0 = tip.front() - *anchor;
          max_angle = 0;
          for (const Vec2& x : tip) {
            const Vec2 c = x - *anchor;
            const double turn = std::atan2(c0.x() * c.y() - c0.y() * c.x(), c0.dot(c));
            max_angle = std::max(*max_angle, std::abs(turn) * 180.0 / kPi);
          }
        }
      }
      entry["max_tip_displacement"] = orNull(max_disp);
      entry["max_opening_angle_deg"] = orNull(max_angle);
    }
    bodies[b.name] = std::move(entry);
  }
  return {{"bodies", bodies}, {"peak_pressure_drop", orNull(peakPressureDrop(result, scene_json))}};
}

}  // namespace mitralsph::server::jobs

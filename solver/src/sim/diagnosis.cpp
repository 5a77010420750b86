#include "mitralsph/sim/diagnosis.hpp"

namespace mitralsph {

nlohmann::json Diagnosis::toJson() const {
  nlohmann::json list = nlohmann::json::array();
  for (const OffendingParticle& p : particles) {
    list.push_back({{"id", p.id},
                    {"kind", p.kind},
                    {"position", {p.position.x(), p.position.y()}},
                    {"velocity", {p.velocity.x(), p.velocity.y()}},
                    {"pressure", p.pressure},
                    {"density", p.density},
                    {"value", p.value}});
  }
  return {{"reason", reason}, {"limit", limit}, {"message", message},
          {"step", step},     {"time", time},   {"particles", std::move(list)}};
}

}  // namespace mitralsph

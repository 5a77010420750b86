#pragma once
// Particle kinds and their codes; the codes are written to the HDF5 `kinds` attribute.
#include <cstdint>
#include <string_view>

namespace mitralsph {

enum class Kind : std::int8_t {
  fluid = 0,
  wall = 1,           // fixed or moving wall particles (domain sides and wall bodies)
  elastic = 2,        // solid particles of an elastic body
  inlet_buffer = 3,   // open-boundary buffer particles of an inlet side
  outlet_buffer = 4,  // open-boundary buffer particles of an outlet side
};
inline constexpr int kKindCount = 5;

constexpr std::string_view kindName(Kind k) {
  switch (k) {
    case Kind::fluid: return "fluid";
    case Kind::wall: return "wall";
    case Kind::elastic: return "elastic";
    case Kind::inlet_buffer: return "inlet_buffer";
    case Kind::outlet_buffer: return "outlet_buffer";
  }
  return "unknown";
}

}  // namespace mitralsph

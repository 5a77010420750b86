// The default scene: the paper's test case (Table I), as read in
// ../shared/reference/validation.md, with one departure: the leaflet stands 5 cm from the inlet
// instead of the paper's 1 cm (W1 = 0.05 m, the channel 0.19 m long, so the 13.95 cm downstream
// of the leaflet are the paper's). In the reversed half of the pulse the 19 mm leaflet folds
// upstream about its root (its bending stiffness is tiny against the pressure across a closed
// valve), and with W1 = 1 cm its tip reached the inlet at t = 0.684 s, where the run stopped;
// with 3 cm the reversed jet met the inlet's uniform profile at 0.906 s (test resolution).
// api/examples/paper-geometry.json keeps the paper's W1. api/examples/default.json is this
// same document; a unit test keeps the two identical. The probes give what cardiovascular
// engineers report: the transvalvular pressure drop (1 cm upstream of the leaflet, x = 0.04,
// and 2 cm downstream of its downstream face, x = 0.0705, at mid-height) and the flow rate
// just past the inlet and at mid-channel. The leaflet has its own spacing, 0.125 mm: 4 solid
// particles across its 0.5 mm thickness in the 0.5 mm fluid (the solid's stress needs the
// resolution across the thickness; the fluid's pressure is smooth on the leaflet's scale).
#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph {

const nlohmann::json& defaultSceneJson() {
  static const nlohmann::json kDefault = nlohmann::json::parse(R"({
  "fluid": {"density": 1056.0, "viscosity": 0.004},
  "body_force": {"amplitude": [0.0, 0.0], "mean": [0.0, 0.0], "waveform": "constant", "period": 1.0},
  "domain": {
    "length": 0.19,
    "height": 0.02,
    "left": {
      "type": "inlet",
      "profile": "uniform",
      "velocity": {"amplitude": 0.1, "mean": 0.0, "waveform": "sine", "period": 1.0},
      "sponge": {"width": 0.01, "rate": 50.0}
    },
    "right": {"type": "outlet", "pressure": 0.0},
    "bottom": {"type": "wall", "velocity": 0.0},
    "top": {"type": "symmetry"}
  },
  "bodies": [
    {
      "name": "leaflet",
      "kind": "elastic",
      "dx": 0.000125,
      "shape": {"type": "rectangle", "min": [0.05, 0.0], "max": [0.0505, 0.019]},
      "material": {
        "density": 1056.0,
        "shear_modulus": 1.2e6,
        "poisson_ratio": 0.5,
        "artificial_stress": 0.3
      },
      "clamp": {"type": "rectangle", "min": [0.0495, -0.002], "max": [0.051, 0.0005]}
    }
  ],
  "resolution": {"dx": 0.0005},
  "time": {"end": 1.0, "output_interval": 0.01, "cfl": 0.2},
  "method": {"scheme": "isph", "kernel": "cubic_spline", "xsph_epsilon": 0.5,
             "pressure_gradient": "difference", "shifting": 2, "density_relaxation": 1,
             "solid_substeps": "auto", "coupling_passes": 2},
  "probes": [
    {"name": "upstream", "type": "point", "at": [0.04, 0.01]},
    {"name": "downstream", "type": "point", "at": [0.0705, 0.01]},
    {"name": "inlet", "type": "section", "from": [0.0005, 0.0], "to": [0.0005, 0.02]},
    {"name": "mid_channel", "type": "section", "from": [0.095, 0.0], "to": [0.095, 0.02]}
  ]
})");
  return kDefault;
}

}  // namespace mitralsph

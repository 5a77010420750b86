// sceneFromJson and loadScene: a valid filled-in scene becomes the Scene structs.
#include "mitralsph/scene/scene_json.hpp"

#include "scene_detail.hpp"

namespace mitralsph {
namespace scene_detail {
namespace {

Vec2 vec2(const json& j) {
  return {j.at(0).get<Real>(), j.at(1).get<Real>()};
}

// A waveform's amplitude or mean: a number (scalar, stored in x) or [x, y].
Vec2 waveformValue(const json& j) {
  return j.is_array() ? vec2(j) : Vec2(j.get<Real>(), 0.0);
}

Side sideFromJson(const json& j) {
  static const std::map<std::string, Side::Type> kTypes = {{"wall", Side::Type::wall},
                                                           {"symmetry", Side::Type::symmetry},
                                                           {"inlet", Side::Type::inlet},
                                                           {"outlet", Side::Type::outlet},
                                                           {"periodic", Side::Type::periodic}};
  Side side;
  side.type = kTypes.at(j.at("type").get<std::string>());
  switch (side.type) {
    case Side::Type::wall:
      side.wall_velocity = j.value("velocity", 0.0);
      break;
    case Side::Type::inlet:
      side.profile = j.value("profile", "uniform") == "parabolic" ? Side::Profile::parabolic
                                                                  : Side::Profile::uniform;
      side.velocity = waveformFromJson(j.at("velocity"));
      if (const auto it = j.find("sponge"); it != j.end() && !it->is_null()) {
        side.sponge_width = it->at("width").get<Real>();
        side.sponge_rate = it->value("rate", side.sponge_rate);
      }
      break;
    case Side::Type::outlet:
      side.pressure = j.value("pressure", 0.0);
      break;
    case Side::Type::symmetry:
    case Side::Type::periodic:
      break;
  }
  return side;
}

Material materialFromJson(const json& j) {
  Material m;  // members default to the paper's leaflet
  m.density = j.value("density", m.density);
  m.shear_modulus = j.value("shear_modulus", m.shear_modulus);
  m.poisson_ratio = j.value("poisson_ratio", m.poisson_ratio);
  m.artificial_stress = j.value("artificial_stress", m.artificial_stress);
  m.formulation = j.value("formulation", "updated_lagrangian") == "total_lagrangian"
                      ? Material::Formulation::total_lagrangian
                      : Material::Formulation::updated_lagrangian;
  return m;
}

Body bodyFromJson(const json& j) {
  Body body;
  body.name = j.at("name").get<std::string>();
  body.kind = j.at("kind") == "elastic" ? Body::Kind::elastic : Body::Kind::wall;
  body.shape = shapeFromJson(j.at("shape"));
  if (body.kind == Body::Kind::elastic) {
    body.material = materialFromJson(j.value("material", json::object()));
    if (j.contains("clamp")) body.clamp = shapeFromJson(j["clamp"]);
  }
  if (j.contains("dx")) body.dx = j["dx"].get<Real>();
  return body;
}

// fluid.initial_velocity; null (absent) is rest.
InitialVelocity initialVelocityFromJson(const json& j) {
  InitialVelocity iv;
  if (!j.is_object()) return iv;
  if (j.at("type") == "uniform") {
    iv.type = InitialVelocity::Type::uniform;
    iv.value = vec2(j.at("value"));
  } else {
    iv.type = InitialVelocity::Type::taylor_green;
    iv.amplitude = j.at("amplitude").get<Real>();
  }
  return iv;
}

}  // namespace

Shape shapeFromJson(const json& j) {
  Shape s;
  const std::string type = j.at("type");
  if (type == "rectangle") {
    s.type = Shape::Type::rectangle;
    s.min = vec2(j.at("min"));
    s.max = vec2(j.at("max"));
  } else if (type == "circle") {
    s.type = Shape::Type::circle;
    s.center = vec2(j.at("center"));
    s.radius = j.at("radius").get<Real>();
  } else {
    s.type = Shape::Type::polygon;
    for (const json& p : j.at("points")) s.points.push_back(vec2(p));
  }
  return s;
}

Waveform waveformFromJson(const json& j) {
  Waveform w;
  w.amplitude = waveformValue(j.at("amplitude"));
  if (j.contains("mean")) w.mean = waveformValue(j["mean"]);
  const std::string shape = j.value("waveform", "constant");
  w.shape = shape == "sine"   ? Waveform::Shape::sine
            : shape == "ramp" ? Waveform::Shape::ramp
                              : Waveform::Shape::constant;
  w.period = j.value("period", 1.0);
  return w;
}

}  // namespace scene_detail

Scene sceneFromJson(const nlohmann::json& filled) {
  using namespace scene_detail;
  Scene scene;
  if (filled.contains("fluid")) {
    const json& f = filled["fluid"];
    scene.fluid = Fluid{f.at("density").get<Real>(), f.at("viscosity").get<Real>(),
                        initialVelocityFromJson(f.value("initial_velocity", json()))};
  }
  if (filled.contains("body_force")) scene.body_force = waveformFromJson(filled["body_force"]);
  const json& d = filled.at("domain");
  scene.domain.length = d.at("length").get<Real>();
  scene.domain.height = d.at("height").get<Real>();
  scene.domain.left = sideFromJson(d.at("left"));
  scene.domain.right = sideFromJson(d.at("right"));
  scene.domain.bottom = sideFromJson(d.at("bottom"));
  scene.domain.top = sideFromJson(d.at("top"));
  for (const json& b : filled.value("bodies", json::array()))
    scene.bodies.push_back(bodyFromJson(b));
  scene.resolution.dx = filled.at("resolution").at("dx").get<Real>();
  const json& t = filled.at("time");
  scene.time = {t.at("end").get<Real>(), t.at("output_interval").get<Real>(),
                t.at("cfl").get<Real>()};
  const json& m = filled.at("method");
  scene.method.scheme = m.at("scheme") == "wcsph" ? Method::Scheme::wcsph : Method::Scheme::isph;
  scene.method.sound_speed = m.value("sound_speed", 0.0);
  scene.method.density_diffusion = m.value("density_diffusion", 0.1);
  scene.method.kernel =
      m.at("kernel") == "wendland_c2" ? Method::Kernel::wendland_c2 : Method::Kernel::cubic_spline;
  scene.method.xsph_epsilon = m.at("xsph_epsilon").get<Real>();
  scene.method.pressure_gradient = m.at("pressure_gradient") == "symmetric"
                                       ? Method::PressureGradient::symmetric
                                       : Method::PressureGradient::difference;
  scene.method.shifting = m.at("shifting").get<Real>();
  scene.method.density_relaxation = m.at("density_relaxation").get<Real>();
  scene.method.solid_substeps = m.at("solid_substeps") == "off" ? Method::SolidSubsteps::off
                                                                : Method::SolidSubsteps::automatic;
  scene.method.damping = m.value("damping", 0.0);
  scene.method.no_penetration = m.value("no_penetration", true);
  scene.method.coupling_passes = static_cast<int>(m.value("coupling_passes", 2.0));
  scene.method.pressure_solver = m.value("pressure_solver", "multigrid") == "ilu"
                                     ? Method::PressureSolver::ilu
                                     : Method::PressureSolver::multigrid;
  for (const json& p : filled.value("probes", json::array())) {
    Probe probe;
    probe.name = p.at("name").get<std::string>();
    if (p.at("type") == "section") {
      probe.type = Probe::Type::section;
      probe.from = vec2(p.at("from"));
      probe.to = vec2(p.at("to"));
    } else {
      probe.at = vec2(p.at("at"));
    }
    scene.probes.push_back(std::move(probe));
  }
  scene.source = filled;
  return scene;
}

Scene loadScene(const nlohmann::json& patch) {
  if (!patch.is_object()) {
    throw SceneError(
        {{"", "type", "a scene must be a JSON object, got " + scene_detail::describe(patch)}});
  }
  nlohmann::json filled = fillScene(patch);
  auto problems = validateScene(filled);
  if (!problems.empty()) throw SceneError(std::move(problems));
  return sceneFromJson(filled);
}

}  // namespace mitralsph

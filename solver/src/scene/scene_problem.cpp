// SceneProblem and SceneError: how a refused scene reports itself.
#include <sstream>

#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph {
namespace {

std::string summarise(const std::vector<SceneProblem>& problems) {
  std::ostringstream out;
  out << "invalid scene: " << problems.size() << (problems.size() == 1 ? " problem" : " problems");
  for (const SceneProblem& p : problems) {
    out << "\n  " << (p.pointer.empty() ? "(root)" : p.pointer) << " [" << p.rule << "] "
        << p.message;
  }
  return out.str();
}

}  // namespace

nlohmann::json SceneProblem::toJson() const {
  return {{"pointer", pointer}, {"rule", rule}, {"message", message}};
}

SceneError::SceneError(std::vector<SceneProblem> problems)
    : std::runtime_error(summarise(problems)), problems_(std::move(problems)) {}

}  // namespace mitralsph

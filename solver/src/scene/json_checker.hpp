#pragma once
// JsonChecker: the small vocabulary scene validation is written in. Each call checks one
// member, records every problem with its RFC 6901 pointer and the JSON Schema keyword it
// breaks, and returns the value when it is usable so later checks can build on it.
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mitralsph/core/types.hpp"
#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph::scene_detail {

using nlohmann::json;

// RFC 6901: "~" becomes "~0" and "/" becomes "~1".
std::string childPointer(const std::string& parent, std::string_view key);
std::string childPointer(const std::string& parent, std::size_t index);
// A value as a message shows it: its JSON text, shortened.
std::string describe(const json& value);
std::string describe(Real value);
// A derived quantity (a thickness, a ratio), to 6 significant digits.
std::string describeApprox(Real value);

enum class Presence { required, optional };

// Bounds in JSON Schema's terms; each one that is set is checked. Built by chaining:
// Range().above(0).atMost(1) is (0, 1].
struct Range {
  std::optional<Real> minimum, exclusive_minimum, maximum, exclusive_maximum;

  Range atLeast(Real b) const { return with(&Range::minimum, b); }
  Range above(Real b) const { return with(&Range::exclusive_minimum, b); }
  Range atMost(Real b) const { return with(&Range::maximum, b); }
  Range below(Real b) const { return with(&Range::exclusive_maximum, b); }

 private:
  Range with(std::optional<Real> Range::*bound, Real b) const {
    Range r = *this;
    r.*bound = b;
    return r;
  }
};

class JsonChecker {
 public:
  explicit JsonChecker(std::vector<SceneProblem>& problems) : problems_(problems) {}

  void report(std::string pointer, std::string rule, std::string message);
  std::size_t problemCount() const { return problems_.size(); }

  // True when v is an object; every member not in `allowed` is an additionalProperties problem.
  bool object(const json& v, const std::string& pointer,
              std::initializer_list<std::string_view> allowed);
  // The member, or nullptr when absent (a "required" problem if it is required).
  const json* member(const json& object, const std::string& pointer, std::string_view key,
                     Presence presence);

  std::optional<Real> number(const json& object, const std::string& pointer, std::string_view key,
                             Presence presence, const Range& range = {});
  std::optional<Real> numberValue(const json& v, const std::string& pointer, const Range& range);
  std::optional<std::string> string(const json& object, const std::string& pointer,
                                    std::string_view key, Presence presence);
  std::optional<bool> boolean(const json& object, const std::string& pointer, std::string_view key,
                              Presence presence);
  std::optional<std::string> enumeration(const json& object, const std::string& pointer,
                                         std::string_view key,
                                         std::initializer_list<std::string_view> values,
                                         Presence presence);
  // A point or vector [x, y].
  std::optional<Vec2> point(const json& object, const std::string& pointer, std::string_view key,
                            Presence presence);
  std::optional<Vec2> pointValue(const json& v, const std::string& pointer);

 private:
  std::vector<SceneProblem>& problems_;
};

}  // namespace mitralsph::scene_detail

// JsonChecker: member-by-member checks that report JSON Schema keywords as rule names.
#include "json_checker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mitralsph::scene_detail {
namespace {

// The field a pointer names, as a message says it: "density", or "item 2 of points".
std::string lastToken(const std::string& pointer) {
  const auto slash = pointer.rfind('/');
  if (slash == std::string::npos) return pointer;
  const std::string token = pointer.substr(slash + 1);
  const bool index = !token.empty() && token.find_first_not_of("0123456789") == std::string::npos;
  if (!index) return token;
  return "item " + token + " of " + lastToken(pointer.substr(0, slash));
}

std::string typeName(const json& v) {
  if (v.is_number()) return "number";
  return v.type_name();
}

}  // namespace

std::string childPointer(const std::string& parent, std::string_view key) {
  std::string out = parent + "/";
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string childPointer(const std::string& parent, std::size_t index) {
  return parent + "/" + std::to_string(index);
}

std::string describe(const json& value) {
  std::string text = value.dump();
  constexpr std::size_t kMax = 60;
  if (text.size() > kMax) text = text.substr(0, kMax - 3) + "...";
  return text;
}

std::string describeApprox(Real value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return buf;
}

// Shortest text that reads back as the same value; whole numbers without a trailing ".0".
std::string describe(Real value) {
  if (std::isfinite(value) && value == std::trunc(value) && std::abs(value) < 1e15) {
    return std::to_string(static_cast<long long>(value));
  }
  return json(value).dump();
}

void JsonChecker::report(std::string pointer, std::string rule, std::string message) {
  problems_.push_back({std::move(pointer), std::move(rule), std::move(message)});
}

bool JsonChecker::object(const json& v, const std::string& pointer,
                         std::initializer_list<std::string_view> allowed) {
  const std::string what = pointer.empty() ? "the scene" : lastToken(pointer);
  if (!v.is_object()) {
    report(pointer, "type", what + " must be an object, got " + typeName(v) + " " + describe(v));
    return false;
  }
  for (const auto& [key, value] : v.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string known;
    for (std::string_view a : allowed) known += (known.empty() ? "" : ", ") + std::string(a);
    report(childPointer(pointer, key), "additionalProperties",
           "unknown field \"" + key + "\" in " + what + " (known: " + known + ")");
  }
  return true;
}

const json* JsonChecker::member(const json& object, const std::string& pointer,
                                std::string_view key, Presence presence) {
  const auto it = object.find(key);
  if (it != object.end()) return &*it;
  if (presence == Presence::required) {
    report(childPointer(pointer, key), "required",
           std::string("\"").append(key) + "\" is required in " +
               (pointer.empty() ? std::string("the scene") : lastToken(pointer)));
  }
  return nullptr;
}

std::optional<Real> JsonChecker::numberValue(const json& v, const std::string& pointer,
                                             const Range& range) {
  const std::string name = lastToken(pointer);
  if (!v.is_number()) {
    report(pointer, "type", name + " must be a number, got " + typeName(v) + " " + describe(v));
    return std::nullopt;
  }
  const Real x = v.get<Real>();
  const auto fail = [&](const char* rule, const char* relation, Real bound) {
    report(pointer, rule,
           name + " must be " + relation + " " + describe(bound) + ", got " + describe(x));
  };
  bool ok = true;
  if (range.minimum && !(x >= *range.minimum)) {
    fail("minimum", "at least", *range.minimum);
    ok = false;
  }
  if (range.exclusive_minimum && !(x > *range.exclusive_minimum)) {
    fail("exclusiveMinimum", "greater than", *range.exclusive_minimum);
    ok = false;
  }
  if (range.maximum && !(x <= *range.maximum)) {
    fail("maximum", "at most", *range.maximum);
    ok = false;
  }
  if (range.exclusive_maximum && !(x < *range.exclusive_maximum)) {
    fail("exclusiveMaximum", "less than", *range.exclusive_maximum);
    ok = false;
  }
  return ok ? std::optional<Real>(x) : std::nullopt;
}

std::optional<Real> JsonChecker::number(const json& object, const std::string& pointer,
                                        std::string_view key, Presence presence,
                                        const Range& range) {
  const json* v = member(object, pointer, key, presence);
  if (!v) return std::nullopt;
  return numberValue(*v, childPointer(pointer, key), range);
}

std::optional<std::string> JsonChecker::string(const json& object, const std::string& pointer,
                                               std::string_view key, Presence presence) {
  const json* v = member(object, pointer, key, presence);
  if (!v) return std::nullopt;
  if (!v->is_string()) {
    report(childPointer(pointer, key), "type",
           std::string(key) + " must be a string, got " + typeName(*v) + " " + describe(*v));
    return std::nullopt;
  }
  return v->get<std::string>();
}

std::optional<bool> JsonChecker::boolean(const json& object, const std::string& pointer,
                                         std::string_view key, Presence presence) {
  const json* v = member(object, pointer, key, presence);
  if (!v) return std::nullopt;
  if (!v->is_boolean()) {
    report(childPointer(pointer, key), "type",
           std::string(key) + " must be true or false, got " + typeName(*v) + " " + describe(*v));
    return std::nullopt;
  }
  return v->get<bool>();
}

std::optional<std::string> JsonChecker::enumeration(const json& object, const std::string& pointer,
                                                    std::string_view key,
                                                    std::initializer_list<std::string_view> values,
                                                    Presence presence) {
  auto s = string(object, pointer, key, presence);
  if (!s) return std::nullopt;
  if (std::find(values.begin(), values.end(), *s) != values.end()) return s;
  std::string known;
  for (std::string_view v : values)
    known += (known.empty() ? "\"" : ", \"") + std::string(v) + "\"";
  report(childPointer(pointer, key), "enum",
         std::string(key) + " must be one of " + known + ", got \"" + *s + "\"");
  return std::nullopt;
}

std::optional<Vec2> JsonChecker::pointValue(const json& v, const std::string& pointer) {
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
    report(pointer, "type",
           lastToken(pointer) + " must be a pair of numbers [x, y], got " + describe(v));
    return std::nullopt;
  }
  return Vec2(v[0].get<Real>(), v[1].get<Real>());
}

std::optional<Vec2> JsonChecker::point(const json& object, const std::string& pointer,
                                       std::string_view key, Presence presence) {
  const json* v = member(object, pointer, key, presence);
  if (!v) return std::nullopt;
  return pointValue(*v, childPointer(pointer, key));
}

}  // namespace mitralsph::scene_detail

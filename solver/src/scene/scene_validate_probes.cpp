// Validation of the scene's probes (api/scene.schema.json "probes"): each problem with its
// JSON pointer, the rule and the value.
#include <regex>
#include <set>
#include <vector>

#include "scene_detail.hpp"

namespace mitralsph::scene_detail {
namespace {

// A probe may lie anywhere: one with no fluid within the kernel's reach (outside the domain,
// inside a wall or the leaflet) records NaN. Refusing it would refuse every scene that patches
// the default domain smaller without repeating the default probes.
void checkProbe(JsonChecker& check, const json& probe, const std::string& pointer,
                std::set<std::string>& names) {
  if (!check.object(probe, pointer, {"name", "type", "at", "from", "to"})) return;
  if (const auto name = check.string(probe, pointer, "name", Presence::required)) {
    // Names become HDF5 group names (/probes/NAME), as body names do.
    static const std::regex kPattern("^[A-Za-z0-9_][A-Za-z0-9_.-]{0,63}$");
    if (!std::regex_match(*name, kPattern))
      check.report(pointer + "/name", "pattern",
                   "name must be 1 to 64 letters, digits, '_', '.' or '-', not starting with "
                   "'.' or '-', got " +
                       describe(json(*name)));
    else if (!names.insert(*name).second)
      check.report(pointer + "/name", "unique",
                   "probe names must be unique; \"" + *name + "\" is used twice");
  }
  const auto type =
      check.enumeration(probe, pointer, "type", {"point", "section"}, Presence::required);
  if (!type) return;
  const bool point = *type == "point";
  // (A ternary of two initializer_lists would dangle: their arrays die with the expression.)
  static const std::vector<const char*> kPointExtras = {"from", "to"}, kSectionExtras = {"at"};
  for (const char* key : point ? kPointExtras : kSectionExtras)
    if (probe.contains(key))
      check.report(childPointer(pointer, key), "not_allowed",
                   std::string("a ") + *type + " probe has no '" + key + "'" +
                       (point ? " (a point probe has 'at')" : " (a section has 'from' and 'to')"));
  if (point) {
    check.point(probe, pointer, "at", Presence::required);
    return;
  }
  const auto from = check.point(probe, pointer, "from", Presence::required);
  const auto to = check.point(probe, pointer, "to", Presence::required);
  if (from && to && (*to - *from).norm() == 0)
    check.report(pointer + "/to", "distinct",
                 "a section needs two distinct end points; from and to are both " +
                     describe(json({from->x(), from->y()})));
}

}  // namespace

void validateProbes(JsonChecker& check, const json& filled) {
  const json* probes = check.member(filled, "", "probes", Presence::optional);
  if (!probes || probes->is_null()) return;
  if (!probes->is_array()) {
    check.report("/probes", "type", "probes must be a list, got " + describe(*probes));
    return;
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < probes->size(); ++i)
    checkProbe(check, (*probes)[i], childPointer("/probes", i), names);
}

}  // namespace mitralsph::scene_detail

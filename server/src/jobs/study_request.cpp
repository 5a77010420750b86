#include "jobs/study_request.hpp"

#include <algorithm>

#include "mitralsph/scene/scene_json.hpp"

namespace mitralsph::server::jobs {

using nlohmann::json;

namespace {

// RFC 6901 escaping, to name a pointer as a member inside another pointer.
std::string escapeToken(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::vector<std::string> tokens(const std::string& pointer) {
  std::vector<std::string> out;
  json::json_pointer p(pointer);
  while (!p.empty()) {
    out.insert(out.begin(), p.back());
    p.pop_back();
  }
  return out;
}

bool validPointer(const std::string& p) {
  if (p.empty() || p[0] != '/') return false;
  try {
    json::json_pointer jp(p);
    return !jp.empty();
  } catch (const json::exception&) {
    return false;
  }
}

bool arrayIndex(const std::string& t, std::size_t size, std::size_t& out) {
  if (t.empty() || t.size() > 9 || (t.size() > 1 && t[0] == '0')) return false;
  for (char c : t)
    if (c < '0' || c > '9') return false;
  out = std::stoul(t);
  return out < size;
}

}  // namespace

bool setInPatch(json& patch, const json& filled, const std::string& pointer, const json& value) {
  const auto parts = tokens(pointer);
  if (parts.empty()) return false;
  // First make sure the member exists, so a refused pointer leaves the patch as it was.
  for (const json* f = &filled; const std::string& t : parts) {
    std::size_t i = 0;
    if (f->is_object() && f->contains(t))
      f = &(*f)[t];
    else if (f->is_array() && arrayIndex(t, f->size(), i))
      f = &(*f)[i];
    else
      return false;
  }
  json* p = &patch;
  const json* f = &filled;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const std::string& t = parts[k];
    const bool last = k + 1 == parts.size();
    if (f->is_object()) {
      if (!f->contains(t)) return false;
      const json& fchild = (*f)[t];
      if (!p->is_object()) return false;
      if (last) {
        (*p)[t] = value;
        return true;
      }
      // A merge patch replaces arrays whole and merges objects; either way the filled value
      // is a correct patch for the member, so copy it where the patch says nothing.
      if (!p->contains(t) || (*p)[t].is_null() || (*p)[t].type() != fchild.type()) (*p)[t] = fchild;
      p = &(*p)[t];
      f = &fchild;
    } else if (f->is_array()) {
      std::size_t i = 0;
      if (!arrayIndex(t, f->size(), i)) return false;
      if (!p->is_array() || p->size() != f->size()) *p = *f;
      if (last) {
        (*p)[i] = value;
        return true;
      }
      if ((*p)[i].type() != (*f)[i].type()) (*p)[i] = (*f)[i];
      p = &(*p)[i];
      f = &(*f)[i];
    } else {
      return false;
    }
  }
  return false;
}

StudyRequest parseStudyRequest(const json& body, const std::string& study_tag) {
  std::vector<FieldProblem> problems;
  if (!body.is_object())
    throw ServiceError(
        ErrorKind::invalid_request,
        "The body must be a JSON object {\"base\": {...}, \"sweep\": {...}}.",
        {{"", "", "type", "expected an object, got " + std::string(body.type_name())}});
  for (const auto& [key, v] : body.items())
    if (key != "base" && key != "sweep" && key != "variants" && key != "priority" &&
        key != "tags" && key != "limits")
      problems.push_back({"/" + key, "", "additionalProperties",
                          "unknown field '" + key +
                              "'; a study has base, sweep or variants, priority, tags and limits"});
  json base = json::object();
  if (!body.contains("base"))
    problems.push_back({"/base", "", "required", "base is required; {} is the default scene"});
  else if (!body["base"].is_object())
    problems.push_back(
        {"/base", "", "type", "base must be an object (a merge patch on the default scene)"});
  else
    base = body["base"];
  const bool has_sweep = body.contains("sweep"), has_variants = body.contains("variants");
  if (has_sweep == has_variants)
    problems.push_back({has_sweep ? "/variants" : "/sweep", "", "oneOf",
                        "give exactly one of sweep (every combination) and variants (a list)"});
  if (body.contains("tags") && !body["tags"].is_array())
    problems.push_back({"/tags", "", "type", "tags must be an array of strings"});

  StudyRequest out;
  // Every variant as (assignment, where each value sits in the body).
  std::vector<std::pair<json, std::map<std::string, std::string>>> cells;
  auto checkPointer = [&](const std::string& p, const std::string& where) {
    if (validPointer(p)) return true;
    problems.push_back(
        {where, "", "format",
         "'" + p + "' is not a JSON pointer into the scene (e.g. /fluid/viscosity)"});
    return false;
  };
  if (has_sweep && !has_variants) {
    const json& sweep = body["sweep"];
    if (!sweep.is_object() || sweep.empty()) {
      problems.push_back({"/sweep", "", "type",
                          "sweep must be a non-empty object of JSON pointer -> list of values"});
    } else {
      std::size_t total = 1;
      for (const auto& [p, values] : sweep.items()) {
        const std::string where = "/sweep/" + escapeToken(p);
        if (!checkPointer(p, where)) continue;
        if (!values.is_array() || values.empty()) {
          problems.push_back({where, "", "type", "each sweep value must be a non-empty array"});
          continue;
        }
        out.parameters.push_back(p);
        total *= values.size();
        if (total > kMaxStudyVariants) break;
      }
      if (total > kMaxStudyVariants) {
        problems.push_back({"/sweep", "", "maxItems",
                            "the grid has more than " + std::to_string(kMaxStudyVariants) +
                                " combinations; split the study"});
      } else if (problems.empty()) {
        // The first parameter varies slowest (row-major), as a nested loop would.
        cells.push_back({json::object(), {}});
        for (const std::string& p : out.parameters) {
          decltype(cells) next;
          const json& values = sweep[p];
          for (const auto& cell : cells)
            for (std::size_t k = 0; k < values.size(); ++k) {
              auto c = cell;
              c.first[p] = values[k];
              c.second[p] = "/sweep/" + escapeToken(p) + "/" + std::to_string(k);
              next.push_back(std::move(c));
            }
          cells = std::move(next);
        }
      }
    }
  } else if (has_variants && !has_sweep) {
    const json& variants = body["variants"];
    if (!variants.is_array() || variants.empty()) {
      problems.push_back({"/variants", "", "type",
                          "variants must be a non-empty array of {pointer: value} objects"});
    } else if (variants.size() > kMaxStudyVariants) {
      problems.push_back({"/variants", "", "maxItems",
                          "at most " + std::to_string(kMaxStudyVariants) + " variants"});
    } else {
      for (std::size_t i = 0; i < variants.size(); ++i) {
        const std::string where = "/variants/" + std::to_string(i);
        if (!variants[i].is_object() || variants[i].empty()) {
          problems.push_back(
              {where, "", "type", "a variant is a non-empty object of JSON pointer -> value"});
          continue;
        }
        std::pair<json, std::map<std::string, std::string>> cell{json::object(), {}};
        for (const auto& [p, v] : variants[i].items()) {
          if (!checkPointer(p, where + "/" + escapeToken(p))) continue;
          if (std::find(out.parameters.begin(), out.parameters.end(), p) == out.parameters.end())
            out.parameters.push_back(p);
          cell.first[p] = v;
          cell.second[p] = where + "/" + escapeToken(p);
        }
        cells.push_back(std::move(cell));
      }
    }
  }

  json filled;
  if (problems.empty()) {
    filled = fillScene(base);
    for (const auto& [assignment, where] : cells) {
      for (const auto& [p, v] : assignment.items()) {
        json probe = base;
        if (!setInPatch(probe, filled, p, v))
          problems.push_back({where.at(p), "", "pointer",
                              "the scene has no member " + p +
                                  " (pointers address the scene with defaults filled in)"});
      }
      if (!problems.empty()) break;
    }
  }
  if (!problems.empty())
    throw ServiceError(
        ErrorKind::invalid_request,
        "The study request has " + std::to_string(problems.size()) + " problem(s); see errors.",
        problems);

  json tags = body.value("tags", json::array());
  tags.push_back(study_tag);
  for (auto& [assignment, where] : cells) {
    StudyVariant v;
    json scene = base;
    for (const auto& [p, value] : assignment.items()) setInPatch(scene, filled, p, value);
    v.job_body = {{"scene", scene}, {"tags", tags}};
    if (body.contains("priority")) v.job_body["priority"] = body["priority"];
    if (body.contains("limits")) v.job_body["limits"] = body["limits"];
    v.assignment = std::move(assignment);
    v.value_pointer = std::move(where);
    out.variants.push_back(std::move(v));
  }
  return out;
}

}  // namespace mitralsph::server::jobs

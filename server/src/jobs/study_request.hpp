#pragma once
// A study request: {"base": scene, "sweep": {pointer: [values]}} (every combination) or
// {"base": scene, "variants": [{pointer: value}, ...]}, plus the job fields every variant's job
// gets (priority, tags, limits). Parsing expands it to one job request per variant.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "jobs/errors.hpp"

namespace mitralsph::server::jobs {

struct StudyVariant {
  nlohmann::json assignment;  // pointer -> value
  nlohmann::json job_body;    // {"scene": patch, "priority", "tags", "limits"}
  // Where each pointer's value sits in the study body, for error messages:
  // /sweep/<pointer>/<k> or /variants/<i>/<pointer>.
  std::map<std::string, std::string> value_pointer;
};

struct StudyRequest {
  std::vector<std::string> parameters;  // swept pointers, in column order
  std::vector<StudyVariant> variants;
};

constexpr std::size_t kMaxStudyVariants = 256;

// Throws ServiceError (invalid_request) listing every problem with its pointer in `body`.
// `study_tag` is added to every variant's tags.
StudyRequest parseStudyRequest(const nlohmann::json& body, const std::string& study_tag);

// Sets `pointer` (RFC 6901, into the full scene `filled`) to `value` in the merge patch
// `patch`: members the patch lacks on the way are copied from `filled`, so the patch stays a
// patch (a "fluid": null in it still removes the fluid). Returns false when `filled` has no
// such member.
bool setInPatch(nlohmann::json& patch, const nlohmann::json& filled, const std::string& pointer,
                const nlohmann::json& value);

}  // namespace mitralsph::server::jobs

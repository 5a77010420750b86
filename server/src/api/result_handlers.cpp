#include <charconv>
#include <chrono>
#include <fstream>
#include <sstream>

#include "api/api_context.hpp"
#include "api/job_json.hpp"
#include "http/byte_range.hpp"
#include "jobs/errors.hpp"

namespace mitralsph::server::api {

using http::Request;
using http::Response;
using jobs::ErrorKind;
using jobs::ServiceError;

namespace {

const std::vector<std::string> kFrameFields = {"position", "velocity", "pressure", "density",
                                               "kind",     "id",       "stress"};
const std::vector<std::string> kDefaultFrameFields = {"position", "velocity", "pressure",
                                                      "density",  "kind",     "id"};

std::optional<long> parseInt(const std::string& s) {
  long v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

std::vector<std::string> parseFields(const std::optional<std::string>& q) {
  if (!q || q->empty()) return kDefaultFrameFields;
  std::vector<std::string> out;
  std::stringstream ss(*q);
  std::string f;
  while (std::getline(ss, f, ',')) {
    if (f.empty()) continue;
    if (std::find(kFrameFields.begin(), kFrameFields.end(), f) == kFrameFields.end())
      throw ServiceError(ErrorKind::bad_request,
                         "Unknown field '" + f +
                             "'; fields are position, velocity, pressure, density, kind, id, "
                             "stress.",
                         {{"", "fields", "enum", "unknown field '" + f + "'"}});
    if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  }
  return out;
}

std::string fileEtag(const std::filesystem::path& p, std::uint64_t size) {
  const auto mtime = std::filesystem::last_write_time(p).time_since_epoch();
  return "\"" + std::to_string(size) + "-" +
         std::to_string(std::chrono::duration_cast<std::chrono::nanoseconds>(mtime).count()) + "\"";
}

}  // namespace

Response listSnapshots(ApiContext& c, const Request& r) {
  const std::string id = r.params.at("id");
  return Response::json(200, snapshotListJson(id, c.jobs.snapshots(id, r.tenant)));
}

Response getSnapshot(ApiContext& c, const Request& r) {
  const std::string id = r.params.at("id");
  const auto frame = parseInt(r.params.at("frame"));
  if (!frame || *frame < 0)
    throw ServiceError(ErrorKind::bad_request,
                       "The frame must be a non-negative integer, the index of "
                       "/snapshots/NNNNNN.",
                       {{"", "frame", "type", "got '" + r.params.at("frame") + "'"}});
  const auto fields = parseFields(r.queryParam("fields"));
  int stride = 1;
  if (auto s = r.queryParam("stride")) {
    const auto v = parseInt(*s);
    if (!v || *v < 1 || *v > 1000000)
      throw ServiceError(ErrorKind::bad_request, "stride must be an integer of at least 1.",
                         {{"", "stride", "minimum", "got '" + *s + "'"}});
    stride = static_cast<int>(*v);
  }
  std::vector<std::string> read = fields;
  if (stride > 1 && std::find(read.begin(), read.end(), "id") == read.end()) read.push_back("id");
  const auto arrays = c.jobs.frame(id, r.tenant, static_cast<int>(*frame), read);
  return Response::json(200, frameJson(arrays, fields, stride));
}

Response getResult(ApiContext& c, const Request& r) {
  const std::string id = r.params.at("id");
  const auto path = c.jobs.resultFile(id, r.tenant, false);
  const std::uint64_t size = std::filesystem::file_size(path);
  const std::string etag = fileEtag(path, size);
  if (auto inm = r.header("if-none-match"); inm && *inm == etag) {
    Response res = Response::empty(304);
    res.headers.set("ETag", etag);
    return res;
  }
  const auto d = http::decideRange(r.header("range").value_or(""),
                                   r.header("if-range").value_or(""), etag, size);
  if (d.result == http::RangeResult::unsatisfiable)
    throw ServiceError(
        ErrorKind::range_not_satisfiable,
        "The range lies outside the file, which has " + std::to_string(size) + " bytes.",
        {{"", "Range", "range", r.header("range").value_or("")}}, {{"size", size}});
  Response res;
  res.headers.set("Content-Type", "application/x-hdf5");
  res.headers.set("Accept-Ranges", "bytes");
  res.headers.set("ETag", etag);
  res.headers.set("Content-Disposition", "attachment; filename=\"" + id + ".h5\"");
  if (d.result == http::RangeResult::partial) {
    res.status = 206;
    res.file = http::FileSlice{path, d.range.first, d.range.length()};
    res.headers.set("Content-Range", "bytes " + std::to_string(d.range.first) + "-" +
                                         std::to_string(d.range.last) + "/" + std::to_string(size));
  } else {
    res.status = 200;
    res.file = http::FileSlice{path, 0, size};
  }
  return res;
}

Response getResultXdmf(ApiContext& c, const Request& r) {
  const std::string id = r.params.at("id");
  const auto path = c.jobs.resultFile(id, r.tenant, true);
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  Response res = Response::text(200, ss.str(), "application/xml");
  res.headers.set("Content-Disposition", "attachment; filename=\"" + id + ".xmf\"");
  return res;
}

}  // namespace mitralsph::server::api

#include "jobs/study_service.hpp"

#include <cstdio>
#include <random>

#include "jobs/errors.hpp"
#include "jobs/job_request.hpp"
#include "jobs/study_request.hpp"
#include "jobs/study_summary.hpp"

namespace mitralsph::server::jobs {

using nlohmann::json;

namespace {

std::string newStudyId() {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(rng()));
  return buf;
}

std::string describe(const json& assignment) {
  std::string out;
  for (const auto& [p, v] : assignment.items())
    out += (out.empty() ? "" : ", ") + p + " = " + v.dump();
  return out;
}

// A variant's job request failed: point its problems at the study body. A problem inside a
// swept member names the value that set it; any other scene problem lies in the base.
ServiceError inStudyTerms(const ServiceError& e, std::size_t index, const StudyVariant& v) {
  std::vector<FieldProblem> problems;
  for (FieldProblem p : e.problems()) {
    if (p.pointer.rfind("/scene", 0) == 0) {
      const std::string in_scene = p.pointer.substr(6);
      std::string mapped = "/base" + in_scene;
      for (const auto& [param, where] : v.value_pointer)
        if (in_scene == param || in_scene.rfind(param + "/", 0) == 0) mapped = where;
      p.pointer = mapped;
    }
    p.message =
        "variant " + std::to_string(index) + " (" + describe(v.assignment) + "): " + p.message;
    problems.push_back(std::move(p));
  }
  json extra = e.extra();
  extra["variant"] = index;
  extra["values"] = v.assignment;
  return ServiceError(e.kind(),
                      "Variant " + std::to_string(index) + " (" + describe(v.assignment) +
                          ") is not a job this server can run: " + e.what() +
                          " Nothing was queued.",
                      problems, extra);
}

}  // namespace

StudyCreated StudyService::create(const json& body, const std::optional<std::string>& key,
                                  const std::string& tenant) {
  if (jobs_.draining())
    throw ServiceError(ErrorKind::unavailable,
                       "The server is shutting down and takes no new studies; retry shortly.");
  const std::string id = newStudyId();
  const StudyRequest request = parseStudyRequest(body, "study:" + id);
  std::vector<storage::NewJob> prepared;
  prepared.reserve(request.variants.size());
  for (std::size_t i = 0; i < request.variants.size(); ++i) {
    try {
      prepared.push_back(jobs_.prepare(request.variants[i].job_body));
    } catch (const ServiceError& e) {
      throw inStudyTerms(e, i, request.variants[i]);
    }
  }

  storage::StudyRecord record;
  record.id = id;
  record.tenant = tenant;
  record.request = body;
  record.parameters = request.parameters;
  record.variants = static_cast<int>(request.variants.size());
  std::optional<storage::IdempotencyKey> idem;
  if (key) idem = storage::IdempotencyKey{*key, bodyHash(body)};
  const auto out = store_.insert(record, idem);
  if (out.key_mismatch)
    throw ServiceError(ErrorKind::idempotency_mismatch,
                       "This Idempotency-Key was used with another study body; use a new key for "
                       "a new study.",
                       {{"", "Idempotency-Key", "idempotency", "key reused with another body"}});
  if (out.replayed) return {view(out.study), true};

  // Every variant passed; the jobs are queued one by one. One refused here (a tenant quota
  // reached part-way, the server starting to shut down) undoes the study: its queued jobs are
  // cancelled and removed, so a study is created whole or not at all. They are held while
  // they are queued and released together when this returns or throws (after the undo), so an
  // executor that runs a study's jobs as one batch (a Slurm job array) never sees part of it.
  std::vector<std::string> queued;
  struct ReleaseHeld {
    JobService& jobs;
    const std::vector<std::string>& ids;
    ~ReleaseHeld() { jobs.releaseHeld(ids); }
  } release{jobs_, queued};
  try {
    for (std::size_t i = 0; i < prepared.size(); ++i) {
      const auto job = jobs_.enqueue(std::move(prepared[i]), std::nullopt, tenant, true);
      queued.push_back(job.job.id);
      store_.addJob(id, {static_cast<int>(i), job.job.id, request.variants[i].assignment, {}});
    }
  } catch (const ServiceError& e) {
    for (const std::string& job_id : queued) {
      try {
        jobs_.cancel(job_id, tenant);
        jobs_.remove(job_id, tenant);
      } catch (const ServiceError&) {
        // A worker took it already: it stays, cancelled, and is tagged with the study.
      }
    }
    store_.remove(id);
    throw ServiceError(e.kind(),
                       "Variant " + std::to_string(queued.size()) + " of " +
                           std::to_string(prepared.size()) + " could not be queued: " + e.what() +
                           " The study was not created.",
                       e.problems(), e.extra());
  }
  return {view(out.study), false};
}

storage::StudyRecord StudyService::mustGet(const std::string& id, const std::string& tenant) {
  auto s = store_.get(id);
  if (!s || s->tenant != tenant)
    throw ServiceError(ErrorKind::not_found, "There is no study '" + id + "'.");
  return *s;
}

StudyView StudyService::view(const storage::StudyRecord& study) {
  StudyView v{study, {}};
  for (const auto& r : store_.jobs(study.id)) {
    StudyJobView j{r.position, r.job_id, r.assignment, std::nullopt, nullptr};
    try {
      j.job = jobs_.get(r.job_id, study.tenant);
    } catch (const ServiceError& e) {
      if (e.kind() != ErrorKind::not_found) throw;
    }
    if (r.summary) {
      j.summary = *r.summary;
    } else if (j.job && j.job->status == JobStatus::succeeded) {
      // Computed once, on the first read after the job succeeded, and kept: a finished
      // result never changes, and the worker that wrote it stays free of study bookkeeping.
      try {
        json s = summarizeResult(jobs_.resultFile(r.job_id, study.tenant, false), j.job->scene);
        s["wall_s"] = j.job->wall_s;
        store_.saveSummary(study.id, r.position, s);
        j.summary = std::move(s);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "study %s: no summary for job %s: %s\n", study.id.c_str(),
                     r.job_id.c_str(), e.what());
      }
    }
    v.jobs.push_back(std::move(j));
  }
  return v;
}

StudyView StudyService::get(const std::string& id, const std::string& tenant) {
  return view(mustGet(id, tenant));
}

StudyView StudyService::cancel(const std::string& id, const std::string& tenant) {
  const auto study = mustGet(id, tenant);
  for (const auto& r : store_.jobs(id)) {
    try {
      const Job job = jobs_.get(r.job_id, tenant);
      if (!isFinal(job.status)) jobs_.cancel(r.job_id, tenant);
    } catch (const ServiceError& e) {
      // Gone, or it stopped between the read and the cancel: nothing left to cancel.
      if (e.kind() != ErrorKind::not_found && e.kind() != ErrorKind::conflict) throw;
    }
  }
  return view(study);
}

void StudyService::remove(const std::string& id, const std::string& tenant) {
  const auto study = mustGet(id, tenant);
  const auto records = store_.jobs(id);
  long unfinished = 0;
  for (const auto& r : records) {
    try {
      if (!isFinal(jobs_.get(r.job_id, tenant).status)) ++unfinished;
    } catch (const ServiceError& e) {
      if (e.kind() != ErrorKind::not_found) throw;
    }
  }
  if (unfinished > 0)
    throw ServiceError(ErrorKind::conflict,
                       std::to_string(unfinished) + " job(s) of the study have not stopped; " +
                           "cancel the study first (POST /v1/studies/" + id +
                           "/cancel), then delete it.",
                       {}, {{"unfinished_jobs", unfinished}});
  for (const auto& r : records) {
    try {
      jobs_.remove(r.job_id, tenant);
    } catch (const ServiceError& e) {
      if (e.kind() != ErrorKind::not_found) throw;
    }
  }
  store_.remove(id);
}

}  // namespace mitralsph::server::jobs

#include "jobs/quotas.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>

#include "jobs/errors.hpp"

namespace mitralsph::server::jobs {

namespace {
// Jobs end at times nobody knows in advance; a client polling this often loses little.
constexpr long kActiveJobsRetryS = 10;
}  // namespace

std::string utcDay() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02d", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday);
  return buf;
}

long secondsToUtcMidnight() {
  const std::time_t now = std::time(nullptr);
  return 86400 - static_cast<long>(now % 86400);
}

std::unique_lock<std::mutex> Quotas::admit(const std::string& tenant, double particle_steps) {
  std::unique_lock lock(mutex_);
  if (limits_.max_active_jobs > 0) {
    const long active = store_.activeJobs(tenant);
    if (active >= limits_.max_active_jobs)
      throw ServiceError(ErrorKind::quota_exceeded,
                         "Quota active_jobs: the tenant has " + std::to_string(active) +
                             " jobs queued or running, its limit is " +
                             std::to_string(limits_.max_active_jobs) +
                             "; retry when one has stopped.",
                         {},
                         {{"quota", "active_jobs"},
                          {"limit", limits_.max_active_jobs},
                          {"used", active},
                          {"retry_after_s", kActiveJobsRetryS}});
  }
  if (limits_.max_particle_steps_per_day > 0) {
    const double used = store_.particleSteps(tenant, utcDay());
    if (used + particle_steps > limits_.max_particle_steps_per_day) {
      char detail[320];
      std::snprintf(detail, sizeof detail,
                    "Quota particle_steps_per_day: the tenant has used %.4g of its %.4g "
                    "particle-steps today (UTC) and this job needs about %.4g; retry after "
                    "midnight UTC or submit a smaller job.",
                    used, limits_.max_particle_steps_per_day, particle_steps);
      throw ServiceError(ErrorKind::quota_exceeded, detail, {},
                         {{"quota", "particle_steps_per_day"},
                          {"limit", limits_.max_particle_steps_per_day},
                          {"used", used},
                          {"requested", particle_steps},
                          {"retry_after_s", secondsToUtcMidnight()}});
    }
  }
  return lock;
}

void Quotas::charge(const std::string& tenant, double particle_steps) {
  if (particle_steps > 0) store_.addParticleSteps(tenant, utcDay(), particle_steps);
}

}  // namespace mitralsph::server::jobs

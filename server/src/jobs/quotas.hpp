#pragma once
// Per-tenant quotas on submission: jobs queued or running at once, and particle-steps a UTC
// day (the scene's estimate, charged when the job is queued). Past one, the submission is
// refused with the quota's name and when to retry.
#include <mutex>
#include <string>

#include "storage/tenant_store.hpp"

namespace mitralsph::server::jobs {

struct QuotaLimits {
  long max_active_jobs = 0;               // 0: no limit
  double max_particle_steps_per_day = 0;  // 0: no limit
};

class Quotas {
 public:
  Quotas(storage::TenantStore& store, QuotaLimits limits) : store_(store), limits_(limits) {}
  // Throws ServiceError(quota_exceeded) when the job would exceed a quota; otherwise returns
  // a lock to hold until the job is stored and charged, so two submissions cannot both
  // take the last slot.
  std::unique_lock<std::mutex> admit(const std::string& tenant, double particle_steps);
  void charge(const std::string& tenant, double particle_steps);
  const QuotaLimits& limits() const { return limits_; }

 private:
  storage::TenantStore& store_;
  QuotaLimits limits_;
  std::mutex mutex_;
};

// Today as YYYY-MM-DD (UTC) and the seconds until the next UTC midnight.
std::string utcDay();
long secondsToUtcMidnight();

}  // namespace mitralsph::server::jobs

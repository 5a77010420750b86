#pragma once
// Runs one ticket with the solver in this process: resume from the checkpoint when there is
// one, else start over; observer calls become lifecycle reports.
#include <stop_token>

#include "jobs/executor.hpp"

namespace mitralsph::server::jobs {

struct LocalRunSettings {
  int threads_per_job = 1;
  double checkpoint_interval_s = 60;
};

// Never throws: every failure becomes a failed report.
RunReport runSimulation(const JobTicket& ticket, const LocalRunSettings& settings,
                        std::stop_token stop, JobLifecycle& lifecycle);

}  // namespace mitralsph::server::jobs

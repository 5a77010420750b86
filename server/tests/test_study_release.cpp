// A study's jobs reach an executor whole: a scheduler that submits a study as one batch (a
// Slurm job array) polls JobService::activeJobs() while studies are being created, and must
// never see a study's job released while its siblings are missing from the same snapshot (it
// would submit that job alone). Real SQLite file, real services, a polling thread.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <string>
#include <thread>

#include "jobs/event_hub.hpp"
#include "jobs/job_service.hpp"
#include "jobs/study_service.hpp"
#include "storage/job_files.hpp"
#include "storage/job_store.hpp"
#include "storage/study_store.hpp"

namespace mitralsph::server::jobs {
namespace {

TEST(StudyRelease, AnExecutorSeesAStudysJobsAllReleasedOrAllHeld) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mitralsph-study-release-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    storage::JobStore store(dir / "mitralsph.sqlite3");
    storage::StudyStore study_store(dir / "mitralsph.sqlite3");
    EventHub hub;
    JobService service(store, storage::JobFiles(dir), hub, ServiceConfig{});
    StudyService studies(service, study_store);

    constexpr int kStudies = 60, kJobsPerStudy = 3;
    std::atomic<bool> done{false};
    long snapshots = 0, released_seen = 0, violations = 0;
    std::string first_violation;
    // The poller checks each snapshot on its own: a released job of a study comes with all
    // of the study's jobs, none held, each tagged with the study.
    std::thread poller([&] {
      while (!done.load()) {
        std::map<std::string, int> released_per_study, all_per_study;
        const auto active = service.activeJobs();
        ++snapshots;
        for (const ActiveJob& a : active) {
          if (!a.study_id.empty()) ++all_per_study[a.study_id];
          if (a.held) continue;
          ++released_seen;
          if (a.study_id.empty()) {
            if (violations++ == 0) first_violation = "job " + a.ticket.id + " released untagged";
          } else {
            ++released_per_study[a.study_id];
          }
        }
        for (const auto& [study, n] : released_per_study)
          if (n != kJobsPerStudy || all_per_study[study] != kJobsPerStudy)
            if (violations++ == 0)
              first_violation = "study " + study + ": " + std::to_string(n) + " of " +
                                std::to_string(kJobsPerStudy) + " jobs released, " +
                                std::to_string(all_per_study[study]) + " in the snapshot";
      }
    });
    nlohmann::json body = {{"base", nlohmann::json::object()},
                           {"variants", nlohmann::json::array()}};
    for (int k = 0; k < kJobsPerStudy; ++k)
      body["variants"].push_back({{"/fluid/viscosity", 0.001 * (1 + k)}});
    for (int s = 0; s < kStudies; ++s) studies.create(body, std::nullopt, "default");
    done = true;
    poller.join();
    std::printf("%ld snapshots, %ld released jobs seen, %ld violations%s%s\n", snapshots,
                released_seen, violations, violations ? ": first " : "", first_violation.c_str());
    EXPECT_EQ(violations, 0) << first_violation;
    EXPECT_GT(released_seen, 0) << "the poller never saw a released study: it checked nothing";
    EXPECT_EQ(service.activeJobs().size(), std::size_t{kStudies * kJobsPerStudy});
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mitralsph::server::jobs

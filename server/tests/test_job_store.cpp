// The job store against a real SQLite file: queue order, the state machine, idempotency keys,
// events, paging, recovery after a crash.
#include <gtest/gtest.h>

#include <filesystem>

#include "jobs/page_token.hpp"
#include "storage/job_store.hpp"
#include "storage/study_store.hpp"

namespace mitralsph::server::storage {
namespace {

using jobs::JobStatus;

class JobStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mitralsph-store-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    store_ = std::make_unique<JobStore>(dir_ / "jobs.sqlite3");
  }
  void TearDown() override {
    store_.reset();
    std::filesystem::remove_all(dir_);
  }
  jobs::Job add(const std::string& id, int priority = 0, std::vector<std::string> tags = {}) {
    NewJob j;
    j.id = id;
    j.priority = priority;
    j.tags = std::move(tags);
    j.scene = {{"time", {{"end", 1.0}}}};
    return store_->insert(j, std::nullopt).job;
  }
  std::filesystem::path dir_;
  std::unique_ptr<JobStore> store_;
};

TEST_F(JobStoreTest, ClaimsByPriorityThenSubmission) {
  add("a", 0);
  add("b", 5);
  add("c", 5);
  EXPECT_EQ(store_->claimNext()->job.id, "b");
  EXPECT_EQ(store_->claimNext()->job.id, "c");
  EXPECT_EQ(store_->claimNext()->job.id, "a");
  EXPECT_FALSE(store_->claimNext());
  EXPECT_EQ(store_->get("a")->status, JobStatus::running);
  EXPECT_EQ(store_->get("a")->attempts, 1);
}

TEST_F(JobStoreTest, TheStateMachineRefusesChangesOfFinalJobs) {
  add("a");
  ASSERT_TRUE(store_->transition("a", JobStatus::cancelled, {}));
  EXPECT_FALSE(store_->transition("a", JobStatus::running, {}));
  EXPECT_FALSE(store_->transition("a", JobStatus::succeeded, {}));
  EXPECT_EQ(store_->get("a")->status, JobStatus::cancelled);
  EXPECT_FALSE(store_->get("a")->finished_at.empty());
  EXPECT_FALSE(jobs::canTransition(JobStatus::queued, JobStatus::succeeded));
  EXPECT_TRUE(jobs::canTransition(JobStatus::running, JobStatus::queued));
}

TEST_F(JobStoreTest, IdempotencyKeysReplayOrRefuse) {
  NewJob j;
  j.id = "first";
  j.scene = nlohmann::json::object();
  auto a = store_->insert(j, IdempotencyKey{"k", "h1"});
  EXPECT_FALSE(a.replayed);
  j.id = "second";
  auto b = store_->insert(j, IdempotencyKey{"k", "h1"});
  EXPECT_TRUE(b.replayed);
  EXPECT_EQ(b.job.id, "first");
  auto c = store_->insert(j, IdempotencyKey{"k", "h2"});
  EXPECT_TRUE(c.key_mismatch);
  EXPECT_FALSE(store_->get("second"));
}

TEST_F(JobStoreTest, EventsAreNumberedAndReplayable) {
  add("a");
  store_->claimNext();
  store_->recordProgress("a", {0.5, 0.1, 10, 100, 1.0});
  store_->recordFrame("a", {0, 0.0, 0});
  store_->transition("a", JobStatus::succeeded, {});
  const auto all = store_->eventsAfter("a", 0, 100);
  ASSERT_EQ(all.size(), 5u);  // queued, running, progress, snapshot, succeeded
  EXPECT_EQ(all[2].type, "progress");
  EXPECT_EQ(all[3].type, "snapshot");
  EXPECT_EQ(all[4].data["status"], "succeeded");
  const auto later = store_->eventsAfter("a", all[2].id, 100);
  EXPECT_EQ(later.size(), 2u);
  EXPECT_EQ(store_->get("a")->frames, 1);
  EXPECT_DOUBLE_EQ(store_->get("a")->progress.fraction, 1.0);
}

TEST_F(JobStoreTest, PagesAndFilters) {
  for (int i = 0; i < 5; ++i) add("j" + std::to_string(i), 0, {i % 2 ? "odd" : "even"});
  jobs::JobFilter all;
  auto p1 = store_->list(all, 2, std::nullopt);
  ASSERT_EQ(p1.jobs.size(), 2u);
  EXPECT_EQ(p1.jobs[0].id, "j4");
  ASSERT_TRUE(p1.next_before_seq);
  auto p2 = store_->list(all, 2, p1.next_before_seq);
  EXPECT_EQ(p2.jobs[0].id, "j2");
  auto p3 = store_->list(all, 2, p2.next_before_seq);
  EXPECT_EQ(p3.jobs.size(), 1u);
  EXPECT_FALSE(p3.next_before_seq);
  jobs::JobFilter odd;
  odd.tag = "odd";
  EXPECT_EQ(store_->list(odd, 10, std::nullopt).jobs.size(), 2u);
  jobs::JobFilter other_tenant;
  other_tenant.tenant = "t2";
  EXPECT_TRUE(store_->list(other_tenant, 10, std::nullopt).jobs.empty());
}

TEST_F(JobStoreTest, RunningJobsSurviveARestartAsQueued) {
  add("a");
  add("b");
  store_->claimNext();
  store_->claimNext();
  store_->requestCancel("b");
  store_.reset();
  store_ = std::make_unique<JobStore>(dir_ / "jobs.sqlite3");
  const auto changes = store_->requeueInterrupted();
  EXPECT_EQ(changes.size(), 2u);
  EXPECT_EQ(store_->get("a")->status, JobStatus::queued);
  EXPECT_EQ(store_->get("b")->status, JobStatus::cancelled);
}

TEST_F(JobStoreTest, KeepsTheSchedulersIdAndShowsActiveJobsWithTheirStudy) {
  add("a");
  add("b");
  EXPECT_EQ(store_->get("a")->scheduler_job_id, "");
  EXPECT_FALSE(store_->get("a")->scheduler_task);
  const long version = store_->get("a")->version;
  store_->setSchedulerId("a", "41", 3);
  store_->setSchedulerId("b", "40", std::nullopt);
  const auto a = store_->get("a");
  EXPECT_EQ(a->scheduler_job_id, "41");
  EXPECT_EQ(a->scheduler_task, 3);
  EXPECT_EQ(a->version, version);  // no change a client could see
  EXPECT_FALSE(store_->get("b")->scheduler_task);
  // The study table is the study store's; a row in it is what makes "a" a study's job.
  StudyStore studies(dir_ / "jobs.sqlite3");
  StudyRecord s;
  s.id = "s1";
  s.variants = 1;
  studies.insert(s, std::nullopt);
  studies.addJob("s1", {0, "a", nlohmann::json::object(), {}});
  const auto active = store_->active();
  ASSERT_EQ(active.size(), 2u);
  EXPECT_EQ(active[0].job.id, "a");
  EXPECT_EQ(active[0].study_id, "s1");
  EXPECT_EQ(active[0].job.scheduler_task, 3);
  EXPECT_EQ(active[1].study_id, "");
}

TEST_F(JobStoreTest, RemoveDeletesEverything) {
  add("a");
  EXPECT_TRUE(store_->remove("a"));
  EXPECT_FALSE(store_->get("a"));
  EXPECT_TRUE(store_->eventsAfter("a", 0, 10).empty());
  EXPECT_FALSE(store_->remove("a"));
}

TEST(PageToken, RoundTripsAndRefusesForgeries) {
  EXPECT_EQ(jobs::decodePageToken(jobs::encodePageToken(12345)), 12345);
  EXPECT_FALSE(jobs::decodePageToken("garbage!"));
  EXPECT_FALSE(jobs::decodePageToken("djE6"));  // "v1:" with no number
}

}  // namespace
}  // namespace mitralsph::server::storage

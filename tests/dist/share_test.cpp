// dist::share with threads as ranks: a fake team (a mailbox in memory, as MPI's messages to
// rank 0) and jobs whose results are files, as the prediction cache's entries. What is checked
// is share.hpp's contract: every job is run once, a stored job is never run again, a rank that
// dies mid-job loses only that job (left for the caller's ordinary pass), and rank 0 hears
// every rank's events and reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include "draftlab/core/file.hpp"
#include "draftlab/dist/share.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using draftlab::dist::Event;
using draftlab::dist::Message;
using draftlab::dist::RankReport;

namespace {

fs::path fresh_dir(const std::string& name) { return draftlab::testing::fresh_scratch_dir("dist/" + name); }

struct Mailbox {
  std::mutex m;
  std::condition_variable cv;
  std::deque<Message> lines;
};

class FakeTeam : public draftlab::dist::Team {
 public:
  FakeTeam(Mailbox& box, int rank, int size) : box_(box), rank_(rank), size_(size) {}
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::string host() const override { return "host" + std::to_string(rank_); }
  void post(const std::string& text) override {
    const std::lock_guard<std::mutex> hold(box_.m);
    box_.lines.push_back({rank_, text});
    box_.cv.notify_all();
  }
  // The first line from one of `from`, as MPI_Iprobe by source finds it.
  std::optional<Message> receive(double wait_s, const std::vector<int>& from) override {
    std::unique_lock<std::mutex> hold(box_.m);
    auto first = [&] {
      return std::find_if(box_.lines.begin(), box_.lines.end(), [&](const Message& m) {
        return std::find(from.begin(), from.end(), m.from_rank) != from.end();
      });
    };
    box_.cv.wait_for(hold, std::chrono::duration<double>(wait_s), [&] { return first() != box_.lines.end(); });
    const auto it = first();
    if (it == box_.lines.end()) return std::nullopt;
    Message m = *it;
    box_.lines.erase(it);
    return m;
  }
  bool receive_from_thread() const override { return true; }

 private:
  Mailbox& box_;
  int rank_;
  int size_;
};

// Not a std::exception, so share does not catch it: the rank's thread ends mid-job with the
// job's lock released on the way out, as the kernel releases a killed process's locks.
struct Death {};

// Jobs whose results are files in `dir`; runs[j] counts how often job j was started.
class FileJobs : public draftlab::dist::Jobs {
 public:
  FileJobs(fs::path dir, int n, std::vector<std::atomic<int>>& runs) : dir_(std::move(dir)), n_(n), runs_(runs) {}
  int count() const override { return n_; }
  bool stored(int job) const override { return fs::exists(result(job)); }
  fs::path lock_file(int job) const override { return dir_ / (std::to_string(job) + ".lock"); }
  void run(int job) override {
    ++runs_[static_cast<std::size_t>(job)];
    ++started_;
    if (die_on_ == started_) {
      died_in_ = job;
      throw Death{};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    draftlab::write_file_replacing(result(job), "result " + std::to_string(job) + "\n");
  }
  void prepare(int rank, int size) override { prepared_ = {rank, size}; }
  std::string note() const override { return "ran " + std::to_string(started_); }
  fs::path result(int job) const { return dir_ / (std::to_string(job) + ".txt"); }
  int die_on_ = 0;  // the rank dies in its n-th job (0: never)
  int died_in_ = -1;
  std::pair<int, int> prepared_{-1, -1};

 private:
  fs::path dir_;
  int n_;
  std::vector<std::atomic<int>>& runs_;
  int started_ = 0;
};

// Two ranks (threads of this process) on one mailbox, each with its own view of the same n jobs
// in dir; runs counts every job's starts over both.
struct TwoRanks {
  TwoRanks(const fs::path& dir, int n, std::vector<std::atomic<int>>& runs) : j0(dir, n, runs), j1(dir, n, runs) {}
  Mailbox box;
  FakeTeam t0{box, 0, 2}, t1{box, 1, 2};
  FileJobs j0, j1;
};

}  // namespace

TEST(Share, TwoRanksRunEveryJobOnceAndRankZeroHearsBoth) {
  const auto dir = fresh_dir("once");
  const int n = 9;
  std::vector<std::atomic<int>> runs(n);
  TwoRanks two(dir, n, runs);
  std::vector<Event> heard;
  draftlab::dist::ShareResult r1;
  std::thread rank1([&] { r1 = draftlab::dist::share(two.t1, two.j1); });
  const auto r0 = draftlab::dist::share(two.t0, two.j0, [&](const Event& e) { heard.push_back(e); });
  rank1.join();
  std::set<int> done;
  for (int j = 0; j < n; ++j) {
    EXPECT_EQ(runs[static_cast<std::size_t>(j)], 1) << "job " << j;
    EXPECT_TRUE(two.j0.stored(j));
  }
  ASSERT_EQ(r0.ranks.size(), 2u);
  EXPECT_TRUE(r0.silent_ranks.empty());
  EXPECT_EQ(r0.ranks[1].host, "host1");
  EXPECT_EQ(r0.ranks[1].note, "ran " + std::to_string(r1.mine.jobs_run.size()));
  for (const auto& r : r0.ranks) {
    EXPECT_FALSE(r.jobs_run.empty()) << "rank " << r.rank << " ran nothing";  // 9 jobs of 30 ms each
    for (int j : r.jobs_run) EXPECT_TRUE(done.insert(j).second) << "job " << j << " reported twice";
  }
  EXPECT_EQ(done.size(), static_cast<std::size_t>(n));
  // Each rank starts with its own jobs (i mod 2).
  EXPECT_EQ(r0.ranks[0].jobs_run.front(), 0);
  EXPECT_EQ(r0.ranks[1].jobs_run.front(), 1);
  EXPECT_EQ(two.j0.prepared_, std::make_pair(0, 2));
  EXPECT_EQ(two.j1.prepared_, std::make_pair(1, 2));
  int finished = 0;
  std::set<int> from;
  for (const auto& e : heard)
    if (e.kind == Event::Kind::finished) ++finished, from.insert(e.rank);
  EXPECT_EQ(finished, n);
  EXPECT_EQ(from, (std::set<int>{0, 1}));
}

TEST(Share, StoredJobsAreNotRunAgain) {
  const auto dir = fresh_dir("resume");
  const int n = 6;
  std::vector<std::atomic<int>> runs(n);
  for (int j : {0, 1, 4}) std::ofstream(dir / (std::to_string(j) + ".txt")) << "result\n";
  TwoRanks two(dir, n, runs);
  std::thread rank1([&] { (void)draftlab::dist::share(two.t1, two.j1); });
  const auto r0 = draftlab::dist::share(two.t0, two.j0);
  rank1.join();
  EXPECT_EQ(r0.stored_at_start, 3);
  for (int j = 0; j < n; ++j) EXPECT_EQ(runs[static_cast<std::size_t>(j)], (j == 0 || j == 1 || j == 4) ? 0 : 1);
}

TEST(Share, ARankThatDiesLosesOnlyItsCurrentJobWhichRankZeroTakesOver) {
  const auto dir = fresh_dir("death");
  const int n = 8;
  std::vector<std::atomic<int>> runs(n);
  TwoRanks two(dir, n, runs);
  two.j1.die_on_ = 2;  // rank 1 dies in its second job (its own are 1, 3, 5, 7)
  std::thread rank1([&] {
    try {
      (void)draftlab::dist::share(two.t1, two.j1);
    } catch (const Death&) {
    }
  });
  const auto r0 = draftlab::dist::share(two.t0, two.j0, {}, 0.5);
  rank1.join();
  ASSERT_GE(two.j1.died_in_, 0);
  EXPECT_EQ(r0.silent_ranks, std::vector<int>{1});
  // The dead rank's lock went with it: rank 0, coming round to its jobs, ran that one again.
  for (int j = 0; j < n; ++j) {
    EXPECT_TRUE(two.j0.stored(j)) << "job " << j;
    EXPECT_EQ(runs[static_cast<std::size_t>(j)], j == two.j1.died_in_ ? 2 : 1) << "job " << j;
  }
  const auto& mine = r0.ranks.at(0).jobs_run;
  EXPECT_NE(std::find(mine.begin(), mine.end(), two.j1.died_in_), mine.end());
}

// As under mpirun, which ends every rank when one dies: a rerun runs only what was not stored.
TEST(Share, ARerunAfterEveryRankDiedRunsOnlyTheInterruptedJobs) {
  const auto dir = fresh_dir("rerun");
  const int n = 8;
  std::vector<std::atomic<int>> runs(n);
  {
    TwoRanks two(dir, n, runs);
    two.j0.die_on_ = 3;
    two.j1.die_on_ = 3;
    std::thread rank1([&] {
      try {
        (void)draftlab::dist::share(two.t1, two.j1);
      } catch (const Death&) {
      }
    });
    EXPECT_THROW((void)draftlab::dist::share(two.t0, two.j0, {}, 0.1), Death);
    rank1.join();
  }
  int stored = 0;
  for (int j = 0; j < n; ++j) stored += fs::exists(dir / (std::to_string(j) + ".txt")) ? 1 : 0;
  EXPECT_EQ(stored, 4);  // two jobs each before the third killed them
  const std::vector<int> first(runs.begin(), runs.end());
  TwoRanks rerun_ranks(dir, n, runs);
  std::thread again([&] { (void)draftlab::dist::share(rerun_ranks.t1, rerun_ranks.j1); });
  const auto rerun = draftlab::dist::share(rerun_ranks.t0, rerun_ranks.j0);
  again.join();
  EXPECT_EQ(rerun.stored_at_start, 4);
  int interrupted = 0;
  for (int j = 0; j < n; ++j) {
    EXPECT_TRUE(rerun_ranks.j0.stored(j)) << "job " << j;
    const int before = first[static_cast<std::size_t>(j)];
    const int now = runs[static_cast<std::size_t>(j)];
    // A job stored by the first run is never run again; an interrupted one (started, not
    // stored) or an untouched one is run once more.
    if (fs::exists(dir / (std::to_string(j) + ".txt")) && before == 1 && now == 1) continue;
    EXPECT_EQ(now, before + 1) << "job " << j;
    interrupted += before;
  }
  EXPECT_EQ(interrupted, 2);  // one per rank
  int ran = 0;
  for (const auto& r : rerun.ranks) ran += static_cast<int>(r.jobs_run.size());
  EXPECT_EQ(ran, 4);
}

TEST(Share, OneRankLeavesTheWorkToTheCallersPass) {
  const auto dir = fresh_dir("one");
  std::vector<std::atomic<int>> runs(3);
  FileJobs jobs(dir, 3, runs);
  const auto team = draftlab::dist::one_rank();
  const auto r = draftlab::dist::share(*team, jobs);
  EXPECT_TRUE(r.mine.jobs_run.empty());
  for (int j = 0; j < 3; ++j) EXPECT_EQ(runs[static_cast<std::size_t>(j)], 0);
}

TEST(Share, ReportsAndEventsSurviveTheirText) {
  RankReport r;
  r.rank = 3;
  r.host = "node07";
  r.jobs_run = {4, 9, 11};
  r.prepare_s = 12.5;
  r.run_s = 0.1;
  r.wait_s = 3;
  r.wall_s = 100.25;
  r.note = "making beds 1 min, passes 3 min";
  r.failure = "two\nlines";
  const RankReport back = draftlab::dist::report_from_text(draftlab::dist::to_text(r));
  EXPECT_EQ(back.rank, 3);
  EXPECT_EQ(back.host, "node07");
  EXPECT_EQ(back.jobs_run, r.jobs_run);
  EXPECT_EQ(back.prepare_s, 12.5);
  EXPECT_EQ(back.run_s, 0.1);  // shortest round-trip text: the same double
  EXPECT_EQ(back.wall_s, 100.25);
  EXPECT_EQ(back.note, r.note);
  EXPECT_EQ(back.failure, "two lines");
  const Event e{.rank = 1, .kind = Event::Kind::finished, .job = 7, .seconds = 61.5};
  const Event eb = draftlab::dist::event_from_text(draftlab::dist::to_text(e));
  EXPECT_EQ(eb.rank, 1);
  EXPECT_EQ(eb.kind, Event::Kind::finished);
  EXPECT_EQ(eb.job, 7);
  EXPECT_EQ(eb.seconds, 61.5);
  EXPECT_THROW(draftlab::dist::report_from_text("event\nrank=1\n"), std::runtime_error);
  EXPECT_THROW(draftlab::dist::report_from_text("report\nrank=x\n"), std::runtime_error);
}

// The loop's two DEM stages: two shares one after the other on one team. Rank 1 may post its
// second share's lines while rank 0 still waits in the first; each share hears only its own.
TEST(Share, TwoSharesInARowEachHearTheirOwnRanksLines) {
  const auto dir_a = fresh_dir("stage_a");
  const auto dir_b = fresh_dir("stage_b");
  const int n = 5;
  std::vector<std::atomic<int>> runs_a(n), runs_b(n);
  Mailbox box;
  FakeTeam t0(box, 0, 2), t1(box, 1, 2);
  FileJobs a0(dir_a, n, runs_a), a1(dir_a, n, runs_a), b0(dir_b, n, runs_b), b1(dir_b, n, runs_b);
  std::thread rank1([&] {
    (void)draftlab::dist::share(t1, a1, {}, 30, true);
    (void)draftlab::dist::share(t1, b1, {}, 30, true);
  });
  int finished_a = 0, finished_b = 0;
  const auto ra = draftlab::dist::share(t0, a0, [&](const Event& e) { finished_a += e.kind == Event::Kind::finished; });
  const auto rb = draftlab::dist::share(t0, b0, [&](const Event& e) { finished_b += e.kind == Event::Kind::finished; });
  rank1.join();
  EXPECT_EQ(finished_a, n);
  EXPECT_EQ(finished_b, n);
  EXPECT_TRUE(ra.silent_ranks.empty());
  EXPECT_TRUE(rb.silent_ranks.empty());
  ASSERT_EQ(ra.ranks.size(), 2u);
  ASSERT_EQ(rb.ranks.size(), 2u);
  EXPECT_EQ(ra.ranks[1].jobs_run.size() + ra.ranks[0].jobs_run.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(rb.ranks[1].jobs_run.size() + rb.ranks[0].jobs_run.size(), static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    EXPECT_EQ(runs_a[static_cast<std::size_t>(j)], 1);
    EXPECT_EQ(runs_b[static_cast<std::size_t>(j)], 1);
  }
}

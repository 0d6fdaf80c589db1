#pragma once
// Sharing a study's independent jobs among the ranks of a team. A job's result is a file (a
// prediction cache entry), so one rank's result is every rank's, a rerun skips what is stored,
// and a job is run under its lock file (core's FileLock): whoever holds the lock is at it, and a
// rank that dies drops its lock with the job unfinished. Each rank first takes its own jobs (job
// i is rank i mod N's), then any job nobody has stored or is running. Rank 0 then waits for every
// held lock, so afterwards each job is stored, or its holder died and the caller's ordinary pass
// (which computes what is missing) does it: a dead rank loses only its current job.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "draftlab/dist/team.hpp"

namespace draftlab::dist {

class Jobs {
 public:
  virtual ~Jobs() = default;
  virtual int count() const = 0;
  virtual bool stored(int job) const = 0;
  virtual std::filesystem::path lock_file(int job) const = 0;
  // Computes job's result and stores it.
  virtual void run(int job) = 0;
  // What every job needs once, shared out first (a DEM bed: rank r makes beds r, r + N, ...).
  virtual void prepare(int /*rank*/, int /*size*/) {}
  // A line on where this rank's time went, for its report.
  virtual std::string note() const { return {}; }
};

struct Event {
  enum class Kind { preparing, started, finished, failed };
  int rank = 0;
  Kind kind = Kind::started;
  int job = -1;
  double seconds = 0;  // finished: the job's wall time
  std::string text;    // failed: the error
};

// One rank's account of its share.
struct RankReport {
  int rank = 0;
  std::string host;
  std::vector<int> jobs_run;
  double prepare_s = 0;
  double run_s = 0;
  double wait_s = 0;  // rank 0: waiting for the others' last jobs
  double wall_s = 0;
  std::string note;
  std::string failure;  // a job's error: the rank stopped there
};
std::string to_text(const RankReport& r);
RankReport report_from_text(const std::string& text);  // std::runtime_error when malformed
std::string to_text(const Event& e);
Event event_from_text(const std::string& text);

struct ShareResult {
  int stored_at_start = 0;          // jobs already stored when rank 0 began (a rerun's cache)
  RankReport mine;
  std::vector<RankReport> ranks;    // rank 0: every report that came, by rank (its own too)
  std::vector<int> silent_ranks;    // rank 0: ranks that sent no report (died)
};

// A team of one does nothing here: the caller's ordinary pass is the whole study. On rank 0,
// on_event hears every rank's events (its own and, as they come, the others'), one at a time.
// report_wait_s: how long rank 0 waits, once every lock is free, for reports still on their way.
// every_rank_waits: the other ranks too wait for every lock before returning, so that all go on
// to a next stage that reads every result (the loop's fits between its two DEM stages).
ShareResult share(Team& team, Jobs& jobs, const std::function<void(const Event&)>& on_event = {},
                  double report_wait_s = 30, bool every_rank_waits = false);

}  // namespace draftlab::dist

#include "ranks.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "draftlab/scenario/cache.hpp"

namespace draftlab::app {

namespace {

std::string seconds_text(double s) {
  std::ostringstream o;
  const long t = std::lround(s);
  if (t >= 3600) o << t / 3600 << " h " << (t % 3600) / 60 << " min";
  else if (t >= 60) o << t / 60 << " min " << t % 60 << " s";
  else o << t << " s";
  return o.str();
}

std::string treatment_text(const Treatment& t) {
  std::ostringstream o;
  o << scenario::key_number(t.speed_kph) << " km/h, rake " << scenario::key_number(t.rake_deg) << ", depth "
    << scenario::key_number(t.working_depth_cm()) << " cm";
  return o.str();
}

// The study's distinct treatments as jobs: a job's result is its prediction cache entry.
class DemJobs : public dist::Jobs {
 public:
  DemJobs(const scenario::DemDraftModel& model, std::vector<Treatment> treatments, const Soil& soil)
      : model_(model), treatments_(std::move(treatments)), soil_(soil), start_(model.stats()) {}
  int count() const override { return static_cast<int>(treatments_.size()); }
  bool stored(int job) const override { return model_.cached(at(job)); }
  std::filesystem::path lock_file(int job) const override {
    auto p = model_.cache_entry(at(job));
    p += ".lock";
    return p;
  }
  void run(int job) override { (void)model_.predict(at(job), soil_); }
  void prepare(int rank, int size) override {
    std::filesystem::create_directories(model_.cache_entry(at(0)).parent_path());
    for (int b = rank; b < model_.beds(); b += size) model_.make_bed(b);
  }
  std::string note() const override {
    const auto s = model_.stats();
    std::ostringstream o;
    o << "making beds " << seconds_text(s.bed_wall_s - start_.bed_wall_s) << ", passes "
      << seconds_text(s.pass_wall_s - start_.pass_wall_s);
    return o.str();
  }
  const Treatment& at(int job) const { return treatments_.at(static_cast<std::size_t>(job)); }

 private:
  const scenario::DemDraftModel& model_;
  std::vector<Treatment> treatments_;
  Soil soil_;
  scenario::DemModelStats start_;
};

// Rank 0's one study line: every rank's treatments as they finish, the count, elapsed and ETA.
// On a terminal it is redrawn in place; in a log (a batch job's output) a line per treatment.
class StudyLine {
 public:
  StudyLine(const DemJobs& jobs, int size, int stored) : jobs_(jobs), size_(size), done_(stored) {}
  void operator()(const dist::Event& e) {
    using K = dist::Event::Kind;
    std::ostringstream what;
    if (e.kind == K::preparing) {
      return;
    } else if (e.kind == K::started) {
      running_[e.rank] = e.job;
      what << "rank " << e.rank << " started " << treatment_text(jobs_.at(e.job));
    } else if (e.kind == K::finished) {
      running_.erase(e.rank);
      ++done_, ++ran_, run_s_ += e.seconds;
      what << "rank " << e.rank << " simulated " << treatment_text(jobs_.at(e.job)) << " in "
           << seconds_text(e.seconds);
    } else {
      running_.erase(e.rank);
      what << "rank " << e.rank << " failed: " << e.text;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::ostringstream line;
    line << (tty_ ? "\r" : "") << "[dem " << done_ << "/" << jobs_.count() << ", " << size_ << " ranks, "
         << running_.size() << " running] " << what.str() << "; elapsed " << seconds_text(elapsed);
    const int left = jobs_.count() - done_;
    if (ran_ > 0 && left > 0)
      line << ", ETA " << seconds_text(run_s_ / ran_ * std::ceil(static_cast<double>(left) / size_));
    line << (tty_ ? "\x1b[K" : "\n");
    if (tty_ || e.kind != K::started) {
      std::fputs(line.str().c_str(), stderr);
      std::fflush(stderr);
    }
  }

 private:
  const DemJobs& jobs_;
  int size_;
  int done_;
  int ran_ = 0;
  double run_s_ = 0;
  std::map<int, int> running_;
  bool tty_ = isatty(fileno(stderr)) != 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

dist::Team& team() {
  static const std::unique_ptr<dist::Team> t = [] {
#ifdef DRAFTLAB_MPI
    if (auto world = dist::mpi_world()) return world;
#endif
    return dist::one_rank();
  }();
  return *t;
}

std::FILE* rank0_stderr() { return team().root() ? stderr : nullptr; }

DemShare::DemShare(const SelectedModel& m, const char* command) : model_(m), command_(command) {}

bool DemShare::run(const std::vector<Treatment>& treatments, const Soil& soil) {
  if (!model_.dem) return true;
  const auto distinct = distinct_treatments(treatments);
  treatments_ = static_cast<int>(distinct.size());
  if (team().size() == 1 || distinct.empty()) return true;
  DemJobs jobs(*model_.dem, distinct, soil);
  std::unique_ptr<StudyLine> line;
  if (team().root()) {
    int stored = 0;
    for (int j = 0; j < jobs.count(); ++j) stored += jobs.stored(j) ? 1 : 0;
    line = std::make_unique<StudyLine>(jobs, team().size(), stored);
  }
  result_ = dist::share(team(), jobs, [&](const dist::Event& e) {
    if (line) (*line)(e);
  });
  before_pass_ = model_.dem->stats();
  return team().root();
}

void DemShare::report(std::FILE* to) const {
  if (!model_.dem || !to) return;
  const bool tty = isatty(fileno(to)) != 0;
  if (team().size() == 1) {
    std::fprintf(to, "%s[dem] %s\n", tty ? "\r\x1b[K" : "", model_.dem->summary().c_str());
    report_cache_use(model_, command_, to);
    return;
  }
  // Rank 0's own pass simulated whatever a dead rank left; the rest came from the cache.
  const auto after = model_.dem->stats();
  int simulated = after.computed - before_pass_.computed;
  for (const auto& r : result_.ranks) simulated += static_cast<int>(r.jobs_run.size());
  double wall = 0;
  for (const auto& r : result_.ranks) wall = std::max(wall, r.wall_s);
  std::fprintf(to, "%s[dem] %d treatments (%d %s each) on %d ranks: %d simulated, %d cached; done in %s\n",
               tty ? "\r\x1b[K" : "", treatments_, model_.dem->beds(), model_.dem->beds() == 1 ? "bed" : "beds",
               team().size(), simulated, result_.stored_at_start, seconds_text(wall).c_str());
  for (const auto& r : result_.ranks) {
    std::fprintf(to, "[dem] rank %d (%s): %zu simulated in %s (%s); beds phase %s, waiting at the end %s, %s in all%s%s\n",
                 r.rank, r.host.c_str(), r.jobs_run.size(), seconds_text(r.run_s).c_str(), r.note.c_str(),
                 seconds_text(r.prepare_s).c_str(), seconds_text(r.wait_s).c_str(), seconds_text(r.wall_s).c_str(),
                 r.failure.empty() ? "" : "; failed: ", r.failure.c_str());
  }
  for (const int r : result_.silent_ranks)
    std::fprintf(to, "[dem] rank %d sent no report (it died?): rank 0 simulated what it left\n", r);
  std::fprintf(to, "draftlab %s: dem: %d simulated, %d from the cache\n", command_, simulated,
               treatments_ - simulated);
}

}  // namespace draftlab::app

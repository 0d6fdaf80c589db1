#include "ranks.hpp"

#include <chrono>
#include <functional>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "draftlab/core/time.hpp"
#include "draftlab/scenario/cache.hpp"
#include "progress.hpp"

namespace draftlab::app {

namespace {

std::string treatment_text(const Treatment& t) {
  std::ostringstream o;
  o << scenario::key_number(t.speed_kph) << " km/h, rake " << scenario::key_number(t.rake_deg) << ", depth "
    << scenario::key_number(t.working_depth_cm()) << " cm";
  return o.str();
}

// The study's distinct treatments (of one model, or of several: the loop's bed per strength) as
// jobs: a job's result is its prediction cache entry.
class DemJobs : public dist::Jobs {
 public:
  DemJobs(const std::vector<DemWork>& work, const Soil& soil) : soil_(soil) {
    for (const auto& w : work) {
      models_.push_back(w.model);
      start_.push_back(w.model->stats());
      for (const auto& t : distinct_treatments(w.treatments)) jobs_.emplace_back(w.model, t);
    }
  }
  int count() const override { return static_cast<int>(jobs_.size()); }
  bool stored(int job) const override { return model_of(job).cached(at(job)); }
  std::filesystem::path lock_file(int job) const override {
    auto p = model_of(job).cache_entry(at(job));
    p += ".lock";
    return p;
  }
  void run(int job) override {
    try {
      (void)model_of(job).predict(at(job), soil_);
    } catch (const PredictionNotReady&) {
      // Cached as not ready: rank 0's table reports it, and this rank goes on with the others.
    }
  }
  // Every model's beds, numbered across the models: rank r makes r, r + N, ...
  void prepare(int rank, int size) override {
    // The lock files go beside the entries: every rank makes the folders before its first lock.
    if (jobs_.empty()) return;
    for (const auto* m : models_) std::filesystem::create_directories(m->cache_entry(jobs_.front().second).parent_path());
    int k = 0;
    for (const auto* m : models_)
      for (int b = 0; b < m->beds(); ++b, ++k)
        if (k % size == rank) m->make_bed(b);
  }
  std::string note() const override {
    double bed_s = 0, pass_s = 0;
    for (std::size_t i = 0; i < models_.size(); ++i) {
      bed_s += models_[i]->stats().bed_wall_s - start_[i].bed_wall_s;
      pass_s += models_[i]->stats().pass_wall_s - start_[i].pass_wall_s;
    }
    return "making beds " + duration_text(bed_s) + ", passes " + duration_text(pass_s);
  }
  const Treatment& at(int job) const { return jobs_.at(static_cast<std::size_t>(job)).second; }
  const scenario::DemDraftModel& model_of(int job) const { return *jobs_.at(static_cast<std::size_t>(job)).first; }
 private:
  std::vector<std::pair<const scenario::DemDraftModel*, Treatment>> jobs_;
  std::vector<const scenario::DemDraftModel*> models_;
  std::vector<scenario::DemModelStats> start_;
  Soil soil_;
};

// Rank 0's one study line: every rank's jobs as they finish, the count, elapsed and ETA. On a
// terminal it is redrawn in place; in a log (a batch job's output) a line per job.
class StudyLine {
 public:
  StudyLine(std::string what, int count, std::function<std::string(int)> label, int size, int stored)
      : what_(std::move(what)), count_(count), label_(std::move(label)), size_(size), done_(stored) {}
  void operator()(const dist::Event& e) {
    using K = dist::Event::Kind;
    std::ostringstream what;
    if (e.kind == K::preparing) {
      return;
    } else if (e.kind == K::started) {
      running_[e.rank] = e.job;
      what << "rank " << e.rank << " started " << label_(e.job);
    } else if (e.kind == K::finished) {
      running_.erase(e.rank);
      ++done_, ++ran_, run_s_ += e.seconds;
      what << "rank " << e.rank << " simulated " << label_(e.job) << " in " << duration_text(e.seconds);
    } else {
      running_.erase(e.rank);
      what << "rank " << e.rank << " failed: " << e.text;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::ostringstream line;
    line << "[" << what_ << " " << done_ << "/" << count_ << ", " << size_ << " ranks, " << running_.size()
         << " running] " << what.str() << "; elapsed " << duration_text(elapsed);
    const int left = count_ - done_;
    if (ran_ > 0 && left > 0)
      line << ", ETA " << duration_text(run_s_ / ran_ * std::ceil(static_cast<double>(left) / size_));
    if (status_.drawing()) {
      status_.show(line.str());
    } else if (e.kind != K::started) {
      std::fprintf(stderr, "%s\n", line.str().c_str());
      std::fflush(stderr);
    }
  }

 private:
  std::string what_;
  int count_;
  std::function<std::string(int)> label_;
  int size_;
  int done_;
  int ran_ = 0;
  double run_s_ = 0;
  std::map<int, int> running_;
  ProgressLine status_{stderr};
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace

std::filesystem::path CachedJobs::lock_file(int job) const {
  auto p = scenario::PredictionCache(*dir_).entry_path(key(job));
  p += ".lock";
  return p;
}

void CachedJobs::prepare(int, int) { std::filesystem::create_directories(*dir_); }

std::optional<CachedJobs::Values> CachedJobs::find(const std::string& k) const {
  if (!dir_) return std::nullopt;
  return scenario::PredictionCache(*dir_).find(k);
}

void CachedJobs::store(const std::string& k, const Values& values) const {
  if (dir_) scenario::PredictionCache(*dir_).store(k, values);
}

dist::Team& team() { return dist::world(); }

std::FILE* rank0_stderr() { return team().root() ? stderr : nullptr; }

dist::ShareResult share_jobs(dist::Jobs& jobs, const std::string& what, const std::function<std::string(int)>& label,
                             bool every_rank_waits) {
  if (team().size() == 1) return {};
  std::unique_ptr<StudyLine> line;
  if (team().root()) {
    int stored = 0;
    for (int j = 0; j < jobs.count(); ++j) stored += jobs.stored(j) ? 1 : 0;
    line = std::make_unique<StudyLine>(what, jobs.count(), label, team().size(), stored);
  }
  return dist::share(
      team(), jobs, [&](const dist::Event& e) {
        if (line) (*line)(e);
      },
      30, every_rank_waits);
}

void print_rank_reports(std::FILE* to, const std::string& what, const dist::ShareResult& r, const char* prepare_phase) {
  if (!to) return;
  for (const auto& one : r.ranks)
    std::fprintf(to, "[%s] rank %d (%s): %zu simulated in %s%s%s%s; %s%s%swaiting at the end %s, %s in all%s%s\n",
                 what.c_str(), one.rank, one.host.c_str(), one.jobs_run.size(), duration_text(one.run_s).c_str(),
                 one.note.empty() ? "" : " (", one.note.c_str(), one.note.empty() ? "" : ")",
                 prepare_phase ? prepare_phase : "", prepare_phase ? " " : "",
                 prepare_phase ? (duration_text(one.prepare_s) + ", ").c_str() : "", duration_text(one.wait_s).c_str(),
                 duration_text(one.wall_s).c_str(), one.failure.empty() ? "" : "; failed: ", one.failure.c_str());
  for (const int silent : r.silent_ranks)
    std::fprintf(to, "[%s] rank %d sent no report (it died?): rank 0 simulated what it left\n", what.c_str(), silent);
}

DemShare::DemShare(const SelectedModel& m, const char* command) : model_(m), command_(command) {}

bool DemShare::run(const std::vector<Treatment>& treatments, const Soil& soil) {
  if (!model_.dem) return true;
  share({{model_.dem, treatments}}, soil, false);
  return team().root();
}

void DemShare::run_all(const std::vector<DemWork>& work, const Soil& soil) { share(work, soil, true); }

void DemShare::share(const std::vector<DemWork>& work, const Soil& soil, bool every_rank_waits) {
  DemJobs jobs(work, soil);
  treatments_ = jobs.count();
  if (team().size() == 1 || jobs.count() == 0) return;
  result_ = share_jobs(jobs, "dem", [&](int j) { return treatment_text(jobs.at(j)); }, every_rank_waits);
  shared_ = true;
  models_.clear();
  before_pass_ = 0;
  for (const auto& w : work) models_.push_back(w.model), before_pass_ += w.model->stats().computed;
}

void DemShare::report(std::FILE* to, OneRank one_rank) const {
  if (!model_.dem || !to) return;
  const char* clear = ProgressLine(to).clear_prefix();
  if (team().size() == 1) {
    if (one_rank == OneRank::summary_and_cache_use)
      std::fprintf(to, "%s[dem] %s\n", clear, model_.dem->summary().c_str());
    if (one_rank != OneRank::nothing) report_cache_use(model_, command_, to);
    return;
  }
  if (!shared_) return;
  // Rank 0's own pass simulated whatever a dead rank left; the rest came from the cache.
  int simulated = -before_pass_;
  for (const auto* m : models_) simulated += m->stats().computed;
  for (const auto& r : result_.ranks) simulated += static_cast<int>(r.jobs_run.size());
  double wall = 0;
  for (const auto& r : result_.ranks) wall = std::max(wall, r.wall_s);
  std::fprintf(to, "%s[dem] %d treatments (%d %s each) on %d ranks: %d simulated, %d cached; done in %s\n",
               clear, treatments_, model_.dem->beds(), model_.dem->beds() == 1 ? "bed" : "beds",
               team().size(), simulated, result_.stored_at_start, duration_text(wall).c_str());
  print_rank_reports(to, "dem", result_, "beds phase");
  std::fprintf(to, "draftlab %s: dem: %d simulated, %d from the cache\n", command_, simulated,
               treatments_ - simulated);
}

}  // namespace draftlab::app

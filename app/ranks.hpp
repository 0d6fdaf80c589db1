#pragma once
// The command line's ranks: `mpirun -np N draftlab predict --model dem ...` (MPI build) shares
// the study's distinct treatments among N processes through the prediction cache
// (draftlab/dist/share.hpp); rank 0 then writes the output from the cache as one rank would.
// A run not started by mpirun or srun, or the MPI-free build, is one rank and shares nothing.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "draftlab/core/treatment.hpp"
#include "draftlab/dist/share.hpp"
#include "draftlab/dist/team.hpp"
#include "model_catalogue.hpp"

namespace draftlab::app {

// This process's team (dist::world(): MPI_Init on first use when started by mpirun/srun in the
// MPI build).
dist::Team& team();

// Where this rank's notes go: stderr on rank 0, nowhere on the others (one copy of each note).
std::FILE* rank0_stderr();

// One DEM model's treatments, a part of a stage shared among the ranks.
struct DemWork {
  const scenario::DemDraftModel* model = nullptr;
  std::vector<Treatment> treatments;
};

// Jobs whose results are prediction cache entries (the calibrations' runs, --cache DIR): a job is
// stored when the entry of its key is, and its lock lies beside the entry. Without a folder (one
// rank, no --cache) nothing is found or kept.
class CachedJobs : public dist::Jobs {
 public:
  explicit CachedJobs(std::optional<std::filesystem::path> dir) : dir_(std::move(dir)) {}
  bool stored(int job) const override { return find(key(job)).has_value(); }
  std::filesystem::path lock_file(int job) const override;
  void prepare(int, int) override;

 protected:
  using Values = std::map<std::string, double>;
  virtual std::string key(int job) const = 0;
  std::optional<Values> find(const std::string& key) const;
  void store(const std::string& key, const Values& values) const;

 private:
  std::optional<std::filesystem::path> dir_;
};

// Shares any jobs (the calibrate grid's runs) with rank 0's study line ("[WHAT k/n, ...]",
// label(job) naming a job); a team of one shares nothing (the caller's own pass does it all).
dist::ShareResult share_jobs(dist::Jobs& jobs, const std::string& what, const std::function<std::string(int)>& label,
                             bool every_rank_waits = false);
// A line per rank on where its time went, and one per rank that sent no report; prepare_phase
// names the time of Jobs::prepare when it is worth a figure ("beds phase": making beds or waiting
// for the others').
void print_rank_reports(std::FILE* to, const std::string& what, const dist::ShareResult& r,
                        const char* prepare_phase = nullptr);

class DemShare {
 public:
  DemShare(const SelectedModel& m, const char* command);
  // The DEM's share of this rank (nothing with one rank). False on a rank other than 0, whose
  // work is then done (its results are in the cache): the command returns 0 without output.
  bool run(const std::vector<Treatment>& treatments, const Soil& soil);
  // Several models' treatments (the loop's bed per strength ratio), every rank returning once
  // every result is stored, so that all go on to the next stage alike.
  void run_all(const std::vector<DemWork>& work, const Soil& soil);
  // After rank 0's ordinary pass: one rank prints the model's summary and its cache use as
  // before; several print the study's total and a line per rank on where its time went.
  // What one rank prints (the loop's stages printed less than predict, and still do).
  enum class OneRank { summary_and_cache_use, cache_use, nothing };
  void report(std::FILE* to = stderr, OneRank one_rank = OneRank::summary_and_cache_use) const;

 private:
  void share(const std::vector<DemWork>& work, const Soil& soil, bool every_rank_waits);
  const SelectedModel& model_;
  const char* command_;
  int treatments_ = 0;
  bool shared_ = false;
  dist::ShareResult result_;
  std::vector<const scenario::DemDraftModel*> models_;
  int before_pass_ = 0;  // the models' simulations after the share, before rank 0's own pass
};

}  // namespace draftlab::app

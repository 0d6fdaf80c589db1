#pragma once
// The command line's ranks: `mpirun -np N draftlab predict --model dem ...` (MPI build) shares
// the study's distinct treatments among N processes through the prediction cache
// (draftlab/dist/share.hpp); rank 0 then writes the output from the cache as one rank would.
// A run not started by mpirun or srun, or the MPI-free build, is one rank and shares nothing.
#include <cstdio>
#include <vector>

#include "draftlab/core/treatment.hpp"
#include "draftlab/dist/share.hpp"
#include "draftlab/dist/team.hpp"
#include "model_catalogue.hpp"

namespace draftlab::app {

// This process's team (MPI_Init on first use when started by mpirun/srun in the MPI build).
dist::Team& team();

// Where this rank's notes go: stderr on rank 0, nowhere on the others (one copy of each note).
std::FILE* rank0_stderr();

class DemShare {
 public:
  DemShare(const SelectedModel& m, const char* command);
  // The DEM's share of this rank (nothing with one rank). False on a rank other than 0, whose
  // work is then done (its results are in the cache): the command returns 0 without output.
  bool run(const std::vector<Treatment>& treatments, const Soil& soil);
  // After rank 0's ordinary pass: one rank prints the model's summary and its cache use as
  // before; several print the study's total and a line per rank on where its time went.
  void report(std::FILE* to = stderr) const;

 private:
  const SelectedModel& model_;
  const char* command_;
  int treatments_ = 0;
  dist::ShareResult result_;
  scenario::DemModelStats before_pass_;  // rank 0's stats after its share, before its own pass
};

}  // namespace draftlab::app

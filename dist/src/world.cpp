#include <errno.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

#include "draftlab/dist/team.hpp"

namespace draftlab::dist {

Team& world() {
  static const std::unique_ptr<Team> t = []() -> std::unique_ptr<Team> {
#ifdef DRAFTLAB_MPI
    if (auto w = mpi_world()) return w;
#endif
    // mpirun's or srun's processes that MPI does not reach (an MPI-free build, srun without
    // --mpi=pmix) would each run the whole study: the first says so.
    const auto env = [](const char* name) { return std::string(std::getenv(name) ? std::getenv(name) : ""); };
    for (const auto& [size, rank] : {std::pair{"OMPI_COMM_WORLD_SIZE", "OMPI_COMM_WORLD_RANK"},
                                     std::pair{"SLURM_STEP_NUM_TASKS", "SLURM_PROCID"}})
      if (std::atoi(env(size).c_str()) > 1 && env(rank) == "0") {
        std::fprintf(stderr,
                     "%s: %s processes were started, but no MPI reaches this one (a build with "
                     "-DDRAFTLAB_MPI=ON; under Slurm srun --mpi=pmix): each runs the whole study alone\n",
                     program_invocation_short_name, env(size).c_str());
        break;
      }
    return one_rank();
  }();
  return *t;
}

}  // namespace draftlab::dist

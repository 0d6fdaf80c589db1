#pragma once
// The processes that share a study: one rank (the MPI-free build, or a run not started by mpirun
// or srun) or MPI_COMM_WORLD (the MPI build). Ranks other than 0 only post lines to rank 0
// (progress, their report); the results themselves travel through the prediction cache's files,
// so no rank waits on another's messages to be correct, and a dead rank stalls nobody.
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace draftlab::dist {

struct Message {
  int from_rank = 0;
  std::string text;
};

class Team {
 public:
  virtual ~Team() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual std::string host() const = 0;
  // A line for rank 0 (a rank other than 0; rank 0 hears its own news directly).
  virtual void post(const std::string& text) = 0;
  // Rank 0: the next line one of the ranks `from` posted, waiting up to wait_s; nullopt when none
  // came. (A rank's lines arrive in the order it posted them; a caller that has a rank's last line
  // of one share leaves that rank out, so no line of its next share is taken early.)
  virtual std::optional<Message> receive(double wait_s, const std::vector<int>& from) = 0;
  // Whether rank 0 may call receive from a second thread while its first one computes (and
  // calls nothing of the team), to show the others' progress as it comes.
  virtual bool receive_from_thread() const = 0;
  bool root() const { return rank() == 0; }
};

// This process's team, made on first use and kept to the program's end: MPI_COMM_WORLD when the
// MPI build's process was started by mpirun, mpiexec or srun (mpi_world), else this process alone
// (when a launcher started several processes that MPI does not reach, the first says on stderr
// that each runs the whole study alone). The one owner: the command line and the bench programs.
Team& world();

// This process alone.
std::unique_ptr<Team> one_rank();

// MPI build only (the dist_mpi part of draftlab::dist): MPI_COMM_WORLD when this process was started by mpirun,
// mpiexec or srun (MPI_Init here, MPI_Finalize when the team is destroyed), else nullptr, so that
// a plain `draftlab ...` never starts MPI.
std::unique_ptr<Team> mpi_world();

}  // namespace draftlab::dist

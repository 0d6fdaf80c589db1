#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <vector>

#include "draftlab/dist/team.hpp"

namespace draftlab::dist {

namespace {

constexpr int kTag = 24;  // the one kind of message: a line for rank 0

// The launchers' own variables: mpirun/mpiexec (Open MPI), srun (PMIx or PMI-2).
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

class World : public Team {
 public:
  World() {
    int provided = MPI_THREAD_SINGLE;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
    // Only rank 0's listener calls MPI while its main thread computes: serialized is enough.
    threads_ = provided >= MPI_THREAD_SERIALIZED;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    char name[MPI_MAX_PROCESSOR_NAME] = {};
    int length = 0;
    MPI_Get_processor_name(name, &length);
    host_.assign(name, static_cast<std::size_t>(length));
  }
  ~World() override { MPI_Finalize(); }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::string host() const override { return host_; }
  void post(const std::string& text) override {
    check(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kTag, MPI_COMM_WORLD), "MPI_Send");
  }
  std::optional<Message> receive(double wait_s, const std::vector<int>& from) override {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
    for (;;) {
      int flag = 0;
      MPI_Status status;
      for (std::size_t i = 0; i < from.size() && !flag; ++i)
        check(MPI_Iprobe(from[i], kTag, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
      if (flag) {
        int count = 0;
        MPI_Get_count(&status, MPI_CHAR, &count);
        std::vector<char> buf(static_cast<std::size_t>(count));
        check(MPI_Recv(buf.data(), count, MPI_CHAR, status.MPI_SOURCE, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
              "MPI_Recv");
        return Message{status.MPI_SOURCE, std::string(buf.begin(), buf.end())};
      }
      if (std::chrono::steady_clock::now() >= until) return std::nullopt;
      // Probing in a tight loop would take a core from the simulation beside it.
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  bool receive_from_thread() const override { return threads_; }

 private:
  int rank_ = 0;
  int size_ = 1;
  bool threads_ = false;
  std::string host_;
};

}  // namespace

std::unique_ptr<Team> mpi_world() {
  if (!launched_by_mpi()) return nullptr;
  return std::make_unique<World>();
}

}  // namespace draftlab::dist

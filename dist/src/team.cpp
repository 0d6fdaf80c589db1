#include <unistd.h>

#include "draftlab/dist/team.hpp"

namespace draftlab::dist {

namespace {

class OneRank : public Team {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::string host() const override {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0) return "localhost";
    return name;
  }
  void post(const std::string&) override {}  // rank 0 hears itself directly
  std::optional<Message> receive(double, const std::vector<int>&) override { return std::nullopt; }
  bool receive_from_thread() const override { return true; }
};

}  // namespace

std::unique_ptr<Team> one_rank() { return std::make_unique<OneRank>(); }

}  // namespace draftlab::dist

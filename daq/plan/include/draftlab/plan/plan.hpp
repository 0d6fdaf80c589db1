#pragma once
// The run sheet of a factorial randomised complete block design, randomised as the thesis
// did it (4.2.2): the runs of each rake angle (every depth x speed x block) drawn in random
// order, one rake angle after another. Seedable and reproducible on any platform.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace draftlab::plan {

struct Levels {
  std::vector<double> rakes_deg = {30, 45, 60, 75};
  std::vector<double> depths_cm = {15, 25, 40};
  std::vector<double> speeds_kph = {3, 5};
  int blocks = 4;
  double width_cm = 5.0;
  bool rolling_first = true;  // a dry run with the tine lifted opens the sheet (thesis 4.2.1)
};

struct Row {
  int run_order = 0;  // 1-based
  std::string kind;   // "rolling" or "run"
  int block = 0;      // 0 on the rolling row
  double speed_kph = 0, rake_deg = 0, depth_cm = 0, width_cm = 0;
};

// Throws draftlab::InputError (field named) for empty levels or a non-positive block count.
std::vector<Row> make_plan(const Levels& levels, std::uint64_t seed);

// CSV whose line 1 is the header (R, pandas, Excel read it as it is; the seed goes to the
// command's FILE.meta.json): run_order,kind,block,speed_kph,rake_deg,depth_cm,width_cm.
// The rolling row leaves its treatment fields empty, as the replay manifest does.
std::string to_csv(const std::vector<Row>& rows);

// Uniform integer in [0, n) from a 64-bit Mersenne Twister by rejection (no modulo bias),
// defined here so the sheet does not depend on the standard library's distributions.
class Draw {
 public:
  explicit Draw(std::uint64_t seed);
  std::uint64_t below(std::uint64_t n);

 private:
  std::mt19937_64 engine_;  // its output sequence is fixed by the standard
};

}  // namespace draftlab::plan

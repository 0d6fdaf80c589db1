// msi-sim --pty --link: the link is removed however the simulator ends, so a logger reopening
// it never follows a stale link onto the next program to get that pty number.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "child.hpp"

using draftlab::testing::Child;
using draftlab::testing::wait_until;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

fs::path scratch(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("draftlab-link-" + tag + "-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool link_exists(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() == fs::file_type::symlink;
}

std::string write_profile(const fs::path& dir, double duration_s) {
  const fs::path p = dir / "profile.json";
  std::ofstream(p) << R"({"rate_hz": 50, "runs": [{"block": 1, "speed_kph": 3, "rake_deg": 45, "depth_cm": 20,
      "duration_s": )" << duration_s << R"(, "truth": {"steady_kN": 2.0, "noise_sd_kN": 0.1}}]})";
  return p.string();
}

}  // namespace

// Before: SIGTERM and SIGHUP (and SIGINT) killed msi-sim with its link left behind.
class PtyLinkSignal : public ::testing::TestWithParam<int> {};

TEST_P(PtyLinkSignal, IsRemovedWhenASignalEndsTheSimulator) {
  const int signo = GetParam();
  const fs::path dir = scratch(std::to_string(signo));
  const fs::path link = dir / "usb-MSI_8000-if00";
  Child sim(MSI_SIM_EXE, {"--pty", "--loop", "--profile", write_profile(dir, 2.0), "--link", link.string()});
  ASSERT_TRUE(wait_until([&] { return link_exists(link); }, 10s)) << sim.err();
  std::this_thread::sleep_for(200ms);
  sim.signal(signo);
  EXPECT_EQ(sim.wait(5s), 128 + signo) << sim.err();
  EXPECT_FALSE(link_exists(link));
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Signals, PtyLinkSignal, ::testing::Values(SIGINT, SIGTERM, SIGHUP),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return std::string(param.param == SIGINT    ? "Sigint"
                                              : param.param == SIGTERM ? "Sigterm"
                                                                       : "Sighup");
                         });

TEST(PtyLink, IsRemovedAtTheNormalEndAndAfterAVanishing) {
  const fs::path dir = scratch("end");
  const fs::path link = dir / "usb-MSI_8000-if00";
  Child sim(MSI_SIM_EXE, {"--pty", "--profile", write_profile(dir, 0.6), "--link", link.string(), "--vanish-at",
                          "0.2", "--vanish-for", "0.2"});
  ASSERT_TRUE(wait_until([&] { return link_exists(link); }, 10s)) << sim.err();
  EXPECT_EQ(sim.wait(10s), 0) << sim.err();
  EXPECT_FALSE(link_exists(link));
  EXPECT_NE(sim.out().find("vanished"), std::string::npos) << sim.out();
  fs::remove_all(dir);
}

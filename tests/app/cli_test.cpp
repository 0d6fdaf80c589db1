#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run_process.hpp"

using draftlab::testing::run_process;

TEST(Cli, VersionPrintsTheProjectVersion) {
  auto r = run_process(DRAFTLAB_EXE, {"--version"});
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_EQ(r.out.rfind("draftlab ", 0), 0u);
}

TEST(Cli, HelpListsEverySubcommandAndEachHasHelp) {
  auto r = run_process(DRAFTLAB_EXE, {"--help"});
  ASSERT_EQ(r.exit_status, 0);
  std::size_t listed = 0;
  auto at = r.out.find("Commands:");
  ASSERT_NE(at, std::string::npos);
  std::istringstream lines(r.out.substr(at));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line) && line.rfind("  ", 0) == 0) {
    std::string name = line.substr(2, line.find(' ', 2) - 2);
    auto h = run_process(DRAFTLAB_EXE, {name, "--help"});
    EXPECT_EQ(h.exit_status, 0) << name;
    EXPECT_NE(h.out.find("--help"), std::string::npos) << name;
    // Qt names the program "<executable_name>" when there is no QCoreApplication object.
    EXPECT_EQ(h.out.rfind("Usage: draftlab " + name + " ", 0), 0u) << h.out.substr(0, 80);
    ++listed;
  }
  EXPECT_GT(listed, 0u);
}

TEST(Cli, UnknownCommandIsBadInput) {
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {"frobnicate"}).exit_status, 2);
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {}).exit_status, 2);
}

TEST(Cli, NonNumericOptionIsBadInputNamingTheOption) {
  auto r = run_process(DRAFTLAB_EXE, {"units", "--draft-kN", "lots"});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("--draft-kN"), std::string::npos);
}

// 2 kN on the 5 cm thesis tine is 0.4 kN/cm; at 3.6 km/h (1 m/s) it is 2 kW.
TEST(Cli, UnitsConvertsDraft) {
  auto r = run_process(DRAFTLAB_EXE, {"units", "--draft-kN", "2", "--speed-kph", "3.6"});
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_NE(r.out.find("specific_draft_kN_per_cm=0.4"), std::string::npos);
  EXPECT_NE(r.out.find("drawbar_power_kW=2"), std::string::npos);
}

// The main job of the README on the embedded thesis data. The EDEM row's RMSE 0.0995 kN/cm and
// R^2 0.986 are the thesis's (section 5.5) and the R oracle's (shared/oracle-thesis regression.csv).
TEST(Cli, StudyRunsTheThesisEndToEnd) {
  const std::string out = std::string(DRAFTLAB_BINARY_DIR) + "/test-study";
  auto r = run_process(DRAFTLAB_EXE, {"study", "--out", out});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_NE(r.out.find("96 runs"), std::string::npos);
  EXPECT_NE(r.out.find("(thesis: EDEM),96,0.0995,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(".986"), std::string::npos);
  // Its floor and lack of fit: R, tests/stats/reference/replicate_noise/make_replicate_noise.R
  // (floor_rmse 0.09601, lack_rms 0.02615, F 0.22255 on 24 and 72 df, p_closer 6.2446e-05).
  EXPECT_NE(r.out.find("(thesis: EDEM),96,0.0995,0.0583,-0.0062,0.9860,0.9931,0.0960,0.0262,0.2226,24:72,1,6.24e-05"),
            std::string::npos)
      << r.out;
  for (const char* f : {"/stats.txt", "/stats.json", "/model_errors.csv", "/predicted_mckyes.csv",
                        "/report_analytical/index.html", "/report_file_predicted/index.html",
                        "/loop_analytical.json", "/loop_file_predicted.json", "/loop_analytical/index.html"})
    EXPECT_TRUE(std::ifstream(out + f).good()) << f;
}

TEST(Cli, StudyOnAMissingFileIsBadInput) {
  auto r = run_process(DRAFTLAB_EXE, {"study", "--measured", "/nonexistent.csv", "--out", "/tmp/x-study"});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("/nonexistent.csv"), std::string::npos);
}

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

const std::string kAppendixB = std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv";

}  // namespace

// Every numeric option goes through one parser that refuses nan, inf and overflow (which pass
// any "< min" check) and values outside the option's range, naming the option, exit 2.
TEST(Cli, NonFiniteAndOutOfRangeOptionsAreBadInputNamingTheOption) {
  const std::string dir = std::string(DRAFTLAB_BINARY_DIR) + "/tests/app";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"units", "--draft-kN", "nan"}, "--draft-kN"},
      {{"units", "--draft-kN", "2", "--speed-kph", "inf"}, "--speed-kph"},
      {{"units", "--draft-kN", "1e999"}, "--draft-kN"},
      {{"export", "--db", dir + "/none.db", "--csv", dir + "/x.csv", "--rolling-kN", "nan"}, "--rolling-kN"},
      {{"runs", "--db", dir + "/none.db", "--rolling-kN", "-inf"}, "--rolling-kN"},
      {{"runs", "--db", dir + "/none.db", "--rolling-kN", "5000"}, "--rolling-kN"},
      {{"runs", "--db", dir + "/none.db", "--filter-window", "nan"}, "--filter-window"},
      {{"replay", "--db", dir + "/none.db", "--manifest", "m.csv", "--nominal-hz", "nan"}, "--nominal-hz"},
      {{"replay", "--db", dir + "/none.db", "--manifest", "m.csv", "--frozen-s", "inf"}, "--frozen-s"},
      {{"plan", "--out", dir + "/p.csv", "--width-cm", "inf"}, "--width-cm"},
      {{"plan", "--out", dir + "/p.csv", "--blocks", "2.5"}, "--blocks"},
      {{"plan", "--out", dir + "/p.csv", "--depths", "15,nan"}, "--depths"},
      {{"log", "--db", dir + "/none.db", "--port", "/dev/null", "--kind", "rolling", "--commit-ms", "nan"},
       "--commit-ms"},
      {{"log", "--db", dir + "/none.db", "--port", "/dev/null", "--kind", "rolling", "--duration", "inf"},
       "--duration"},
  };
  for (const auto& [args, option] : cases) {
    auto r = run_process(DRAFTLAB_EXE, args);
    EXPECT_EQ(r.exit_status, 2) << args[0] << " " << option << ": " << r.err;
    EXPECT_NE(r.err.find("field '" + option + "'"), std::string::npos) << r.err;
  }
}

// A measured value of 1e300 squares to inf: before, stats ended in a Boost error (exit 1) and
// compare drew infinite axes. It is refused where it is read, naming file, line and field.
TEST(Cli, AbsurdValueInAMeasuredFileIsBadInputNamingFileLineAndField) {
  std::string text = slurp(kAppendixB);
  // Line 6 of the file is its fifth run; its measured value becomes 1e300.
  std::size_t at = 0;
  for (int i = 0; i < 5; ++i) at = text.find('\n', at) + 1;
  const std::string header = text.substr(0, text.find('\n'));
  int col = 0;
  for (std::size_t i = 0; i < header.find("measured_kN_per_cm"); ++i) col += header[i] == ',';
  std::size_t cell = at;
  for (int i = 0; i < col; ++i) cell = text.find(',', cell) + 1;
  text.replace(cell, text.find_first_of(",\n", cell) - cell, "1e300");
  const std::string path = std::string(DRAFTLAB_BINARY_DIR) + "/tests/app/huge.csv";
  write(path, text);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"stats", "--csv", path},
        std::vector<std::string>{"compare", "--measured", path, "--predicted", kAppendixB, "--html",
                                 std::string(DRAFTLAB_BINARY_DIR) + "/tests/app/huge_report"}}) {
    auto r = run_process(DRAFTLAB_EXE, args);
    EXPECT_EQ(r.exit_status, 2) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("huge.csv:6: field 'measured_kN_per_cm'"), std::string::npos) << r.err;
  }
}

// Predictions of the thesis treatments from the file as Excel saves it (a BOM; or ';', decimal
// commas and capitalised names) are those from the plain file: the block column is not lost.
TEST(Cli, PredictAndLoopReadSpreadsheetCsvAsThePlainFile) {
  const std::string dir = std::string(DRAFTLAB_BINARY_DIR) + "/tests/app";
  const std::string plain = slurp(kAppendixB);
  write(dir + "/bom.csv", "\xEF\xBB\xBF" + plain);
  std::string excel = plain;
  for (auto& c : excel) c = c == ',' ? ';' : c == '.' ? ',' : c;
  excel.replace(0, 5, "BLOCK");
  write(dir + "/excel.csv", excel);
  auto want = run_process(DRAFTLAB_EXE, {"predict", "--treatments", kAppendixB, "--out", "-"});
  ASSERT_EQ(want.exit_status, 0) << want.err;
  ASSERT_NE(want.out.find("\n4,5,75,40,"), std::string::npos) << want.out.substr(0, 300);  // block 4 is there
  for (const char* file : {"/bom.csv", "/excel.csv"}) {
    auto got = run_process(DRAFTLAB_EXE, {"predict", "--treatments", dir + file, "--out", "-"});
    ASSERT_EQ(got.exit_status, 0) << got.err;
    EXPECT_EQ(got.out, want.out) << file;
  }
  auto loop_plain = run_process(DRAFTLAB_EXE, {"loop", "--measured", kAppendixB, "--model", "analytical", "--json",
                                               dir + "/loop_plain.json"});
  ASSERT_EQ(loop_plain.exit_status, 0) << loop_plain.err;
  auto loop_bom = run_process(DRAFTLAB_EXE, {"loop", "--measured", dir + "/bom.csv", "--model", "analytical",
                                             "--json", dir + "/loop_bom.json"});
  ASSERT_EQ(loop_bom.exit_status, 0) << loop_bom.err;
  EXPECT_EQ(slurp(dir + "/loop_bom.json"), slurp(dir + "/loop_plain.json"));
}

TEST(Cli, MissingColumnShowsTheHeaderAsRead) {
  const std::string path = std::string(DRAFTLAB_BINARY_DIR) + "/tests/app/nodepth.csv";
  write(path, "block,speed_kph,rake_deg,Depth\n1,3,30,15\n");
  auto r = run_process(DRAFTLAB_EXE, {"predict", "--treatments", path, "--out", "-"});
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("nodepth.csv: field 'depth_cm': required column is missing; the header as read: \"block\", "
                       "\"speed_kph\", \"rake_deg\", \"Depth\""),
            std::string::npos)
      << r.err;
}

TEST(Cli, HelpCommandShowsThatCommandsHelp) {
  auto r = run_process(DRAFTLAB_EXE, {"help", "plan"});
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_EQ(r.out.rfind("Usage: draftlab plan ", 0), 0u) << r.out.substr(0, 80);
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {"help", "frobnicate"}).exit_status, 2);
}

// Qt's --help-all lists Qt's own options, and Qt warns about XDG_RUNTIME_DIR when a report
// draws its figures: neither is the user's business.
TEST(Cli, NoQtOptionOrWarningReachesTheUser) {
  auto h = run_process(DRAFTLAB_EXE, {"compare", "--help"});
  EXPECT_EQ(h.out.find("--help-all"), std::string::npos) << h.out;
  EXPECT_EQ(run_process(DRAFTLAB_EXE, {"compare", "--help-all"}).exit_status, 2);
  unsetenv("XDG_RUNTIME_DIR");
  auto r = run_process(DRAFTLAB_EXE, {"compare", "--measured", kAppendixB, "--predicted", kAppendixB, "--html",
                                      std::string(DRAFTLAB_BINARY_DIR) + "/tests/app/qt_report"});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  EXPECT_EQ(r.err.find("XDG_RUNTIME_DIR"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("QStandardPaths"), std::string::npos) << r.err;
}

TEST(Cli, AnOutputThatIsAFolderIsBadInputNamingIt) {
  const std::string dir = std::string(DRAFTLAB_BINARY_DIR) + "/tests/app";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"plan", "--out", dir}, std::vector<std::string>{"predict", "--treatments", kAppendixB,
                                                                                  "--out", dir},
        std::vector<std::string>{"plan", "--out", dir + "/no/such/folder/plan.csv"}}) {
    auto r = run_process(DRAFTLAB_EXE, args);
    EXPECT_EQ(r.exit_status, 2) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find(args.back() + ": field '--out': "), std::string::npos) << r.err;
  }
}

// `cmake --install` puts the binary, the study's data, the man page and the bash completion
// under the prefix; the installed binary finds its data there, a lone copy says where it looked,
// DRAFTLAB_DATA_DIR overrides both, and no path of the source tree is compiled into the binary.
TEST(Cli, InstalledBinaryFindsItsDataAndNoSourcePathIsCompiledIn) {
  namespace fs = std::filesystem;
  const fs::path prefix = fs::path(DRAFTLAB_BINARY_DIR) / "tests" / "app" / "prefix";
  fs::remove_all(prefix);
  auto inst = run_process(CMAKE_COMMAND, {"--install", DRAFTLAB_BINARY_DIR, "--prefix", prefix.string()});
  ASSERT_EQ(inst.exit_status, 0) << inst.out << inst.err;
  const fs::path data = prefix / "share" / "draftlab" / "thesis";
  for (const fs::path& f : {prefix / "bin" / "draftlab", prefix / "bin" / "msi-sim",
                            data / "thesis_appendix_b_specific_draft.csv", data / "thesis_attained_depth.csv",
                            prefix / "share" / "man" / "man1" / "draftlab.1",
                            prefix / "share" / "bash-completion" / "completions" / "draftlab"})
    EXPECT_TRUE(fs::is_regular_file(f)) << f;
  auto v = run_process((prefix / "bin" / "draftlab").string(), {"--version"});
  EXPECT_NE(v.out.find("data: " + data.string() + "\n"), std::string::npos) << v.out;
  EXPECT_NE(slurp((prefix / "share" / "man" / "man1" / "draftlab.1").string()).find(".SH COMMANDS"), std::string::npos);

  const fs::path lone = fs::path(DRAFTLAB_BINARY_DIR) / "tests" / "app" / "lone" / "bin";  // no share/ beside
  fs::remove_all(lone);
  fs::create_directories(lone);
  fs::copy_file(prefix / "bin" / "draftlab", lone / "draftlab");
  auto lost = run_process((lone / "draftlab").string(), {"study", "--out", (prefix / "study").string()});
  EXPECT_EQ(lost.exit_status, 2) << lost.err;
  EXPECT_NE(lost.err.find("thesis_appendix_b_specific_draft.csv"), std::string::npos) << lost.err;
  EXPECT_NE(lost.err.find("DRAFTLAB_DATA_DIR"), std::string::npos) << lost.err;
  setenv("DRAFTLAB_DATA_DIR", data.c_str(), 1);
  auto found = run_process((lone / "draftlab").string(), {"--version"});
  unsetenv("DRAFTLAB_DATA_DIR");
  EXPECT_NE(found.out.find("data: " + data.string() + "\n"), std::string::npos) << found.out;

  EXPECT_EQ(slurp((prefix / "bin" / "draftlab").string()).find(std::string(DRAFTLAB_SOURCE_DIR) + "/data"),
            std::string::npos);
}

// Opens the report of `draftlab compare` in headless Chromium (Debian's `chromium`, which
// scripts/setup.sh installs): no console message, no load error, every image decoded with a
// non-zero size; and a screenshot of the page, kept in the build folder for a person to see.
#include <gtest/gtest.h>

#include <QByteArray>
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "run_process.hpp"

namespace fs = std::filesystem;
using draftlab::testing::run_process;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Chromium on PATH, or empty.
std::string find_chromium() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    for (const char* name : {"chromium", "chromium-browser"}) {
      const fs::path candidate = fs::path(dir) / name;
      if (fs::exists(candidate)) return candidate.string();
    }
  return {};
}

fs::path work_dir(const std::string& test) {
  const fs::path dir = fs::path(DRAFTLAB_BINARY_DIR) / "tests" / "report" / "chromium" / test;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The thesis's Appendix B carries both columns, so it is its own predictions file.
fs::path write_thesis_report(const fs::path& dir) {
  const std::string csv =
      std::string(DRAFTLAB_SOURCE_DIR) + "/data/thesis/thesis_appendix_b_specific_draft.csv";
  const auto r = run_process(
      DRAFTLAB_EXE, {"compare", "--measured", csv, "--predicted", csv, "--html", (dir / "report").string()});
  EXPECT_EQ(r.exit_status, 0) << r.err;
  return dir / "report" / "index.html";
}

draftlab::testing::ProcessResult run_chromium(const std::string& chromium, const fs::path& dir,
                                              std::vector<std::string> extra) {
  const fs::path profile = dir / "profile";
  fs::create_directories(profile);
  std::vector<std::string> args = {"--headless",
                                   "--no-sandbox",
                                   "--disable-gpu",
                                   "--disable-background-networking",
                                   "--disable-component-update",
                                   "--disable-sync",
                                   "--no-first-run",
                                   "--hide-scrollbars",
                                   "--user-data-dir=" + profile.string(),
                                   "--enable-logging=stderr",
                                   "--v=0",
                                   "--virtual-time-budget=5000"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_process(chromium, args);
}

// What the page sends to its console, as Chromium logs it: `INFO:CONSOLE(..)] "msg", source: ...`.
std::vector<std::string> console_lines(const std::string& stderr_text) {
  std::vector<std::string> out;
  std::stringstream ss(stderr_text);
  std::string line;
  while (std::getline(ss, line))
    if (line.find(":CONSOLE") != std::string::npos) out.push_back(line);
  return out;
}

// Runs before anything else in the page: records console errors, uncaught errors and failed
// loads (error events of <img> reach the window in the capture phase), then, once the page
// has loaded, writes what it found and every image's decoded size into a <pre>.
const char* kProbe = R"(<script>
(function () {
  var errors = [];
  var original = console.error;
  console.error = function () { errors.push(Array.prototype.join.call(arguments, ' ')); original.apply(console, arguments); };
  window.addEventListener('error', function (e) {
    errors.push(e.message || ('failed to load ' + (e.target && (e.target.currentSrc || e.target.src || e.target.href))));
  }, true);
  window.addEventListener('unhandledrejection', function (e) { errors.push('unhandled rejection ' + e.reason); });
  window.addEventListener('load', function () {
    var images = Array.prototype.map.call(document.images, function (i) {
      return {complete: i.complete, width: i.naturalWidth, height: i.naturalHeight, alt: i.alt};
    });
    var out = document.createElement('pre');
    out.id = 'draftlab-probe';
    out.textContent = JSON.stringify({errors: errors, images: images});
    document.body.appendChild(out);
  });
})();
</script>)";

std::string unescape_text(std::string s) {
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}}) {
    for (auto at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
      s.replace(at, from.size(), to);
  }
  return s;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(HeadlessChromium, ReportHasNoConsoleErrorAndEveryImageLoads) {
  const std::string chromium = find_chromium();
  ASSERT_FALSE(chromium.empty()) << "chromium is not on PATH: install the Debian package 'chromium' "
                                    "(scripts/setup.sh does); this test needs it";
  const fs::path dir = work_dir("probe");
  const fs::path index = write_thesis_report(dir);
  std::string html = slurp(index);
  ASSERT_FALSE(html.empty());
  const std::size_t figures = count(html, "<figure");
  // 1 measured-against-predicted + 2 speeds (against rake) + 4 rakes x 2 (against depth and
  // against speed): the thesis's design, 2 x 4 x 3 treatments.
  EXPECT_EQ(figures, 11u);

  // The probe goes into a copy beside the report, so the report itself stays as written.
  const auto head = html.find("<head>");
  ASSERT_NE(head, std::string::npos);
  html.insert(head + 6, kProbe);
  const fs::path probed = index.parent_path() / "probed.html";
  std::ofstream(probed) << html;

  const auto r = run_chromium(chromium, dir, {"--dump-dom", "file://" + probed.string()});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  EXPECT_TRUE(console_lines(r.err).empty()) << "the page wrote to the console:\n"
                                            << console_lines(r.err).front();

  const std::string open = "<pre id=\"draftlab-probe\">";
  const auto at = r.out.find(open);
  ASSERT_NE(at, std::string::npos) << "the probe did not run; Chromium's stderr:\n" << r.err.substr(0, 4000);
  const auto end = r.out.find("</pre>", at);
  const std::string json = unescape_text(r.out.substr(at + open.size(), end - at - open.size()));
  QJsonParseError error;
  const auto doc = QJsonDocument::fromJson(QByteArray::fromStdString(json), &error);
  ASSERT_EQ(error.error, QJsonParseError::NoError) << json;
  const auto errors = doc.object()["errors"].toArray();
  for (const auto& e : errors) ADD_FAILURE() << "page error: " << e.toString().toStdString();
  const auto images = doc.object()["images"].toArray();
  EXPECT_EQ(static_cast<std::size_t>(images.size()), figures);
  for (const auto& v : images) {
    const auto img = v.toObject();
    const std::string alt = img["alt"].toString().toStdString();
    EXPECT_TRUE(img["complete"].toBool()) << alt;
    EXPECT_GT(img["width"].toInt(), 0) << alt;
    EXPECT_GT(img["height"].toInt(), 0) << alt;
  }
}

TEST(HeadlessChromium, SavesAScreenshotOfTheReport) {
  const std::string chromium = find_chromium();
  ASSERT_FALSE(chromium.empty()) << "chromium is not on PATH: install the Debian package 'chromium' "
                                    "(scripts/setup.sh does); this test needs it";
  const fs::path dir = work_dir("screenshot");
  const fs::path index = write_thesis_report(dir);
  const fs::path shot = dir / "report_screenshot.png";
  const auto r =
      run_chromium(chromium, dir,
                   {"--window-size=1200,2400", "--screenshot=" + shot.string(), "file://" + index.string()});
  ASSERT_EQ(r.exit_status, 0) << r.err;
  QImage image(QString::fromStdString(shot.string()));
  ASSERT_FALSE(image.isNull()) << "no screenshot at " << shot;
  EXPECT_EQ(image.width(), 1200);
  EXPECT_EQ(image.height(), 2400);
  // A page of text, tables and plots has many colours; a blank or failed page has one or two.
  std::set<QRgb> colours;
  for (int y = 0; y < image.height(); y += 3)
    for (int x = 0; x < image.width(); x += 3) colours.insert(image.pixel(x, y));
  EXPECT_GT(colours.size(), 50u);
  std::printf("screenshot: %s\n", shot.c_str());
}

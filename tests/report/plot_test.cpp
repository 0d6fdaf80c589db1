#include "draftlab/report/plot.hpp"

#include <gtest/gtest.h>

#include <QByteArray>
#include <QImage>
#include <QPainter>
#include <QSvgRenderer>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "draftlab/report/gui.hpp"
#include "draftlab/report/html.hpp"
#include "gui_environment.hpp"

using namespace draftlab::report;

namespace {

QImage decode_png(const std::string& bytes) {
  QImage image;
  image.loadFromData(QByteArray(bytes.data(), static_cast<qsizetype>(bytes.size())), "PNG");
  return image;
}

std::size_t pixels_of(const QImage& image, Rgb c) {
  std::size_t n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QRgb p = image.pixel(x, y);
      if (qRed(p) == c.r && qGreen(p) == c.g && qBlue(p) == c.b) ++n;
    }
  return n;
}

Plot two_series_plot() {
  Plot plot;
  plot.title = "test";
  plot.x.label = "x (unit)";
  plot.y.label = "y (unit)";
  Series a;
  a.label = "a";
  a.x = {1, 2, 3, 4};
  a.y = {1, 4, 9, 16};
  a.colour = palette(0);
  a.line = Stroke::solid;
  Series b;
  b.label = "b";
  b.x = {1, 2, 3, 4};
  b.y = {2, 3, 5, 7};
  b.colour = palette(3);
  b.marker = Marker::square;
  plot.series = {a, b};
  Band band;
  band.label = "band";
  band.x = {1, 4};
  band.low = {0, 10};
  band.high = {3, 14};
  band.colour = palette(2);
  plot.bands = {band};
  plot.references = {{"1:1", 0.0, 1.0}};
  return plot;
}

}  // namespace

// Steps of 1, 2, 2.5 or 5 x 10^k covering the range (the rule in plot.hpp, checked by hand).
TEST(NiceTicks, CoverTheRangeWithRoundSteps) {
  EXPECT_EQ(nice_ticks(0.0, 10.0), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const auto t = nice_ticks(0.13, 0.87);  // raw step 0.74/6 = 0.123 -> 0.2
  ASSERT_EQ(t.size(), 6u);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_NEAR(t.back(), 1.0, 1e-12);
  EXPECT_NEAR(t[1], 0.2, 1e-12);
  const auto r = nice_ticks(28.2, 76.8);  // raw 8.1 -> 10
  EXPECT_EQ(r, (std::vector<double>{20, 30, 40, 50, 60, 70, 80}));
}

TEST(NiceTicks, WidensAnEmptyRange) {
  const auto t = nice_ticks(5.0, 5.0);
  EXPECT_LE(t.front(), 5.0);
  EXPECT_GE(t.back(), 5.0);
  EXPECT_GT(t.size(), 1u);
}

// RFC 4648 section 10 test vectors.
TEST(Base64, MatchesRfc4648Vectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(EscapeHtml, EscapesMarkupCharacters) {
  EXPECT_EQ(escape_html("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;");
}

TEST(Plot, RejectsSeriesOfUnequalLength) {
  Plot plot;
  Series s;
  s.label = "bad";
  s.x = {1, 2, 3};
  s.y = {1, 2};
  plot.series = {s};
  EXPECT_THROW(check(plot), std::invalid_argument);
  EXPECT_THROW(render_png(plot), std::invalid_argument);
}

TEST(Plot, RejectsAnEmptyAxisRange) {
  Plot plot = two_series_plot();
  plot.x.min = 3.0;
  plot.x.max = 3.0;
  EXPECT_THROW(check(plot), std::invalid_argument);
}

// The PNG decodes at twice the logical size; its corner is the background; every series,
// the band and the legend's sample are painted in their own colours (markers are filled with
// the exact colour, so their inner pixels match it exactly).
TEST(Plot, PngShowsEachSeriesInItsColour) {
  const Plot plot = two_series_plot();
  const QImage image = decode_png(render_png(plot, {400, 300}, 2.0));
  ASSERT_FALSE(image.isNull());
  EXPECT_EQ(image.width(), 800);
  EXPECT_EQ(image.height(), 600);
  EXPECT_EQ(image.pixel(1, 1), qRgb(255, 255, 255));
  for (const auto& s : plot.series) EXPECT_GT(pixels_of(image, s.colour), 100u) << s.label;
}

// Error bars are drawn in the series' colour (here a series with no marker and no line, so every
// pixel of its colour is a bar), the axis takes them in, and a length that does not match is refused.
TEST(Plot, ErrorBarsAreDrawnInsideTheAxes) {
  Plot plot;
  plot.x.label = "x";
  plot.y.label = "y";
  Series s;
  s.x = {1, 2};
  s.y = {5, 5};
  s.colour = palette(1);
  s.marker = Marker::none;
  plot.series = {s};
  EXPECT_EQ(pixels_of(decode_png(render_png(plot, {400, 300}, 2.0)), s.colour), 0u);
  plot.series[0].y_error = {4, 2};
  const QImage image = decode_png(render_png(plot, {400, 300}, 2.0));
  EXPECT_GT(pixels_of(image, s.colour), 100u);
  plot.series[0].y_error = {4};
  EXPECT_THROW(render_png(plot, {400, 300}), std::invalid_argument);
}

TEST(Plot, EmptySeriesAndNanPointsAreSkipped) {
  Plot plot = two_series_plot();
  plot.series[0].y[1] = std::nan("");
  Series legend_only;
  legend_only.label = "legend only";
  plot.series.push_back(legend_only);
  EXPECT_FALSE(decode_png(render_png(plot, {400, 300})).isNull());
}

// The SVG is valid for Qt's own renderer, and drawn back it shows the series' colours.
TEST(Plot, SvgRendersBackWithTheSeries) {
  const Plot plot = two_series_plot();
  const std::string svg = render_svg(plot, {400, 300});
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  QSvgRenderer renderer(QByteArray(svg.data(), static_cast<qsizetype>(svg.size())));
  ASSERT_TRUE(renderer.isValid());
  QImage image(400, 300, QImage::Format_RGB32);
  image.fill(Qt::white);
  {
    QPainter p(&image);
    renderer.render(&p);
  }
  for (const auto& s : plot.series) EXPECT_GT(pixels_of(image, s.colour), 20u) << s.label;
}

TEST(Page, EmbedsEachFigureAndWritesItsFiles) {
  Page page("A <title>");
  page.heading("Section");
  page.paragraph("text & more");
  Table t;
  t.caption = "numbers";
  t.header = {"a", "b"};
  t.rows = {{"1", "2"}, {"3", "4"}};
  t.numeric = {true, true};
  t.flagged = {1};
  page.table(t);
  page.figure({"first", "Figure 1", two_series_plot(), {400, 300}});
  page.figure({"second", "Figure 2", two_series_plot(), {400, 300}});
  EXPECT_THROW(page.figure({"first", "again", two_series_plot(), {400, 300}}), std::invalid_argument);
  EXPECT_THROW(page.figure({"bad name.png", "x", two_series_plot(), {400, 300}}), std::invalid_argument);

  const auto dir = std::filesystem::path(DRAFTLAB_BINARY_DIR) / "tests" / "report" / "page_test";
  std::filesystem::remove_all(dir);
  const auto index = page.write(dir);
  std::ifstream in(index);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string html = ss.str();
  EXPECT_NE(html.find("<title>A &lt;title&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("text &amp; more"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"flag\"><td class=\"num\">3</td>"), std::string::npos);
  std::size_t embedded = 0;
  for (auto at = html.find("data:image/png;base64,"); at != std::string::npos;
       at = html.find("data:image/png;base64,", at + 1))
    ++embedded;
  EXPECT_EQ(embedded, 2u);
  EXPECT_EQ(html.find("http"), std::string::npos) << "the page must not need the network";
  for (const char* f : {"first.png", "first.svg", "second.png", "second.svg"})
    EXPECT_GT(std::filesystem::file_size(dir / "figures" / f), 0u) << f;
}

// Points crowd the top-left corner: a legend forced there hides some of them; "best" moves it
// to a corner where every point stays visible (plus its own marker sample).
TEST(Plot, BestLegendPlaceAvoidsThePoints) {
  Plot plot;
  Series s;
  s.label = "crowded";
  s.colour = palette(4);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) {
      s.x.push_back(i * 0.1);
      s.y.push_back(9.0 + j * 0.1);
    }
  s.x.push_back(10.0);  // stretch the axes so the crowd sits in the corner
  s.y.push_back(0.0);
  plot.series = {s};
  auto pixels_with = [&](LegendPlace place) {
    plot.legend = place;
    return pixels_of(decode_png(render_png(plot, {400, 300})), s.colour);
  };
  const auto unhidden = pixels_with(LegendPlace::none);
  EXPECT_LT(pixels_with(LegendPlace::top_left), unhidden);
  EXPECT_GE(pixels_with(LegendPlace::best), unhidden);
}

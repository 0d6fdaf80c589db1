// Line formats and units. Conversion factors: pound-force 4.4482216152605 N and
// kilogram-force 9.80665 N are exact by definition (NIST SP 811, B.8); t is 1000 kgf.
#include <gtest/gtest.h>

#include "draftlab/msi/parser.hpp"

using namespace draftlab::msi;

namespace {

ParseResult parse(const char* format, std::string_view content) { return make_format(format)->parse(content); }

double kN_of(const char* format, std::string_view content) {
  auto r = parse(format, content);
  if (auto* refusal = std::get_if<Refusal>(&r)) ADD_FAILURE() << content << ": " << refusal->detail;
  auto p = std::get<Parsed>(r);
  return p.displayed * kN_per_unit(p.unit);
}

RejectReason reason_of(const char* format, std::string_view content) {
  auto r = parse(format, content);
  if (!std::holds_alternative<Refusal>(r)) {
    ADD_FAILURE() << "accepted " << content;
    return RejectReason::first_line;
  }
  return std::get<Refusal>(r).reason;
}

}  // namespace

TEST(MsiFormats, String1ConvertsEveryUnitToKilonewtons) {
  EXPECT_DOUBLE_EQ(kN_of("string1", "   2.50 kN GROSS\r"), 2.5);
  EXPECT_DOUBLE_EQ(kN_of("string1", "   1000 N  GROSS\r"), 1.0);
  EXPECT_DOUBLE_EQ(kN_of("string1", "    100 lb GROSS\r"), 0.44482216152605);
  EXPECT_DOUBLE_EQ(kN_of("string1", "    100 kg GROSS\r"), 0.980665);
  EXPECT_DOUBLE_EQ(kN_of("string1", "   0.25 t  GROSS\r"), 2.4516625);
  EXPECT_DOUBLE_EQ(kN_of("string1", "  -12.5 kN NET  \r"), -12.5);
  EXPECT_DOUBLE_EQ(kN_of("string1", "      0 kN GROSS\r"), 0.0);
}

TEST(MsiFormats, String1KeepsGrossOrNet) {
  auto net = std::get<Parsed>(parse("string1", "   2.50 kN NET  \r"));
  auto gross = std::get<Parsed>(parse("string1", "   2.50 kN GROSS\r"));
  EXPECT_EQ(net.mode, Mode::net);
  EXPECT_EQ(gross.mode, Mode::gross);
}

TEST(MsiFormats, String1RejectsMalformedFields) {
  EXPECT_EQ(reason_of("string1", "   2.50 kN GROSS"), RejectReason::bad_layout);  // no CR
  EXPECT_EQ(reason_of("string1", "   2.50kN  GROSS\r"), RejectReason::bad_layout);
  EXPECT_EQ(reason_of("string1", "   2..5 kN GROSS\r"), RejectReason::bad_number);
  EXPECT_EQ(reason_of("string1", "   2.5. kN GROSS\r"), RejectReason::bad_number);
  EXPECT_EQ(reason_of("string1", "   +2.5 kN GROSS\r"), RejectReason::bad_number);  // positive has no sign
  EXPECT_EQ(reason_of("string1", "  2 .50 kN GROSS\r"), RejectReason::bad_number);
  EXPECT_EQ(reason_of("string1", "       kN GROSS\r"), RejectReason::partial);
  EXPECT_EQ(reason_of("string1", "        kN GROSS\r"), RejectReason::bad_number);
  EXPECT_EQ(reason_of("string1", "   2.50 kN gross\r"), RejectReason::bad_mode);
  EXPECT_EQ(reason_of("string1", "  -+2.5 kN GROSS\r"), RejectReason::two_signs);
}

TEST(MsiFormats, PrintedLinesParseBackToTheirValue) {
  for (const auto& name : format_names()) {
    auto f = make_format(name);
    for (Unit u : {Unit::lb, Unit::kg, Unit::N}) {
      for (double v : {0.0, 1.07, -3.5, 1234.5}) {
        std::string line = f->print(v, u, Mode::gross, 2);
        Parser p(make_format(name));
        std::vector<Reading> got;
        auto sink = [&](Outcome&& o) {
          if (auto* r = std::get_if<Reading>(&o)) got.push_back(*r);
        };
        p.feed(line + line, sink);  // the first is discarded
        ASSERT_EQ(got.size(), 1u) << name << " " << line;
        EXPECT_DOUBLE_EQ(got[0].displayed, v) << name << " " << line;
        if (name != "bare") {  // bare lines carry no unit
          EXPECT_EQ(got[0].unit, u);
        }
      }
    }
  }
}

TEST(MsiFormats, BareNumberUsesTheConfiguredUnit) {
  Parser p("bare", {Unit::lb});
  std::vector<Reading> got;
  p.feed(std::string_view("1348\r\n1348\n  -20.5 \r\n"), [&](Outcome&& o) {
    if (auto* r = std::get_if<Reading>(&o)) got.push_back(*r);
  });
  ASSERT_EQ(got.size(), 2u);
  EXPECT_DOUBLE_EQ(got[0].kN, 1348 * 0.0044482216152605);
  EXPECT_DOUBLE_EQ(got[1].displayed, -20.5);
  EXPECT_EQ(reason_of("bare", "-1-348"), RejectReason::two_signs);
  EXPECT_EQ(reason_of("bare", "1 348"), RejectReason::bad_number);
}

TEST(MsiFormats, SmaReadsStatusModeAndUnit) {
  EXPECT_DOUBLE_EQ(kN_of("sma", " 1GM     12.345kN "), 12.345);
  EXPECT_DOUBLE_EQ(kN_of("sma", "Z1N        0.00lb "), 0.0);
  EXPECT_EQ(std::get<Parsed>(parse("sma", " 1N        1.00kg ")).mode, Mode::net);
  EXPECT_EQ(reason_of("sma", "E1G  ----------kN "), RejectReason::bad_status);
  EXPECT_EQ(reason_of("sma", "O1G        9.99kN "), RejectReason::bad_status);
  EXPECT_EQ(reason_of("sma", " 1T        1.00kN "), RejectReason::bad_mode);
  EXPECT_EQ(reason_of("sma", " 1G        1.00oz "), RejectReason::unknown_unit);
  EXPECT_EQ(reason_of("sma", " 1G      --1.00kN "), RejectReason::two_signs);
}

TEST(MsiFormats, SmaFramesFromLineFeedToCarriageReturn) {
  Parser p("sma");
  std::vector<double> got;
  p.feed(std::string_view("\n 1G        1.00kN \r\n 1G        2.00kN \r\n 1G        3.00kN \r"), [&](Outcome&& o) {
    if (auto* r = std::get_if<Reading>(&o)) got.push_back(r->kN);
  });
  EXPECT_EQ(got, std::vector<double>({2.0, 3.0}));
}

TEST(MsiFormats, CondecReadsPolarityUnitAndStatus) {
  EXPECT_DOUBLE_EQ(kN_of("condec", "-  123.4NG "), -0.1234);
  EXPECT_DOUBLE_EQ(kN_of("condec", "    1000KGM"), 9.80665);
  EXPECT_DOUBLE_EQ(kN_of("condec", "     100LNZ"), 0.44482216152605);
  EXPECT_EQ(reason_of("condec", "^   1000KG "), RejectReason::bad_status);
  EXPECT_EQ(reason_of("condec", "    1000KGI"), RejectReason::bad_status);
  EXPECT_EQ(reason_of("condec", "-   -100KG "), RejectReason::two_signs);
  EXPECT_EQ(reason_of("condec", "    1000XG "), RejectReason::unknown_unit);
  EXPECT_EQ(reason_of("condec", "    1000KT "), RejectReason::bad_mode);
}

TEST(MsiFormats, CondecRejectsBytesBetweenFramesAndCutFrames) {
  Parser p("condec");
  std::vector<double> got;
  std::vector<RejectReason> why;
  p.feed(std::string_view("\x02     100KG \r\n\x02     200KG \r\nxx\x02     300KG \r\n\x02   40\x02     500KG \r\n"),
         [&](Outcome&& o) {
           if (auto* r = std::get_if<Reading>(&o))
             got.push_back(r->displayed);
           else
             why.push_back(std::get<Rejected>(o).reason);
         });
  EXPECT_EQ(got, std::vector<double>({200, 300, 500}));
  EXPECT_EQ(why, std::vector<RejectReason>({RejectReason::first_line, RejectReason::stray_byte, RejectReason::partial}));
}

TEST(MsiFormats, UnknownFormatNameIsAnError) { EXPECT_THROW(make_format("toledo"), std::invalid_argument); }

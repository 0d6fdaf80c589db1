// libFuzzer target: any bytes, any split, any format. The parser must not crash (ASan/UBSan
// watch), and every reading it yields must come from a line that a strict, independent
// reading of the format (regular expressions written from the manuals' layouts,
// research/msi-protocol.md 1.4, 2.1, 2.2) accepts, with the value printed in that line.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <string>

#include "draftlab/msi/parser.hpp"

using namespace draftlab::msi;

namespace {

const char* kFormats[] = {"string1", "bare", "sma", "condec"};

[[noreturn]] void fail(const char* format, const std::string& raw, const char* why) {
  std::fprintf(stderr, "format %s accepted a line the strict reading rejects (%s): ", format, why);
  for (unsigned char c : raw) std::fprintf(stderr, c >= 0x20 && c < 0x7F ? "%c" : "\\x%02X", c);
  std::fputc('\n', stderr);
  std::abort();
}

// The strict grammar of each format's whole line, framing included; group 1 is the number,
// group 2 the unit code, and for Condec group 3 the polarity.
const std::regex& grammar(int f) {
  static const std::regex string1(R"(^(?=.{7} )( *-?[0-9]+(?:\.[0-9]+)?) (lb|kg|kN|t | t|N | N) (?:GROSS|NET  )\r\n$)");
  static const std::regex bare(R"(^ *(-?[0-9]+(?:\.[0-9]+)?) *\r?\n$)");
  static const std::regex sma(
      "^\n[ ZU][1-9][GgNn][ M][\\x20-\\x7E](?=.{10}(?:lb |kg |t  |kN |N  )\r$)( *-?[0-9]+(?:\\.[0-9]+)?)"
      "(lb|kg|t|kN|N) *\r$");
  static const std::regex condec("^\x02([ -])(?=.{7}[LKTN])( *[0-9]+(?:\\.[0-9]+)?)([LKTN])[GN][ MZ]\r$");
  switch (f) {
    case 0: return string1;
    case 1: return bare;
    case 2: return sma;
    default: return condec;
  }
}

double factor_of(const std::string& code) {
  std::string c = code;
  c.erase(0, c.find_first_not_of(' '));
  c.erase(c.find_last_not_of(' ') + 1);
  if (c == "L") c = "lb";
  if (c == "K") c = "kg";
  if (c == "T") c = "t";
  return kN_per_unit(*unit_from_code(c));
}

void check(int f, const Reading& r) {
  std::smatch m;
  if (!std::regex_match(r.raw, m, grammar(f))) fail(kFormats[f], r.raw, "grammar");
  if (!std::isfinite(r.kN)) fail(kFormats[f], r.raw, "value not finite");
  double shown = std::strtod(m[f == 3 ? 2 : 1].str().c_str(), nullptr);
  if (f == 3 && m[1].str() == "-") shown = -shown;
  const double factor = f == 1 ? 1.0 : factor_of(m[f == 3 ? 3 : 2].str());
  if (shown * factor != r.kN) fail(kFormats[f], r.raw, "value differs from the line");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const int f = data[0] % 4;
  const std::size_t split = data[1];  // the port's chunking: feed in pieces of this many bytes
  Parser parser(kFormats[f]);
  auto sink = [&](Outcome&& o) {
    if (auto* r = std::get_if<Reading>(&o)) check(f, *r);
  };
  // A restart mid-stream must also hold: restart after the first third.
  const std::size_t restart_at = 2 + (size - 2) / 3;
  for (std::size_t i = 2; i < size;) {
    std::size_t n = split == 0 ? 1 : std::min<std::size_t>(split, size - i);
    if (i < restart_at && i + n > restart_at) n = restart_at - i;
    parser.feed(std::span<const std::uint8_t>(data + i, n), sink);
    i += n;
    if (i == restart_at)
      if (auto o = parser.restart()) sink(std::move(*o));
  }
  if (auto o = parser.finish()) sink(std::move(*o));
  const auto& c = parser.counts();
  std::uint64_t total = c.readings + c.rejected_total();
  if (total != c.lines) std::abort();  // every line is either a reading or a counted rejection
  return 0;
}

#pragma once
// UTC times: seconds since the epoch inside the program and the store, ISO 8601 UTC in files. The one
// grammar every file's time is read with (docs/reference/formats.md, "UTC times").
#include <optional>
#include <string>
#include <string_view>

namespace draftlab {

// "2026-03-01T08:00:00.125Z" (milliseconds, rounded).
std::string format_utc(double epoch_s);

// Accepts exactly YYYY-MM-DD, 'T' or a space, HH:MM:SS, an optional '.' and 1 to 9 digits, and 'Z':
// a real calendar date, hours 00-23, minutes 00-59, seconds 00-60 (a leap second counts into the next
// minute). Anything else (no zone, an offset, a longer fraction) is nullopt, for the caller to report
// with utc_refusal. Reads each character once: no input length can make it recurse or backtrack.
std::optional<double> parse_utc(std::string_view text);

// The message for a text parse_utc refused: the text quoted (at most 40 characters of it, with its
// length when longer) and the grammar.
std::string utc_refusal(std::string_view text);

// A span of wall time for people: "42 s", "3 min 7 s", "2 h 5 min" (rounded to the second).
std::string duration_text(double seconds);

}  // namespace draftlab

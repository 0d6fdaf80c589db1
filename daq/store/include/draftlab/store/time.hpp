#pragma once
// Times: seconds since the epoch (UTC) in the database, ISO 8601 UTC ("...Z") in files.
#include <optional>
#include <string>

namespace draftlab::store {

// "2026-03-01T08:00:00.125Z" (milliseconds, rounded).
std::string format_utc(double epoch_s);
// Accepts "YYYY-MM-DDTHH:MM:SS[.fraction]Z" (a space may replace the T); nullopt otherwise.
std::optional<double> parse_utc(const std::string& text);

}  // namespace draftlab::store

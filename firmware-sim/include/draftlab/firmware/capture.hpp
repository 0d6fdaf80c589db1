#pragma once
// A capture directory for replay: per run NAME.cap (the bytes), NAME.times.csv (offset,
// received_at_utc of each chunk), NAME.truth.csv (every line and what it was), and for the
// whole profile manifest.csv (DESIGN.md's replay manifest) and truth.csv (the truth used).
#include <string>

#include "draftlab/firmware/profile.hpp"

namespace draftlab::firmware {

// Writes the directory (created if absent); returns the manifest's path.
std::string write_capture(const Profile& profile, const std::string& directory);

}  // namespace draftlab::firmware

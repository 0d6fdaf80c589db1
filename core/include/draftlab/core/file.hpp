#pragma once
// Writing a whole file so that no reader, and no crash, ever sees half of it.
#include <filesystem>
#include <string>
#include <string_view>

namespace draftlab {

// Writes `bytes` to a file beside `file` (same folder, so the rename stays on one file system),
// flushes it to disk and renames it over `file`: a run killed mid-write leaves the old file (or none),
// never half of the new one. The folder must exist. When the file cannot be created (or `file` is a
// folder): InputError naming the file and `field` (the option that named it) if `field` is given, else std::runtime_error; a
// failure after that (disk full) is std::runtime_error. The temporary is removed on failure.
void write_file_replacing(const std::filesystem::path& file, std::string_view bytes, const std::string& field = "");

}  // namespace draftlab

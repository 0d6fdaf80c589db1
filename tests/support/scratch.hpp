#pragma once
// Scratch files in the build tree (test_scratch/FOLDER): where a test puts the files it hands to a
// program or a reader, one folder per test file so that test binaries run side by side.
#include <filesystem>
#include <string>

namespace draftlab::testing {

// test_scratch/FOLDER, made when missing.
std::filesystem::path scratch_dir(const std::string& folder);
// test_scratch/FOLDER/NAME holding content (replaced when it was there); its path.
std::string scratch_file(const std::string& folder, const std::string& name, const std::string& content);
// test_scratch/FOLDER/NAME.db with no database, journal or lock file left there by an earlier
// run: the path of a store to create.
std::filesystem::path fresh_database(const std::string& folder, const std::string& name);
// test_scratch/FOLDER emptied: removed with what it held and made again.
std::filesystem::path fresh_scratch_dir(const std::string& folder);

}  // namespace draftlab::testing

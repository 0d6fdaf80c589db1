#pragma once
#include <optional>
#include <stdexcept>
#include <string>

namespace draftlab {

// Exit statuses of the command line (DESIGN.md): 2 for bad input, 1 for failures.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

// Where in the user's input a problem sits. Any part may be unknown.
struct InputLocation {
  std::string file;
  std::optional<long> line;  // 1-based, as an editor shows it
  std::string field;         // column or option name
};

// Bad input: a file, line or field the user must fix. Maps to exit status 2.
class InputError : public std::runtime_error {
 public:
  InputError(InputLocation where, const std::string& what);
  const InputLocation& where() const { return where_; }

 private:
  InputLocation where_;
};

// "file:line: field 'x': message"
std::string format_input_error(const InputLocation& where, const std::string& message);

}  // namespace draftlab

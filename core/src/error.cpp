#include "draftlab/core/error.hpp"

namespace draftlab {

std::string format_input_error(const InputLocation& where, const std::string& message) {
  std::string out;
  if (!where.file.empty()) out += where.file;
  if (where.line) out += (out.empty() ? "line " : ":") + std::to_string(*where.line);
  if (!where.field.empty()) out += std::string(out.empty() ? "" : ": ") + "field '" + where.field + "'";
  if (!out.empty()) out += ": ";
  return out + message;
}

InputError::InputError(InputLocation where, const std::string& what)
    : std::runtime_error(format_input_error(where, what)), where_(std::move(where)) {}

}  // namespace draftlab

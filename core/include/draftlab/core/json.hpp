#pragma once
// The one JSON writer of the libraries and the command line (indented two spaces, numbers in
// their shortest round-trip form, non-finite numbers and absent values as null), so no library
// needs a JSON dependency. (Qt's QJsonDocument stays where a command also reads JSON.)
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace draftlab {

class JsonWriter {
 public:
  // depth: levels of indentation already around the document, for a value written into another.
  explicit JsonWriter(int depth = 0) : depth_(depth) {}
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(const std::string& name);
  JsonWriter& number(double v);
  JsonWriter& number(std::optional<double> v);
  JsonWriter& integer(long v);
  JsonWriter& string(const std::string& s);
  JsonWriter& boolean(bool v);
  // An array of numbers on one line, so that a long series (a test's curve) stays readable.
  JsonWriter& numbers(const std::vector<double>& v);
  JsonWriter& null();
  JsonWriter& raw(const std::string& json);  // a value already written as JSON
  // key + value in one call, the common case.
  template <class T>
  JsonWriter& field(const std::string& name, const T& v);
  const std::string& str() const { return out_; }

 private:
  JsonWriter& close(char bracket);
  void before_value();
  void newline();
  std::string out_;
  std::vector<bool> has_items_;  // per open container
  bool after_key_ = false;
  int depth_ = 0;
};

template <class T>
JsonWriter& JsonWriter::field(const std::string& name, const T& v) {
  key(name);
  if constexpr (std::is_same_v<T, bool>)
    return boolean(v);
  else if constexpr (std::is_convertible_v<const T&, std::string>)
    return string(v);
  else if constexpr (std::is_same_v<T, std::vector<double>>)
    return numbers(v);
  else if constexpr (std::is_integral_v<T>)
    return integer(static_cast<long>(v));
  else
    return number(v);
}

std::string json_number(double v);  // shortest form that reads back as the same double
std::string json_string(const std::string& s);

}  // namespace draftlab

#pragma once
// The bench drivers' command line: KEY=VALUE words, numbers read whole (a typo is refused, not
// read as its leading digits), and comma-separated lists.
#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace draftlab::bench {

inline std::map<std::string, std::string> parse_args(int argc, char** argv) {
  std::map<std::string, std::string> a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("argument '" + s + "' is not KEY=VALUE");
    a[s.substr(0, eq)] = s.substr(eq + 1);
  }
  return a;
}

// Refuses a key the driver does not read: a misspelt key would otherwise leave its default in
// place and the row would be labelled as something it is not.
inline void require_known(const std::map<std::string, std::string>& a, const std::vector<std::string>& known) {
  for (const auto& [k, v] : a) {
    if (std::find(known.begin(), known.end(), k) == known.end()) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      throw std::invalid_argument("unknown key '" + k + "' (known: " + list + ")");
    }
  }
}

// "1,2,3" as numbers of type T (double or long).
template <typename T>
std::vector<T> list(const std::string& text) {
  std::vector<T> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    std::size_t used = 0;
    T x{};
    try {
      x = static_cast<T>(std::is_integral_v<T> ? std::stol(item, &used) : std::stod(item, &used));
    } catch (const std::logic_error&) {  // std::stol's own message is only its name
      used = 0;
    }
    if (used == 0 || used != item.size())
      throw std::invalid_argument("'" + item + "' in '" + text + "' is not a number");
    v.push_back(x);
  }
  return v;
}

inline double number(const std::map<std::string, std::string>& a, const std::string& k, double fallback) {
  const auto it = a.find(k);
  if (it == a.end()) return fallback;
  const std::vector<double> v = list<double>(it->second);
  if (v.size() != 1) throw std::invalid_argument(k + "=" + it->second + " is not a number");
  return v[0];
}

// KEY=LIST as numbers of type T, or `fallback` (a list's text) when the key is not given.
template <typename T>
std::vector<T> list_or(const std::map<std::string, std::string>& a, const std::string& k, const std::string& fallback) {
  const auto it = a.find(k);
  return list<T>(it == a.end() ? fallback : it->second);
}

// A probe's main: its KEY=VALUE words read and checked against `known`, stdout line-buffered (a
// killed probe keeps its finished rows), then `body`; any error is "NAME: why" on stderr, exit 2.
inline int run_probe(const char* name, int argc, char** argv, const std::vector<std::string>& known,
                     const std::function<void(const std::map<std::string, std::string>&)>& body) {
  try {
    const auto a = parse_args(argc, argv);
    require_known(a, known);
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    body(a);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 2;
  }
}

}  // namespace draftlab::bench

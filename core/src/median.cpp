#include "draftlab/core/median.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

namespace draftlab {

double median(std::vector<double> values) {
  if (values.empty()) throw std::invalid_argument("median of an empty sample");
  const std::size_t n = values.size();
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(values.begin(), mid, values.end());
  const double upper = *mid;
  if (n % 2) return upper;
  // After nth_element everything before `mid` is <= it: the lower middle value is their maximum.
  const double lower = *std::max_element(values.begin(), mid);
  return (lower + upper) / 2.0;
}

}  // namespace draftlab

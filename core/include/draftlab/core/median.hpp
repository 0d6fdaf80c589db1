#pragma once
// The sample median, one definition for the whole project (a run's level, the loop's robust scale).
#include <vector>

namespace draftlab {

// The mean of the two middle values for an even count. Throws std::invalid_argument for an empty
// sample. Takes a copy: the order is partly sorted (nth_element), O(n).
double median(std::vector<double> values);

}  // namespace draftlab

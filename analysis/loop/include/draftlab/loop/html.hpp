#pragma once
#include <filesystem>

#include "draftlab/loop/loop.hpp"

namespace draftlab::loop {

// DIR/index.html (and DIR/figures/): the errors at each stage, the effects added and the ones
// rejected with their reasons, and the residual plots of each stage (residual against the
// prediction, against depth, and against run order where the data have one), coloured by
// block. Needs a draftlab::report::GuiSession alive. Returns index.html's path.
std::filesystem::path write_html(const LoopResult& result, const stats::MeasuredDataset& data, const std::filesystem::path& dir);

}  // namespace draftlab::loop

#pragma once
// Options shared by `runs` and `export`: how a run's readings become its draft.
#include <QCommandLineParser>

#include "draftlab/runs/summary.hpp"

namespace draftlab::app {

void add_summary_options(QCommandLineParser& parser);
runs::SummaryOptions summary_options(const QCommandLineParser& parser);
std::string describe(const runs::SummaryOptions& options);

}  // namespace draftlab::app

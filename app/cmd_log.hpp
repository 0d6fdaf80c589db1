#pragma once
// Options shared by `log` and `replay`: the one stream-health policy's settings
// (serial::WatchdogConfig), so a replayed capture is judged as the live run was.
#include <QCommandLineParser>

#include "draftlab/serial/watchdog.hpp"

namespace draftlab::app {

void add_health_options(QCommandLineParser& parser);
// InputError naming the option for a value out of range.
serial::WatchdogConfig health_from_options(const QCommandLineParser& parser);

}  // namespace draftlab::app

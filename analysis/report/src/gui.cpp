#include "draftlab/report/gui.hpp"

#include <QGuiApplication>
#include <stdexcept>

namespace draftlab::report {

GuiSession::GuiSession() {
  if (auto* existing = QCoreApplication::instance()) {
    if (!qobject_cast<QGuiApplication*>(existing))
      throw std::logic_error("draftlab::report: a QCoreApplication exists; painting needs a QGuiApplication");
    return;
  }
  // Offscreen always: a report is painted the same on a desk, a server and in CI.
  qputenv("QT_QPA_PLATFORM", "offscreen");
  app_ = std::make_unique<QGuiApplication>(argc_, argv_);
}

GuiSession::~GuiSession() = default;

}  // namespace draftlab::report

#pragma once
// Qt paints text only under a QGuiApplication. A GuiSession makes one on the offscreen
// platform (no display needed, as on a server or in CI) for as long as it lives, or reuses
// the one that exists. Construct it once, early in the command that paints.
#include <memory>

class QGuiApplication;

namespace draftlab::report {

class GuiSession {
 public:
  GuiSession();
  ~GuiSession();
  GuiSession(const GuiSession&) = delete;
  GuiSession& operator=(const GuiSession&) = delete;

 private:
  int argc_ = 1;
  char name_[9] = "draftlab";
  char* argv_[2] = {name_, nullptr};
  std::unique_ptr<QGuiApplication> app_;
};

}  // namespace draftlab::report

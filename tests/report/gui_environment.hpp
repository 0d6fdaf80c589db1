#pragma once
// One QGuiApplication (offscreen) for the whole test binary, made before the first test and
// destroyed after the last, as painting text needs.
#include <gtest/gtest.h>

#include <memory>

#include "draftlab/report/gui.hpp"

namespace draftlab::testing {

class GuiEnvironment : public ::testing::Environment {
 public:
  void SetUp() override { gui_ = std::make_unique<report::GuiSession>(); }
  void TearDown() override { gui_.reset(); }

 private:
  std::unique_ptr<report::GuiSession> gui_;
};

// Registers the environment once per binary: include this header in exactly one test file.
// GoogleTest takes ownership of the environment.
inline ::testing::Environment* const kGuiEnvironment =
    ::testing::AddGlobalTestEnvironment(std::make_unique<GuiEnvironment>().release());

}  // namespace draftlab::testing

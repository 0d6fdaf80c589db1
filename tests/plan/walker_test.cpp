// The run-sheet walk: what each operator command does, from the command table in
// walker.hpp.
#include "draftlab/plan/walker.hpp"

#include <gtest/gtest.h>

using namespace draftlab::plan;
using K = PlanStep::Kind;

namespace {
std::string trace(PlanWalker& w, const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines)
    for (const auto& s : w.on_command(parse_operator_command(line))) {
      switch (s.kind) {
        case K::start_run: out += "start" + std::to_string(s.index + 1) + " "; break;
        case K::end_run: out += "end" + std::to_string(s.index + 1) + ":" + s.outcome + " "; break;
        case K::note: out += "note" + std::to_string(s.index + 1) + ":" + s.text + " "; break;
        case K::exclude: out += "exclude" + std::to_string(s.index + 1) + " "; break;
        case K::finish: out += "finish "; break;
        case K::message: out += "msg "; break;
      }
    }
  return out;
}
}  // namespace

TEST(OperatorCommand, ParsesVerbsAndNoteText) {
  EXPECT_EQ(parse_operator_command("").verb, OperatorCommand::Verb::empty);
  EXPECT_EQ(parse_operator_command(" \r\n").verb, OperatorCommand::Verb::empty);
  EXPECT_EQ(parse_operator_command("  next\r\n").verb, OperatorCommand::Verb::next);
  auto note = parse_operator_command("note  wet patch at 30 m ");
  EXPECT_EQ(note.verb, OperatorCommand::Verb::note);
  EXPECT_EQ(note.text, "wet patch at 30 m");
  EXPECT_EQ(parse_operator_command("fly").verb, OperatorCommand::Verb::unknown);
}

TEST(PlanWalker, NextWalksTheSheetAndFinishesAfterTheLast) {
  PlanWalker w(3);
  EXPECT_EQ(trace(w, {"next", "next", "next", "next"}), "start1 end1:done start2 end2:done start3 end3:done finish ");
  EXPECT_TRUE(w.finished());
}

TEST(PlanWalker, StopWaitsBetweenRunsAndNextResumesWithTheFollowingRun) {
  PlanWalker w(3);
  EXPECT_EQ(trace(w, {"next", "stop", "next"}), "start1 end1:done start2 ");
}

TEST(PlanWalker, SkipWhileLoggingEndsTheRunAsSkippedAndSkipWhileIdlePassesOverThePlannedRun) {
  PlanWalker w(4);
  EXPECT_EQ(trace(w, {"next", "skip", "skip", "next"}), "start1 end1:skipped exclude1 msg start3 ");
  EXPECT_EQ(w.upcoming(), 3u);
}

TEST(PlanWalker, RedoLogsTheSameTreatmentAgain) {
  PlanWalker w(2);
  EXPECT_EQ(trace(w, {"redo", "next", "redo", "stop", "redo", "next"}),
            "msg start1 end1:redone exclude1 start1 end1:done exclude1 start1 end1:done start2 ");
}

TEST(PlanWalker, NotesGoToTheCurrentOrLastRunAndQuitEndsTheSession) {
  PlanWalker w(2);
  EXPECT_EQ(trace(w, {"note early", "next", "note stone", "stop", "note after", "quit", "next"}),
            "msg start1 note1:stone end1:done note1:after finish ");
}

TEST(PlanWalker, EndOfInputEndsTheRunBeingLogged) {
  PlanWalker w(2);
  trace(w, {"next"});
  auto steps = w.on_end_of_input();
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].kind, K::end_run);
  EXPECT_EQ(steps[1].kind, K::finish);
}

// A glove on Enter: an empty line neither starts nor ends a run.
TEST(PlanWalker, AnEmptyLineDoesNothing) {
  PlanWalker w(2);
  EXPECT_EQ(trace(w, {"", "  "}), "msg msg ");
  EXPECT_FALSE(w.logging());
  EXPECT_EQ(w.upcoming(), 0u);
  EXPECT_EQ(trace(w, {"next", ""}), "start1 msg ");
  EXPECT_TRUE(w.logging());
}

// Redo after a run has ended excludes that run, not only one being logged.
TEST(PlanWalker, RedoAfterTheRunEndedExcludesIt) {
  PlanWalker w(2);
  EXPECT_EQ(trace(w, {"next", "stop", "redo"}), "start1 end1:done exclude1 start1 ");
}

// A resumed sheet: runs 1, 2 and 4 are stored, so the walk starts at 3 and then passes over 4.
TEST(PlanWalker, AResumedSheetStartsAtTheFirstRunNotLoggedAndPassesOverLoggedOnes) {
  PlanWalker w(5, {true, true, false, true, false});
  EXPECT_EQ(w.upcoming(), 2u);
  EXPECT_EQ(trace(w, {"next", "next", "next"}), "start3 end3:done start5 end5:done finish ");
}

TEST(PlanWalker, ASheetWhollyLoggedFinishesAtTheFirstNext) {
  PlanWalker w(2, {true, true});
  EXPECT_EQ(w.upcoming(), 2u);
  EXPECT_EQ(trace(w, {"next"}), "finish ");
}

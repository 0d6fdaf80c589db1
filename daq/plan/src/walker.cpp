#include "draftlab/plan/walker.hpp"

namespace draftlab::plan {

namespace {
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n'))
    s.remove_suffix(1);
  return s;
}
}  // namespace

OperatorCommand parse_operator_command(std::string_view line) {
  using V = OperatorCommand::Verb;
  const std::string_view s = trim(line);
  const std::string_view word = s.substr(0, s.find(' '));
  const std::string_view rest = word.size() < s.size() ? trim(s.substr(word.size())) : std::string_view{};
  if (s.empty()) return {V::empty, ""};
  if (word == "next" || word == "n") return {V::next, ""};
  if (word == "stop") return {V::stop, ""};
  if (word == "skip") return {V::skip, ""};
  if (word == "redo") return {V::redo, ""};
  if (word == "quit" || word == "q") return {V::quit, ""};
  if (word == "note") return {V::note, std::string(rest)};
  return {V::unknown, std::string(s)};
}

PlanWalker::PlanWalker(std::size_t planned, std::vector<bool> logged) : planned_(planned), logged_(std::move(logged)) {
  logged_.resize(planned_, false);
  advance();
}

void PlanWalker::advance() {
  while (next_ < planned_ && logged_[next_]) ++next_;
}

std::vector<PlanStep> PlanWalker::start(std::size_t index) {
  current_ = index;
  last_ = index;
  return {{PlanStep::Kind::start_run, index, "", ""}};
}

void PlanWalker::end(std::vector<PlanStep>& steps, const std::string& outcome) {
  if (!current_) return;
  steps.push_back({PlanStep::Kind::end_run, *current_, outcome, ""});
  current_.reset();
}

std::vector<PlanStep> PlanWalker::on_command(const OperatorCommand& command) {
  using V = OperatorCommand::Verb;
  std::vector<PlanStep> steps;
  if (finished_) return steps;
  auto finish = [&] {
    end(steps, "done");
    finished_ = true;
    steps.push_back({PlanStep::Kind::finish, 0, "", ""});
  };
  switch (command.verb) {
    case V::next:
      end(steps, "done");
      advance();
      if (next_ >= planned_) {
        finish();
        break;
      }
      for (auto& s : start(next_++)) steps.push_back(s);
      advance();
      break;
    case V::stop:
      if (!current_) steps.push_back({PlanStep::Kind::message, 0, "", "no run is being logged"});
      end(steps, "done");
      break;
    case V::skip:
      if (current_) {
        const std::size_t skipped = *current_;
        end(steps, "skipped");
        steps.push_back({PlanStep::Kind::exclude, skipped, "skipped by the operator", ""});
      } else if (next_ < planned_) {
        steps.push_back({PlanStep::Kind::message, next_, "", "skipped planned run " + std::to_string(next_ + 1)});
        ++next_;
        advance();
      }
      if (next_ >= planned_ && !current_) finish();
      break;
    case V::redo: {
      if (!last_) {
        steps.push_back({PlanStep::Kind::message, 0, "", "no run to redo yet"});
        break;
      }
      const std::size_t again = *last_;
      end(steps, "redone");
      steps.push_back({PlanStep::Kind::exclude, again, "redone by the operator", ""});
      for (auto& s : start(again)) steps.push_back(s);
      break;
    }
    case V::note:
      if (!last_) {
        steps.push_back({PlanStep::Kind::message, 0, "", "no run to attach the note to yet"});
        break;
      }
      if (command.text.empty()) {
        steps.push_back({PlanStep::Kind::message, 0, "", "the note is empty: type note TEXT"});
        break;
      }
      steps.push_back({PlanStep::Kind::note, *last_, "", command.text});
      break;
    case V::quit: finish(); break;
    case V::empty:
      steps.push_back({PlanStep::Kind::message, 0, "", "empty line: nothing done (type next to go on)"});
      break;
    case V::unknown:
      steps.push_back({PlanStep::Kind::message, 0, "",
                       "unknown command '" + command.text + "' (next, stop, skip, redo, note TEXT, quit)"});
      break;
  }
  return steps;
}

}  // namespace draftlab::plan

#pragma once
// Walking a run sheet in the field, one operator command per line. Pure: it turns commands
// into steps (start run i, end the current run as done/skipped/redone, exclude, note) and the
// caller does them. The port is read all along; readings outside a run are not stored.
//
//   next (or n)   end the run being logged, if any, and start the next on the sheet
//   stop          end the run being logged and wait (turning at the headland)
//   skip          the next run on the sheet is not done (a run being logged ends, marked skipped
//                 and excluded)
//   redo          log the current (or last) run's treatment again; the earlier run is excluded
//   note TEXT     a note on the run on screen: the one being logged, else the last one
//   quit (or q)   end the run being logged and the session
//
// An empty line does nothing: a gloved hand on Enter must not start a run.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace draftlab::plan {

struct OperatorCommand {
  enum class Verb { next, stop, skip, redo, note, quit, empty, unknown };
  Verb verb = Verb::unknown;
  std::string text;  // the note, or the unrecognised line
};

OperatorCommand parse_operator_command(std::string_view line);

struct PlanStep {
  enum class Kind { start_run, end_run, exclude, note, finish, message };
  Kind kind;
  std::size_t index = 0;  // start_run, end_run, exclude, note: which planned run (0-based)
  std::string outcome;    // end_run: "done", "skipped", "redone"; exclude: why
  std::string text;       // note text, or a message for the operator
};

class PlanWalker {
 public:
  // logged[i]: planned run i is already in the store (a resumed sheet); the walk passes over it.
  explicit PlanWalker(std::size_t planned, std::vector<bool> logged = {});

  // A resumed sheet: `redo` and `note` refer to this planned run until another starts.
  void set_last(std::size_t index) { last_ = index; }

  std::vector<PlanStep> on_command(const OperatorCommand& command);
  std::vector<PlanStep> on_end_of_input() { return on_command({OperatorCommand::Verb::quit, ""}); }

  bool logging() const { return current_.has_value(); }
  std::optional<std::size_t> current() const { return current_; }
  std::optional<std::size_t> last() const { return last_; }
  std::size_t upcoming() const { return next_; }  // == planned when the sheet is done
  bool finished() const { return finished_; }
  std::size_t planned() const { return planned_; }

 private:
  std::vector<PlanStep> start(std::size_t index);
  void end(std::vector<PlanStep>& steps, const std::string& outcome);
  void advance();  // next_ past runs already logged

  std::size_t planned_;
  std::vector<bool> logged_;
  std::size_t next_ = 0;
  std::optional<std::size_t> current_;
  std::optional<std::size_t> last_;
  bool finished_ = false;
};

}  // namespace draftlab::plan

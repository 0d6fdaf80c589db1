#pragma once
// Walking a run sheet in the field, one operator command per line on stdin. Pure: it turns
// commands into steps (start run i, end the current run as done/skipped/redone, note) and the
// caller does them. The port is read all along; readings outside a run are not stored.
//
//   next (or an empty line)  end the run being logged, if any, and start the next on the sheet
//   stop                     end the run being logged and wait (turning at the headland)
//   skip                     the next run on the sheet is not done (a run being logged ends, marked skipped)
//   redo                     log the current (or last) run's treatment again; a run being logged ends, marked redone
//   note TEXT                a note on the run being logged (or the last one)
//   quit                     end the run being logged and the session
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace draftlab::serial {

struct OperatorCommand {
  enum class Verb { next, stop, skip, redo, note, quit, unknown };
  Verb verb = Verb::unknown;
  std::string text;  // the note, or the unrecognised line
};

OperatorCommand parse_operator_command(std::string_view line);

struct PlanStep {
  enum class Kind { start_run, end_run, note, finish, message };
  Kind kind;
  std::size_t index = 0;  // start_run: which planned run (0-based)
  std::string outcome;    // end_run: "done", "skipped", "redone"
  std::string text;       // note text, or a message for the operator
};

class PlanWalker {
 public:
  explicit PlanWalker(std::size_t planned) : planned_(planned) {}

  std::vector<PlanStep> on_command(const OperatorCommand& command);
  std::vector<PlanStep> on_end_of_input() { return on_command({OperatorCommand::Verb::quit, ""}); }

  bool logging() const { return current_.has_value(); }
  std::optional<std::size_t> current() const { return current_; }
  std::size_t upcoming() const { return next_; }  // == planned when the sheet is done
  bool finished() const { return finished_; }

 private:
  std::vector<PlanStep> start(std::size_t index);
  void end(std::vector<PlanStep>& steps, const std::string& outcome);

  std::size_t planned_;
  std::size_t next_ = 0;
  std::optional<std::size_t> current_;
  std::optional<std::size_t> last_;
  bool finished_ = false;
};

}  // namespace draftlab::serial

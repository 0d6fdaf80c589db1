#include "command.hpp"

namespace draftlab::app {

// One declaration and one table row per subcommand; the body is in cmd_NAME.cpp.
int cmd_units(const QStringList& args);
int cmd_ports(const QStringList& args);
int cmd_stats(const QStringList& args);
int cmd_study(const QStringList& args);
int cmd_predict(const QStringList& args);
int cmd_log(const QStringList& args);
int cmd_plan(const QStringList& args);
int cmd_replay(const QStringList& args);
int cmd_runs(const QStringList& args);
int cmd_show(const QStringList& args);
int cmd_export(const QStringList& args);
int cmd_compare(const QStringList& args);
int cmd_loop(const QStringList& args);
int cmd_bench(const QStringList& args);
int cmd_calibrate(const QStringList& args);
int cmd_soiltest(const QStringList& args);

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"units", "convert speed, force and specific draft between units", cmd_units},
      {"ports", "list serial ports with USB descriptions and by-id names", cmd_ports},
      {"study", "the thesis study end to end on the embedded data: statistics, models, reports, closed loop", cmd_study},
      {"plan", "randomised run sheet of the factorial block design", cmd_plan},
      {"replay", "ingest recorded captures through the MSI parser into the store", cmd_replay},
      {"runs", "per-run summary: median, rolling resistance, specific draft", cmd_runs},
      {"show", "one run as stored: figures, events, force trace gross and net (text, --png or --html)", cmd_show},
      {"export", "measured dataset (or every reading) from the store as CSV", cmd_export},
      {"stats", "K-S, Type III ANOVA, paired t and regression of a measured dataset", cmd_stats},
      {"predict", "predict draft per treatment with an analytical model (mckyes|godwin|asabe|analytical)", cmd_predict},
      {"log", "log a run (or a run sheet) live from a serial port", cmd_log},
      {"compare", "side-by-side report of measured against predicted draft", cmd_compare},
      {"loop", "closed loop: find the residual's cause, add the effect, error before and after", cmd_loop},
      {"bench", "DEM benchmark bed (same bed and physics as the LIGGGHTS anchor)", cmd_bench},
      {"calibrate", "calibrate the DEM soil by the angle of repose (repose) or on soil-lab targets (soil)", cmd_calibrate},
      {"soiltest", "virtual soil-lab tests on the DEM soil: density, shear, triaxial, cone, repose", cmd_soiltest},
  };
  return table;
}

}  // namespace draftlab::app

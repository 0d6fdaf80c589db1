#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "draftlab/core/units.hpp"
#include "draftlab/loop/effect.hpp"

namespace draftlab::loop {

namespace {

std::vector<double> distinct_depths(const stats::MeasuredDataset& data) {
  std::set<double> d;
  for (const auto& r : data.runs) d.insert(r.treatment.depth_cm);
  return {d.begin(), d.end()};
}

class AttainedDepth final : public Effect {
 public:
  explicit AttainedDepth(const stats::MeasuredDataset& data) : data_(data) {
    if (!data.has_attained_depth()) {
      reason_ = "needs each run's attained depth: an attained_depth_cm column or --attained FILE";
    } else if (std::all_of(data.runs.begin(), data.runs.end(),
                           [](const stats::MeasuredRun& r) { return *r.attained_depth_cm == r.treatment.depth_cm; })) {
      reason_ = "every run reached its nominal depth";
    }
    // 0 <= f <= 1: the tine ran between the nominal depth and the attained depth measured,
    // never deeper than nominal; f in (1, 2] is fitted only to tell a misfit that wants more.
    parameters_ = {{"shortfall_fraction", "", 0.0, 1.0, 0.5, {1.0}}};
    parameters_[0].wide_upper = 2.0;
    parameters_[0].wide_starts = {1.5};
  }
  std::string name() const override { return "attained_depth"; }
  std::string meaning() const override {
    return "the tine ran at another depth than the nominal one (hard ground, wheel slip, the frame riding up)";
  }
  std::string signature() const override {
    return "residuals where the attained depth falls short of the nominal, in proportion to the model's draft "
           "gradient with depth: negative (measured below predicted) at the short cells";
  }
  std::string extension() const override {
    return "analytical models and the DEM run at working depth nominal - f (nominal - attained); a table reads "
           "its depth curve there. f = 1 when the attained depth is the true one";
  }
  std::optional<std::string> not_applicable() const override { return reason_; }
  const std::vector<ParameterSpec>& parameters() const override { return parameters_; }
  int stage() const override { return 0; }
  void apply(std::size_t run, std::span<const double> v, Plan& plan) const override {
    const stats::MeasuredRun& r = data_.runs[run];
    if (r.attained_depth_cm) plan.working_depth_cm = r.treatment.depth_cm - v[0] * (r.treatment.depth_cm - *r.attained_depth_cm);
  }

 private:
  const stats::MeasuredDataset& data_;
  std::optional<std::string> reason_;
  std::vector<ParameterSpec> parameters_;
};

class SoilLayer final : public Effect {
 public:
  explicit SoilLayer(const stats::MeasuredDataset& data) {
    const auto depths = distinct_depths(data);
    if (depths.size() < 2) reason_ = "one depth level only: a layer cannot be told from the soil's strength";
    // A layer the data can see lies inside the tested depths, and is stronger or denser below
    // (a pan, a compacted subsoil): a weaker soil below a stronger one is not a soil the
    // vocabulary knows, so a ratio below 1 and a layer above the shallowest depth are only
    // fitted to tell that the misfit wants one.
    const double lo = depths.front(), hi = depths.back();
    std::vector<double> mids;
    for (std::size_t i = 1; i < depths.size(); ++i) mids.push_back(0.5 * (depths[i - 1] + depths[i]));
    const double first = mids.empty() ? 0.5 * (lo + hi) : mids.back();
    if (!mids.empty()) mids.pop_back();
    parameters_ = {{"depth_cm", "cm", lo, hi, first, mids, std::numeric_limits<double>::quiet_NaN()},
                   {"strength_ratio", "", 1.0, 5.0, 1.5, {}, 1.0}};
    parameters_[0].wide_lower = depths.front() * 0.2;
    parameters_[1].wide_lower = 0.2;
    parameters_[1].wide_starts = {0.67};
  }
  std::string name() const override { return "soil_layer"; }
  std::string meaning() const override {
    return "the soil's strength changes at a depth: a hardpan or plough pan below (ratio > 1), or loose soil "
           "below a crust (ratio < 1)";
  }
  std::string signature() const override {
    return "residuals that grow with depth beyond a threshold depth, in proportion to the model's draft added "
           "below it: a depth x (rake, speed) interaction of one sign at the deep levels";
  }
  std::string extension() const override {
    return "analytical models: the draft increment from each depth band taken at that band's strength, "
           "F(z, s) + F(d, k s) - F(z, k s); DEM: a layered bed whose particles below depth_cm carry the "
           "changed bond strength; a table: the part of its depth curve below depth_cm scaled by k";
  }
  std::optional<std::string> not_applicable() const override { return reason_; }
  const std::vector<ParameterSpec>& parameters() const override { return parameters_; }
  int stage() const override { return 2; }
  void apply(std::size_t, std::span<const double> v, Plan& plan) const override {
    plan.layer_depth_cm = v[0];
    plan.layer_strength_ratio = v[1];
  }

 private:
  std::optional<std::string> reason_;
  std::vector<ParameterSpec> parameters_;
};

class SpatialStrength final : public Effect {
 public:
  explicit SpatialStrength(const stats::MeasuredDataset& data) {
    for (const auto& c : data.covariates)
      if (c.rfind("position", 0) == 0) {
        column_ = c;
        break;
      }
    for (std::size_t i = 0; i < data.runs.size(); ++i)
      position_.push_back(column_.empty() ? data.runs[i].treatment.block : data.covariate(i, column_));
    double mean = 0.0;
    for (double p : position_) mean += p;
    mean /= std::max<std::size_t>(1, position_.size());
    double spread = 0.0;
    for (double& p : position_) {
      p -= mean;
      spread = std::max(spread, std::abs(p));
    }
    if (column_.empty() && data.blocks().size() < 3)
      reason_ = "needs three or more blocks or a position column (position_m) to tell a field gradient";
    else if (spread == 0.0)
      reason_ = "every run has the same position";
    const double bound = spread > 0.0 ? 0.75 / spread : 1.0;
    parameters_ = {{column_.empty() ? "gradient_per_block" : "gradient_per_" + unit_of(column_), "", -bound, bound, 0.0, {}}};
  }
  std::string name() const override { return "spatial_strength"; }
  std::string meaning() const override {
    return "the soil's strength varies across the field (moisture, compaction, texture), here as a gradient "
           "along the block position or a position column";
  }
  std::string signature() const override {
    return "residuals that differ by block, in proportion to the predicted draft: a block main effect and a "
           "block x depth interaction (large drafts move most)";
  }
  std::string extension() const override {
    return "analytical models: cohesion and tan(phi) multiplied by 1 + g (position - mean position); DEM: "
           "per-block soil (bond strength and friction scaled); a table: the prediction scaled";
  }
  std::optional<std::string> not_applicable() const override { return reason_; }
  const std::vector<ParameterSpec>& parameters() const override { return parameters_; }
  std::vector<std::pair<std::string, std::string>> notes() const override {
    return {{"position", column_.empty() ? "block" : column_}};
  }
  int stage() const override { return 1; }
  void apply(std::size_t run, std::span<const double> v, Plan& plan) const override {
    plan.strength_ratio *= std::max(0.05, 1.0 + v[0] * position_[run]);
  }

 private:
  static std::string unit_of(const std::string& column) {
    const auto at = column.rfind('_');
    return at == std::string::npos ? "unit" : column.substr(at + 1);
  }
  std::string column_;
  std::vector<double> position_;
  std::optional<std::string> reason_;
  std::vector<ParameterSpec> parameters_;
};

class ToolAdhesion final : public Effect {
 public:
  explicit ToolAdhesion(const Baseline& baseline) : represented_(baseline.represents_adhesion()) {
    // Adhesion pulls the soil along the face: >= 0. A negative value is fitted only to tell
    // that the misfit wants one.
    parameters_ = {{"adhesion_kPa", "kPa", 0.0, 200.0, 5.0, {}}};
    parameters_[0].wide_lower = -200.0;
    parameters_[0].wide_starts = {-5.0};
  }
  std::string name() const override { return "tool_adhesion"; }
  std::string meaning() const override { return "soil-steel adhesion on the tool face (wet, sticky soil)"; }
  std::string signature() const override {
    return "positive residuals growing with depth and as the rake angle falls (the face gets longer, d/sin(rake), "
           "and its adhesion more horizontal, cot(rake)); independent of speed";
  }
  std::string extension() const override {
    return std::string("analytical models: the soil-tool adhesion in their equations") +
           (represented_ ? "" : " (this model has none, so the face force a w d cot(rake) is added)") +
           "; DEM: an adhesive (JKR) contact between soil and tool; a table: the face force added";
  }
  std::optional<std::string> not_applicable() const override { return std::nullopt; }
  const std::vector<ParameterSpec>& parameters() const override { return parameters_; }
  int stage() const override { return 3; }
  void apply(std::size_t, std::span<const double> v, Plan& plan) const override { plan.adhesion_kPa += v[0]; }

 private:
  bool represented_;
  std::vector<ParameterSpec> parameters_;
};

class SpeedInertia final : public Effect {
 public:
  SpeedInertia(const stats::MeasuredDataset& data, const Baseline& baseline)
      : data_(data), density_kg_per_m3_(baseline.bulk_density_kg_per_m3()) {
    std::set<double> speeds;
    for (const auto& r : data.runs) speeds.insert(r.treatment.speed_kph);
    if (speeds.size() < 2) reason_ = "one speed only: an inertia term cannot be told from the soil's strength";
    // Accelerating soil costs force: f >= 0 (a draft that falls with speed is another cause).
    parameters_ = {{"inertia_factor", "", 0.0, 1000.0, 10.0, {}}};
    parameters_[0].wide_lower = -1000.0;
    parameters_[0].wide_starts = {-10.0};
  }
  std::string name() const override { return "speed_inertia"; }
  std::string meaning() const override {
    return "the force to accelerate the soil the tine moves, growing with the square of the speed";
  }
  std::string signature() const override {
    return "residuals that grow with speed squared and with depth: a speed main effect and a speed x depth "
           "interaction, positive at the high speed";
  }
  std::string extension() const override {
    return "analytical models and a table: a term f rho v^2 d per unit width added (f = 1 is the momentum "
           "flux of a soil column of the working depth brought to the travel speed); DEM: none needed, the "
           "particles' inertia is in it (a residual here points at the time step or the bed's density)";
  }
  std::optional<std::string> not_applicable() const override { return reason_; }
  const std::vector<ParameterSpec>& parameters() const override { return parameters_; }
  int stage() const override { return 4; }
  void apply(std::size_t run, std::span<const double> v, Plan& plan) const override {
    const double speed_m_per_s = units::kph_to_m_per_s(data_.runs[run].treatment.speed_kph);
    // rho v^2 d: N per m of width; / 1000 -> kN/m, / 100 -> kN/cm.
    plan.added_kN_per_cm += v[0] * density_kg_per_m3_ * speed_m_per_s * speed_m_per_s *
                            units::cm_to_m(plan.working_depth_cm) / 1.0e5;
  }

 private:
  const stats::MeasuredDataset& data_;
  double density_kg_per_m3_;
  std::optional<std::string> reason_;
  std::vector<ParameterSpec> parameters_;
};

class InstrumentDrift final : public Effect {
 public:
  explicit InstrumentDrift(const stats::MeasuredDataset& data) {
    if (data.has_run_order()) {
      column_ = "run_order";
      unit_ = "run";
    } else if (data.has_start_times()) {
      column_ = "hours_since_first_run";
      unit_ = "hour";
    } else {
      reason_ = "needs a run_order or started_at_utc column";
    }
    double t_min = 0.0, t_max = 0.0, f_max = 0.0;
    for (std::size_t i = 0; i < data.runs.size(); ++i) {
      const double t = column_.empty() ? 0.0 : data.covariate(i, column_);
      time_.push_back(t);
      t_min = i == 0 ? t : std::min(t_min, t);
      t_max = i == 0 ? t : std::max(t_max, t);
      f_max = std::max(f_max, std::abs(data.runs[i].measured_kN_per_cm));
    }
    for (double& t : time_) t -= t_min;
    if (!reason_ && t_max == t_min) reason_ = "every run has the same time";
    // The drift over the whole day is bounded by the largest draft measured.
    const double bound = t_max > t_min ? std::max(f_max, 1e-6) / (t_max - t_min) : 1.0;
    parameters_ = {{"drift_kN_per_cm_per_" + (unit_.empty() ? std::string("run") : unit_), "kN/cm", -bound, bound, 0.0, {}}};
  }
  std::string name() const override { return "instrument_drift"; }
  std::string meaning() const override {
    return "the dynamometer's zero, or the rolling resistance subtracted from the gross pull, drifts during the "
           "day (temperature, tyre warm-up), so the offset grows with run order or time";
  }
  std::string signature() const override {
    return "residuals linear in run order or time of day, the same for every treatment (additive, not scaled "
           "by the draft)";
  }
  std::string extension() const override {
    return "any model: an offset r (t - t_first) added to the measured-side prediction; it is the instrument, "
           "not the soil, so the DEM scenario is unchanged";
  }
  std::optional<std::string> not_applicable() const override { return reason_; }
  const std::vector<ParameterSpec>& parameters() const override { return parameters_; }
  std::vector<std::pair<std::string, std::string>> notes() const override {
    return {{"time", column_.empty() ? "none" : column_}};
  }
  int stage() const override { return 5; }
  void apply(std::size_t run, std::span<const double> v, Plan& plan) const override {
    plan.added_kN_per_cm += v[0] * time_[run];
  }

 private:
  std::string column_, unit_;
  std::vector<double> time_;
  std::optional<std::string> reason_;
  std::vector<ParameterSpec> parameters_;
};

// The dynamometer is zeroed at the start of each session (each day, or each time the logger is
// started), so its drift restarts there: an offset r t + q t^2 in the time t since the
// session's first run (hours from started_at_utc, else runs from run_order), q letting it bend
// (a warm-up that levels off, or one that speeds up).
class SessionDrift final : public Effect {
 public:
  explicit SessionDrift(const stats::MeasuredDataset& data) : source_(data.session_source) {
    if (!data.has_sessions()) {
      reason_ = "needs each run's session: a session column or started_at_utc";
    } else if (data.has_start_times()) {
      unit_ = "hour";
    } else if (data.has_run_order()) {
      unit_ = "run";
    } else {
      reason_ = "needs started_at_utc or run_order to time the runs within a session";
    }
    std::map<std::string, double> first;
    std::vector<double> t(data.runs.size(), 0.0);
    auto time_of = [&](const stats::MeasuredRun& r) {
      return unit_ == "hour" ? *r.started_at_s / 3600.0 : unit_ == "run" ? *r.run_order : 0.0;
    };
    if (!reason_) {
      for (const auto& r : data.runs) {
        auto [it, fresh] = first.try_emplace(*r.session, time_of(r));
        if (!fresh) it->second = std::min(it->second, time_of(r));
      }
      for (std::size_t i = 0; i < t.size(); ++i) t[i] = time_of(data.runs[i]) - first.at(*data.runs[i].session);
    }
    double t_max = 0.0, f_max = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      t_max = std::max(t_max, t[i]);
      f_max = std::max(f_max, std::abs(data.runs[i].measured_kN_per_cm));
    }
    time_ = t;
    sessions_ = first.size();
    if (!reason_ && sessions_ < 2) reason_ = "one session only: the same as instrument_drift";
    else if (!reason_ && t_max == 0.0) reason_ = "every run starts its session";
    // Over a session the drift is bounded by the largest draft measured.
    const double span = t_max > 0.0 ? t_max : 1.0, bound = std::max(f_max, 1e-6);
    const std::string u = unit_.empty() ? "run" : unit_;
    parameters_ = {{"drift_kN_per_cm_per_" + u, "kN/cm", -bound / span, bound / span, 0.0, {}},
                   {"curvature_kN_per_cm_per_" + u + "2", "kN/cm", -bound / (span * span), bound / (span * span), 0.0, {}}};
  }
  std::string name() const override { return "session_drift"; }
  std::string meaning() const override {
    return "the dynamometer's zero drifts within each session and is zeroed again at the next (temperature, "
           "warm-up of the load cell and its amplifier), so the offset restarts each day or session";
  }
  std::string signature() const override {
    return "residuals that rise (or fall) within each session and start again at zero in the next, the same for "
           "every treatment (additive): a saw-tooth in time";
  }
  std::string extension() const override {
    return "any model: an offset r t + q t^2 in the time since the session's first run added to the "
           "measured-side prediction; the instrument, not the soil, so the DEM scenario is unchanged";
  }
  std::optional<std::string> not_applicable() const override { return reason_; }
  const std::vector<ParameterSpec>& parameters() const override { return parameters_; }
  std::vector<std::pair<std::string, std::string>> notes() const override {
    return {{"session", source_ + " (" + std::to_string(sessions_) + " sessions)"},
            {"time", unit_ == "hour" ? "hours since the session's first run" : "runs since the session's first run"}};
  }
  int stage() const override { return 5; }
  void apply(std::size_t run, std::span<const double> v, Plan& plan) const override {
    plan.added_kN_per_cm += v[0] * time_[run] + v[1] * time_[run] * time_[run];
  }

 private:
  std::string source_, unit_;
  std::vector<double> time_;
  std::size_t sessions_ = 0;
  std::optional<std::string> reason_;
  std::vector<ParameterSpec> parameters_;
};

}  // namespace

std::vector<std::string> effect_names() {
  return {"attained_depth", "soil_layer",      "spatial_strength", "tool_adhesion",
          "speed_inertia",  "instrument_drift", "session_drift"};
}

std::vector<std::unique_ptr<Effect>> effect_library(const stats::MeasuredDataset& data, const Baseline& baseline) {
  std::vector<std::unique_ptr<Effect>> out;
  out.push_back(std::make_unique<AttainedDepth>(data));
  out.push_back(std::make_unique<SoilLayer>(data));
  out.push_back(std::make_unique<SpatialStrength>(data));
  out.push_back(std::make_unique<ToolAdhesion>(baseline));
  out.push_back(std::make_unique<SpeedInertia>(data, baseline));
  out.push_back(std::make_unique<InstrumentDrift>(data));
  out.push_back(std::make_unique<SessionDrift>(data));
  return out;
}

double face_adhesion_kN_per_cm(double adhesion_kPa, double depth_cm, double rake_deg) {
  // Tangential adhesion a over the face of length d / sin(rake), horizontal component cos(rake):
  // a d cot(rake) per unit width, kN/m; / 100 -> kN/cm.
  const double rake_rad = units::deg_to_rad(rake_deg);
  return adhesion_kPa * units::cm_to_m(depth_cm) * std::cos(rake_rad) / std::sin(rake_rad) / 100.0;
}

Plan plan_for(const stats::MeasuredDataset& data, std::size_t run, const std::vector<AppliedEffect>& effects) {
  Plan plan;
  plan.working_depth_cm = data.runs[run].treatment.depth_cm;
  for (int stage = 0; stage <= 5; ++stage)
    for (const auto& e : effects)
      if (e.effect->stage() == stage) e.effect->apply(run, e.values, plan);
  return plan;
}

double evaluate(const Baseline& baseline, const stats::MeasuredDataset& data, std::size_t run, std::span<const double> calibration,
                const std::vector<AppliedEffect>& effects) {
  const stats::MeasuredRun& r = data.runs[run];
  const Plan plan = plan_for(data, run, effects);

  const double adhesion_in_model = baseline.represents_adhesion() ? plan.adhesion_kPa : 0.0;
  auto draft = [&](double depth_cm, double ratio) {
    return baseline.specific_draft(run, {depth_cm, ratio, adhesion_in_model}, calibration);
  };
  const double d = plan.working_depth_cm;
  double f = 0.0;
  if (plan.layer_depth_cm && d > *plan.layer_depth_cm) {
    const double z = *plan.layer_depth_cm;
    const double s = plan.strength_ratio, k = plan.layer_strength_ratio;
    f = draft(z, s) + draft(d, k * s) - draft(z, k * s);
  } else {
    f = draft(d, plan.strength_ratio);
  }
  if (!baseline.represents_adhesion()) f += face_adhesion_kN_per_cm(plan.adhesion_kPa, d, r.treatment.rake_deg);
  return f + plan.added_kN_per_cm;
}

}  // namespace draftlab::loop

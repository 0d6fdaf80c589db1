#pragma once
// Unit conversions used across draftlab. Names carry the unit; SI inside the DEM.

namespace draftlab::units {

inline constexpr double kSecondsPerHour = 3600.0;
inline constexpr double kMetresPerKilometre = 1000.0;
inline constexpr double kNewtonsPerKilonewton = 1000.0;
inline constexpr double kCentimetresPerMetre = 100.0;
inline constexpr double kStandardGravity_m_per_s2 = 9.80665;  // CGPM 1901, exact
inline constexpr double kNewtonsPerPoundForce = 4.4482216152605;  // lbf = 0.45359237 kg x g_n, exact
inline constexpr double kWattsPerKilowatt = 1000.0;

constexpr double kph_to_m_per_s(double speed_kph) {
  return speed_kph * kMetresPerKilometre / kSecondsPerHour;
}
constexpr double m_per_s_to_kph(double speed_m_per_s) {
  return speed_m_per_s * kSecondsPerHour / kMetresPerKilometre;
}
constexpr double kN_to_N(double force_kN) { return force_kN * kNewtonsPerKilonewton; }
constexpr double N_to_kN(double force_N) { return force_N / kNewtonsPerKilonewton; }
constexpr double cm_to_m(double length_cm) { return length_cm / kCentimetresPerMetre; }
constexpr double m_to_cm(double length_m) { return length_m * kCentimetresPerMetre; }

// Specific draft: draft per unit tool width, the thesis's kN/cm.
constexpr double specific_draft_kN_per_cm(double draft_kN, double width_cm) { return draft_kN / width_cm; }
constexpr double draft_kN_from_specific(double specific_kN_per_cm, double width_cm) {
  return specific_kN_per_cm * width_cm;
}

// Drawbar power: force times speed. kN x m/s = kW.
constexpr double drawbar_power_kW(double draft_kN, double speed_kph) {
  return draft_kN * kph_to_m_per_s(speed_kph);
}

constexpr double deg_to_rad(double angle_deg) { return angle_deg * 3.14159265358979323846 / 180.0; }
constexpr double rad_to_deg(double angle_rad) { return angle_rad * 180.0 / 3.14159265358979323846; }

}  // namespace draftlab::units

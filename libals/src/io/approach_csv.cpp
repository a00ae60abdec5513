#include "als/io/approach_csv.hpp"

#include <sstream>
#include <stdexcept>

namespace als::io {

std::string approach_runs_csv_header() {
  return "run,touched_down,waved_off,waveoff_reason,waveoff_time_to_go_s,touchdown_time_s,touchdown_point_m,"
         "sink_rate_m_s,wire,undershoot,max_abs_error_window_m,samples,phase,gain_m_per_rad_s,tau1_s,tau2_s,"
         "initial_offset_m,headwind_m_s,deck_phase_rad,seed,crosswind_m_s,mass_scale,cg_shift_mac,w20_m_s,shear,radar_sigma_m,"
         "lateral_offset_m,heading_error_rad,touchdown_lateral_m,touchdown_crab_rad\n";
}

std::string approach_run_csv_row(const ApproachOutcome& o, const ApproachRun& d) {
  std::ostringstream s;
  s.precision(17);
  s << o.index << ',' << o.touched_down << ',' << o.waved_off << ',' << to_string(o.waveoff_reason) << ','
    << o.waveoff_time_to_go_s << ',' << o.touchdown_time_s << ',' << o.touchdown_point_m << ',' << o.sink_rate_m_s
    << ',' << o.wire << ',' << o.undershoot << ',' << o.max_abs_error_window_m << ',' << o.samples << ','
    << to_string(o.phase) << ',' << d.aircraft.gain_m_per_rad_s << ',' << d.aircraft.tau1_s << ','
    << d.aircraft.tau2_s << ',' << d.initial_offset_m << ',' << d.headwind_m_s << ',' << d.deck_phase_rad << ','
    << d.seed << ',' << d.crosswind_m_s << ',' << d.mass_scale << ',' << d.cg_shift_mac << ',' << d.w20_m_s << ','
    << d.shear << ',' << d.radar_sigma_m << ',' << d.lateral_offset_m << ',' << d.heading_error_rad << ','
    << o.touchdown_lateral_m << ',' << o.touchdown_crab_rad << '\n';
  return s.str();
}

std::string approach_runs_csv(std::span<const ApproachOutcome> outcomes, std::span<const ApproachRun> draws) {
  if (outcomes.size() != draws.size()) throw std::invalid_argument("approach_runs_csv: one draw per outcome expected");
  std::string text = approach_runs_csv_header();
  for (std::size_t k = 0; k < outcomes.size(); ++k) text += approach_run_csv_row(outcomes[k], draws[k]);
  return text;
}

}  // namespace als::io

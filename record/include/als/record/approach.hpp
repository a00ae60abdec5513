#pragma once
// A recording read as approaches: per aircraft, the radar samples and plans
// in the order the tracker received them, and the commands it answered
// with; and the figures a replay or a re-run is judged by.
//
// Costs are the paper's over the commands' error e(n) = r(n) − position:
//   J = ∫ e(t)² dt (trapezoid rule, als::integral_square_error), with Δt the
//   radar period; and the RMS and largest |e| and |δc|.
// Two command series are compared command by command, matched by the
// tracker's per-aircraft command number (seq): equal means the same
// pitch_cmd_rad to the last bit and the same track state.

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "als.h"
#include "als/record/mcap.hpp"

namespace als::record {

//! What a replay plays, in reception order: a radar sample (retiring its
//! aircraft when the radar wrote it with a dispose), a plan, or a radar
//! dispose without data (sample holds only the key); and the lateral axis's
//! samples and disposes the same way (lateral).
struct PlayEvent {
  enum class Kind { kSample, kPlan, kDispose, kLateralSample, kLateralDispose };
  Kind kind{Kind::kSample};
  bool retires{false};  //!< kSample, kLateralSample: written with a dispose
  std::uint64_t log_time_ns{0};
  als_wire_RadarSample sample{};
  als_wire_ApproachPlan plan{};
  als_wire_LateralSample lateral{};
  bool is_plan() const noexcept { return kind == Kind::kPlan; }
  bool is_lateral() const noexcept { return kind == Kind::kLateralSample || kind == Kind::kLateralDispose; }
  std::uint32_t aircraft_id() const noexcept {
    return is_plan() ? plan.aircraft_id : is_lateral() ? lateral.aircraft_id : sample.aircraft_id;
  }
};

struct RecordedAircraft {
  std::uint32_t id{0};
  std::uint64_t samples{0}, plans{0}, lateral_samples{0};
  std::vector<als_wire_PitchCommand> commands;            //!< as recorded, by seq
  //! The lateral axis's bank commands, by seq, in a pitch command's fields
  //! (pitch_form): the figures and the comparison are the pitch axis's.
  std::vector<als_wire_PitchCommand> bank_commands;
  std::optional<als_wire_AircraftStatus> last_status;  //!< the last tracker status of it
};

//! A bank command in a pitch command's fields: bank_cmd_rad as pitch_cmd_rad,
//! no approach fields.
als_wire_PitchCommand pitch_form(const als_wire_BankCommand& b) noexcept;

struct Recording {
  std::string path;
  ReadSummary summary;
  std::map<std::string, StringMap> metadata;
  std::vector<PlayEvent> events;  //!< every aircraft's samples and plans, in reception order
  std::map<std::uint32_t, RecordedAircraft> aircraft;
};

//! Reads and decodes a recording (complete, or cut short: then
//! summary.truncated_at is set), or its CSV export when path is a directory
//! (`als-record export --csv`: radar, plans, commands and disposes .csv).
//! A message or a row that does not decode throws std::runtime_error naming
//! the file and the message or line.
Recording load_recording(const std::string& path);

//! Figures of one command series.
struct SeriesFigures {
  std::uint64_t commands{0};
  std::array<std::uint64_t, 4> by_state{};  //!< acquiring, tracking, coasting, lost
  double cost_m2s{0.0};                     //!< J = ∫ e² dt [m²·s]
  double error_rms_m{0.0}, error_max_abs_m{0.0};
  double pitch_rms_rad{0.0}, pitch_max_abs_rad{0.0};
};
SeriesFigures figures(const std::vector<als_wire_PitchCommand>& commands, double dt_s);

//! Where two series first differ.
struct Divergence {
  std::uint64_t seq{0}, answers_seq{0};
  double expected_rad{0.0}, got_rad{0.0};
  std::string expected_state, got_state;
};
struct Comparison {
  std::uint64_t compared{0};  //!< commands of equal seq in both
  std::uint64_t equal{0};     //!< of those, bit-for-bit equal pitch and the same state
  std::uint64_t missing{0};   //!< in the expected series only
  std::uint64_t extra{0};     //!< in the other only
  double max_abs_difference_rad{0.0};
  std::optional<Divergence> first_divergence;
  bool identical() const noexcept { return missing == 0 && extra == 0 && equal == compared; }
};
Comparison compare(const std::vector<als_wire_PitchCommand>& expected, const std::vector<als_wire_PitchCommand>& got);

//! One command per seq, in seq order: a retirement's last command comes
//! twice (written, then written with its dispose).
std::vector<als_wire_PitchCommand> one_per_seq(std::vector<als_wire_PitchCommand> commands);

//! aircraft_id,seq,answers_seq,state,pitch_cmd_rad,error_m at full
//! precision (%.17g), one command per seq: two series compare as text.
std::string commands_csv(const std::map<std::uint32_t, std::vector<als_wire_PitchCommand>>& commands);

//! Sample fates by name, the non-zero ones: {"used": 400, "outlier": 1}.
nlohmann::json fates_json(std::span<const std::uint64_t, 15> by_fate);

nlohmann::json to_json(const SeriesFigures& f);
nlohmann::json to_json(const Comparison& c);

//! The report of a replay or a re-run: per aircraft the recorded figures,
//! the new series' figures and their comparison.
nlohmann::json report(const Recording& r, const std::map<std::uint32_t, std::vector<als_wire_PitchCommand>>& got,
                      double dt_s, const char* got_name);
//! The same for the lateral axis's bank commands (got in pitch_form), for
//! every aircraft with lateral samples; the figures' pitch_* are bank_*.
nlohmann::json lateral_report(const Recording& r,
                              const std::map<std::uint32_t, std::vector<als_wire_PitchCommand>>& got, double dt_s,
                              const char* got_name);

}  // namespace als::record

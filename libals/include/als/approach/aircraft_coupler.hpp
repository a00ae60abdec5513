#pragma once
// The aircraft's side of the coupling handshake (ACLS): its autopilot couples
// when the ground is ready and commands are arriving, flies the ground's
// commands while coupled, and disconnects ("tilt") when no command has
// arrived for tilt_after_s (2 s in ACLS). Uncoupled, it holds the last
// command it flew (level flight before the first).
//
//   couple      requested and a command arrived within tilt_after_s
//   tilt        coupled and t − t_last_command ≥ tilt_after_s
//   touchdown   weight on wheels: uncoupled, final
//
// The lateral axis's bank command is flown while coupled (wings level
// otherwise), within the coupler's bank limit: bank_limit_rad in capture,
// final_bank_limit_rad from the ten-second phase on (the last 12.5 s, near
// the ground), |φ| ≤ limit.
//
// als-sim plays it for every simulated aircraft; the offline approach runs
// the same block with a command every sample.

#include <cstdint>
#include <string_view>

namespace als {

enum class UncoupleReason : std::uint8_t {
  kNone,       //!< coupled, or never was
  kNotReady,   //!< the ground has not asked to couple yet
  kTilt,       //!< no command for tilt_after_s: the data link is stale
  kTouchdown,  //!< on the ground
};
std::string_view to_string(UncoupleReason r) noexcept;

struct AircraftCouplerParams {
  double tilt_after_s{2.0};  //!< no command this long: disconnect [s], in (0, 60]
  double bank_limit_rad{0.4363323129985824};        //!< the bank flown in capture, 25° [rad], in (0, π/2)
  double final_bank_limit_rad{0.17453292519943295}; //!< ... from the ten-second phase on, 10° [rad], in (0, bank_limit_rad]
  void validate() const;
  bool operator==(const AircraftCouplerParams&) const = default;
};

struct AircraftCouplerState {
  bool coupled{false};
  UncoupleReason reason{UncoupleReason::kNotReady};
  bool any_command{false};
  double last_command_s{0.0};      //!< when the last command arrived [s]
  std::uint64_t coupled_at_command{0};  //!< commands received when it coupled
  std::uint64_t commands{0};       //!< commands received
  std::uint64_t commands_flown{0}; //!< of which flown coupled
  double flown_pitch_rad{0.0};     //!< what the aircraft flies [rad]
  std::uint64_t couples{0};
  std::uint64_t tilts{0};
  bool operator==(const AircraftCouplerState&) const = default;
};

class AircraftCoupler {
 public:
  using Params = AircraftCouplerParams;
  using State = AircraftCouplerState;

  AircraftCoupler() : AircraftCoupler(Params{}) {}
  explicit AircraftCoupler(const Params& params) : params_((params.validate(), params)) {}

  void reset() noexcept { state_ = State{}; }

  //! A command δc [rad] arrived at t [s]; couple_requested: the ground is
  //! ready (or further). Returns what the aircraft now flies [rad].
  double command(double t_s, double pitch_cmd_rad, bool couple_requested) noexcept;
  //! Time passes to t [s] without a command: the tilt check.
  void tick(double t_s) noexcept;
  //! The bank the aircraft flies of the ground's bank command [rad]: it,
  //! within the limit of the phase (final: the ten-second phase or later),
  //! while coupled; wings level otherwise.
  double bank(double bank_cmd_rad, bool final_phase) const noexcept;
  //! Weight on wheels: final.
  void touchdown() noexcept;

  bool coupled() const noexcept { return state_.coupled; }
  //! Coupled and flying a command received after it coupled.
  bool flying_commands() const noexcept { return state_.coupled && state_.commands > state_.coupled_at_command; }
  double flown_pitch_rad() const noexcept { return state_.flown_pitch_rad; }
  const State& state() const noexcept { return state_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  State state_{};
};

}  // namespace als

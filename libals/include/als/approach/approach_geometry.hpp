#pragma once
// Where the approach goes: the glide slope through the aim point, the flare
// (runway) and the heaving deck (carrier), as functions of the aircraft's
// distance to the aim point along the approach course.
//
// Course coordinates. The radar measures the range along the course to its
// datum, a point past the touchdown zone (beside a runway; the ship's
// island), so the range stays positive to the stop:
//
//   d = range − (datum − aim)                distance to the aim point [m]
//   h_gs(d) = d tan γ                         the glide slope's height [m]
//
// Runway: the touchdown point is measured from the threshold, the aim point
// lies aim_point_m past it. Carrier: from the ramp; the aim point is the hook's
// touchdown point, half a wire spacing before the target wire, and the wire
// caught is the first one at or past the touchdown point (none: a bolter).
//
// The exponential flare (runway), as fixed-wing autopilots fly it (PX4's
// FW_LND_FL_TIME, ArduPilot's LAND_FLARE_SEC): from the flare height h_f on,
//
//   ḣ = −(h + h0) / τ   so   h(t) = (h_f + h0) e^(−(t − t_f)/τ) − h0,
//   h0 = v_td τ,  τ = h_f / (V tan γ − v_td)
//
// which leaves the glide slope without a kink (ḣ = −V tan γ at h_f) and
// reaches the runway at the sink rate v_td. A flare from a time sets
// h_f = V tan γ t_flare. Carrier: no flare; the deck heaves as
//
//   z_deck(t) = A sin(ω t + φ) = A (sin ωt cos φ + cos ωt sin φ),  ω = 2π / P
//
// computed in that expanded form everywhere, so that a campaign shares
// sin ωt and cos ωt among its lanes (each with its own φ) and still computes
// exactly what the tracker computes for one aircraft.
//
// The carrier's landing area is its angled deck, whose centreline (the
// lateral axis's course) the ship carries across the approach as it
// steams along its keel, and sways:
//
//   y_c(t) = V_s sin θ_d t + A_s sin(2π t / P_s)     [m, + right], t from lock-on
//
// (θ_d the deck's angle to port of the keel, V_s the ship's speed). The
// ship's radar measures the aircraft against it (y − y_c), and the
// touchdown's lateral position is against it; on a runway y_c = 0.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace als {

enum class ApproachProfile : std::uint8_t { kRunway, kCarrier };
std::string_view to_string(ApproachProfile p) noexcept;
//! "runway" or "carrier"; throws std::invalid_argument naming both.
ApproachProfile parse_approach_profile(std::string_view name);

struct ApproachGeometryParams {
  ApproachProfile profile{ApproachProfile::kRunway};
  double glide_slope_deg{3.0};          //!< γ [deg], in (0, 10]
  //! runway: the aim point past the threshold; carrier: the hook's aim point
  //! past the ramp (set from the wires unless given) [m]
  double aim_point_m{305.0};
  double radar_datum_m{1500.0};         //!< the radar's range datum past the threshold or ramp [m]
  double flare_height_m{30.0};          //!< runway: h_f [m], >= 0 (0: no flare)
  double flare_time_s{0.0};             //!< runway: flare this long before the glide slope's touchdown [s] (0: by height)
  double touchdown_sink_rate_m_s{0.6};  //!< runway: v_td, the flare's design sink rate [m/s]
  double deck_heave_amplitude_m{0.0};   //!< carrier: A [m]
  double deck_heave_period_s{9.0};      //!< carrier: P [s]
  double deck_heave_phase_rad{0.0};     //!< carrier: φ [rad]
  double first_wire_m{48.0};            //!< carrier: wire 1 past the ramp [m]
  double wire_spacing_m{12.0};          //!< carrier: between wires [m]
  std::uint64_t wire_count{4};          //!< carrier: arresting wires [-]
  std::uint64_t target_wire{3};         //!< carrier: the wire aimed at [-]
  double deck_angle_deg{0.0};           //!< carrier: θ_d, the angled deck's centreline to port of the keel [deg], in [0, 30]
  double ship_speed_m_s{0.0};           //!< carrier: V_s, the ship's speed along its keel [m/s], in [0, 30]
  double deck_sway_amplitude_m{0.0};    //!< carrier: A_s, the deck's sway across the centreline [m], in [0, 10]
  double deck_sway_period_s{12.0};      //!< carrier: P_s [s]

  //! The runway's defaults (3°, 305 m, a 30 m flare to 0.6 m/s).
  static ApproachGeometryParams runway();
  //! The carrier's defaults (3.5°, the 3-wire, no flare, the deck heaving 1 m
  //! every 9 s; the angled deck 9° to port, the ship at 10 kt, no sway).
  static ApproachGeometryParams carrier();

  void validate() const;
  bool operator==(const ApproachGeometryParams&) const = default;
};

//! A digest of every field of g (FNV-1a over their values, in declaration
//! order): what an approach plan carries, so that a tracker can tell whether
//! the plan was made for the geometry it flies. Never 0.
std::uint32_t geometry_digest(const ApproachGeometryParams& g) noexcept;
//! "carrier 3.5° aim 54 m datum 1500 m" into text (at most size bytes, with
//! its NUL); no allocation. Returns text.
char* describe(const ApproachGeometryParams& g, char* text, std::size_t size) noexcept;

class ApproachGeometry {
 public:
  using Params = ApproachGeometryParams;

  ApproachGeometry() : ApproachGeometry(Params{}) {}
  explicit ApproachGeometry(const Params& params);

  const Params& params() const noexcept { return params_; }
  double tan_glide_slope() const noexcept { return tan_gamma_; }

  //! d, the distance to the aim point [m], from the radar's range [m].
  double to_aim_m(double range_m) const noexcept { return range_m - datum_to_aim_m_; }
  //! The radar's range [m] at the distance d [m] to the aim point.
  double range_m(double to_aim_m) const noexcept { return to_aim_m + datum_to_aim_m_; }
  //! The touchdown point past the threshold (or ramp) [m], from d at touchdown.
  double touchdown_point_m(double to_aim_m) const noexcept { return params_.aim_point_m - to_aim_m; }
  //! h_gs(d) [m].
  double glide_slope_m(double to_aim_m) const noexcept { return to_aim_m * tan_gamma_; }

  //! The flare height h_f [m] at ground speed V [m/s] (0: no flare).
  double flare_height_m(double ground_speed_m_s) const noexcept;
  //! τ [s] of the flare entered at h_f [m] at ground speed V [m/s].
  double flare_tau_s(double flare_height_m, double ground_speed_m_s) const noexcept;
  //! h0 = v_td τ [m].
  double flare_offset_m(double tau_s) const noexcept { return params_.touchdown_sink_rate_m_s * tau_s; }

  //! sin ωt and cos ωt of the heave at t, and sin φ, cos φ of a phase.
  struct Angle {
    double sin{0.0}, cos{1.0};
  };
  Angle deck_angle(double t_s) const noexcept;
  static Angle phase_angle(double phase_rad) noexcept;
  //! z_deck [m] and ż_deck [m/s] at the angle ωt with the phase φ (carrier; 0 on a runway).
  double deck_m(const Angle& wt, const Angle& phi) const noexcept;
  double deck_rate_m_s(const Angle& wt, const Angle& phi) const noexcept;
  //! z_deck(t) [m] with the deck's phase φ [rad].
  double deck_m(double t_s, double phase_rad) const noexcept {
    return deck_m(deck_angle(t_s), phase_angle(phase_rad));
  }
  //! ż_deck(t) [m/s].
  double deck_rate_m_s(double t_s, double phase_rad) const noexcept {
    return deck_rate_m_s(deck_angle(t_s), phase_angle(phase_rad));
  }
  //! y_c(t), the landing area's centreline right of the course at t [s]
  //! from lock-on [m] (carrier; 0 on a runway).
  double centreline_m(double t_s) const noexcept;
  //! The wire caught by a hook touching down at x [m] past the ramp: 1..wire_count, 0: a bolter
  //! (or x < 0: a ramp strike).
  std::uint32_t wire_caught(double touchdown_point_m) const noexcept;

 private:
  bool heaves() const noexcept {
    return params_.profile == ApproachProfile::kCarrier && params_.deck_heave_amplitude_m != 0.0;
  }

  Params params_;
  double tan_gamma_;
  double datum_to_aim_m_;
  double omega_rad_s_;
  double drift_m_s_;       // V_s sin θ_d (carrier)
  double sway_rad_s_;      // 2π / P_s
};

}  // namespace als

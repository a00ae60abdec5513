#include "als/sim/fault_schedule.hpp"

#include <algorithm>
#include <cmath>

#include "als/units.hpp"

namespace als::sim {

FaultSchedule::FaultSchedule(const RadarFaults::Params& params, const ProcessFaults& process, bool first_aircraft)
    : faults_(params), process_(process), first_aircraft_(first_aircraft) {}

RadarFaults::Decision FaultSchedule::decide(std::uint64_t n, double t_s, double measured_m) {
  auto d = faults_.decide(t_s, measured_m);
  if (first_aircraft_ && process_.nonfinite_at && *process_.nonfinite_at == n) {
    d.altitude_m = std::nan("");  // the tracker must refuse it; the aircraft flies on
    d.corrupted = d.must_not_be_used = true;
    ++injected_;
  }
  must_not_use_.push_back(d.must_not_be_used);
  return d;
}

void FaultSchedule::hold(const als_wire_RadarSample& s, std::int64_t stamp, const RadarFaults::Decision& d,
                         std::uint64_t n, std::int64_t published_ns, double dt_s) {
  const auto slots = d.reorder ? 1 : static_cast<std::uint64_t>(std::ceil(d.delay_s / dt_s));
  held_.push_back({s, stamp, published_ns + (d.reorder ? to_ns(dt_s) : to_ns(d.delay_s)),
                   n + std::max<std::uint64_t>(1, slots)});
}

}  // namespace als::sim

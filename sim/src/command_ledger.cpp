#include "als/sim/command_ledger.hpp"

#include <algorithm>

namespace als::sim {

template <class C>
void CommandLedgerT<C>::begin_interval(std::uint64_t n, bool faulted) noexcept {
  n_ = n;
  faulted_ = faulted;
  answered_ = false;
  got_command_ = false;
}

template <class C>
void CommandLedgerT<C>::end_interval() noexcept {
  if (!got_command_) ++missing;
}

template <class C>
typename CommandLedgerT<C>::Verdict CommandLedgerT<C>::on_command(const C& c, dds_instance_handle_t writer,
                                                 Mode mode, std::int64_t now_ns, bool answers_must_not_use) {
  if (writer != writer_) {
    writer_ = writer;
    cmd_seq_ = 0;
    ++writers_seen;
  }
  const int state = static_cast<int>(c.state);
  if (state >= 0 && state < 4) ++by_state[static_cast<std::size_t>(state)];
  if (c.state != als_wire_TRACK_TRACKING && c.state != als_wire_TRACK_ACQUIRING) left_tracking = true;
  const bool coast = c.state == als_wire_TRACK_COASTING || c.state == als_wire_TRACK_LOST;
  if (c.state == als_wire_TRACK_COASTING) ++coasting;
  if (c.state == als_wire_TRACK_LOST) ++lost;
  if (!coast && answers_must_not_use) ++bad_samples_used;
  Verdict v;
  v.newer = c.seq > cmd_seq_;
  if (v.newer) {
    if (last_command_ns_ != 0) max_command_gap_ns = std::max(max_command_gap_ns, now_ns - last_command_ns_);
    last_command_ns_ = now_ns;
    got_command_ = true;
  }
  if (!coast && c.answers_seq == n_ && !answered_ && !faulted_) {
    answered_ = v.answers = true;
    answer_ = c;
    answer_rtt_ns_ = now_ns - c.answers_measured_at_ns;
    rtt_ns.push_back(answer_rtt_ns_);
    ++on_time;
  } else if (mode == Mode::kLockstep && !answered_ && v.newer && (faulted_ || coast)) {
    // Lockstep: what the tracker made of a faulted slot is flown, and so
    // is a coasting command (the tracker passed this slot's deadline).
    answered_ = v.answers = true;
    answer_ = c;
  } else if (!coast && c.answers_seq < n_ && v.newer) {
    ++late;  // answers an earlier sample, after the next one left
    rtt_ns.push_back(now_ns - c.answers_measured_at_ns);
  } else if (!coast) {
    ++stale;
  }
  return v;
}

template class CommandLedgerT<als_wire_PitchCommand>;
template class CommandLedgerT<als_wire_BankCommand>;

}  // namespace als::sim

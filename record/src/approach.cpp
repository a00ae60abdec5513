#include "als/record/approach.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <type_traits>
#include <bit>
#include <cstdio>
#include <cmath>
#include <string_view>

#include "als/analysis/costs.hpp"
#include "als/loop/aircraft_track.hpp"
#include "als/record/csv.hpp"
#include "als/record/wire_cdr.hpp"
#include "als_dds/topic_names.hpp"
#include "als_dds/wire_fields.hpp"

namespace als::record {

namespace fs = std::filesystem;

namespace {

std::string state_of(als_wire_TrackState s) { return std::string(wire::name_of(s)); }

}  // namespace

namespace {

// Gathers a recording's messages, from the MCAP file or its CSV export.
class Builder {
 public:
  explicit Builder(std::string path) { r_.path = std::move(path); }
  void radar(std::uint64_t log_time_ns, std::uint32_t sequence, const als_wire_RadarSample& s) {
    PlayEvent e;
    e.log_time_ns = log_time_ns;
    e.sample = s;
    of(s.aircraft_id).samples++;
    radar_event_[sequence] = r_.events.size();
    r_.events.push_back(e);
  }
  void plan(std::uint64_t log_time_ns, const als_wire_ApproachPlan& p) {
    PlayEvent e;
    e.kind = PlayEvent::Kind::kPlan;
    e.log_time_ns = log_time_ns;
    e.plan = p;
    of(p.aircraft_id).plans++;
    r_.events.push_back(e);
  }
  void command(const als_wire_PitchCommand& c) { of(c.aircraft_id).commands.push_back(c); }
  void lateral(std::uint64_t log_time_ns, std::uint32_t sequence, const als_wire_LateralSample& s) {
    PlayEvent e;
    e.kind = PlayEvent::Kind::kLateralSample;
    e.log_time_ns = log_time_ns;
    e.lateral = s;
    of(s.aircraft_id).lateral_samples++;
    lateral_event_[sequence] = r_.events.size();
    r_.events.push_back(e);
  }
  void bank(const als_wire_BankCommand& c) { of(c.aircraft_id).bank_commands.push_back(pitch_form(c)); }
  void status(const DecodedStatus& s) {
    for (const auto& st : s.aircraft)
      if (auto it = r_.aircraft.find(st.aircraft_id); it != r_.aircraft.end()) it->second.last_status = st;
  }
  void dispose(std::uint64_t log_time_ns, const Dispose& d) {
    // The radar's disposes (of either axis) retire aircraft; others are not played.
    const bool lateral = d.topic == dds::kLateralTopic;
    if (d.topic != dds::kRadarTopic && !lateral) return;
    auto& by_sequence = lateral ? lateral_event_ : radar_event_;
    if (d.sequence) {
      if (const auto it = by_sequence.find(*d.sequence); it != by_sequence.end()) r_.events[it->second].retires = true;
      return;
    }
    PlayEvent e;
    e.kind = lateral ? PlayEvent::Kind::kLateralDispose : PlayEvent::Kind::kDispose;
    e.log_time_ns = log_time_ns;
    e.sample.aircraft_id = d.key;
    e.lateral.aircraft_id = d.key;
    r_.events.push_back(e);
  }
  Recording& recording() { return r_; }

  Recording finish() {
    // Reception order, a plan before a sample taken in the same instant (the
    // recorder takes a batch of each topic at one reception time).
    std::stable_sort(r_.events.begin(), r_.events.end(), [](const PlayEvent& a, const PlayEvent& b) {
      if (a.log_time_ns != b.log_time_ns) return a.log_time_ns < b.log_time_ns;
      return a.is_plan() && !b.is_plan();
    });
    const auto by_seq = [](const als_wire_PitchCommand& x, const als_wire_PitchCommand& y) { return x.seq < y.seq; };
    for (auto& [id, a] : r_.aircraft) {
      std::stable_sort(a.commands.begin(), a.commands.end(), by_seq);
      std::stable_sort(a.bank_commands.begin(), a.bank_commands.end(), by_seq);
    }
    return std::move(r_);
  }

 private:
  RecordedAircraft& of(std::uint32_t id) {
    auto& a = r_.aircraft[id];
    a.id = id;
    return a;
  }
  Recording r_;
  std::map<std::uint32_t, std::size_t> radar_event_;    // recorded sequence -> index in events
  std::map<std::uint32_t, std::size_t> lateral_event_;  // the same, the lateral axis's samples
};

// The CSV export (als-record export --csv, record/csv.hpp): every member of
// each row's wire type by name, as the recording has it.
Recording load_csv(const std::string& dir) {
  Builder b(dir);
  const fs::path d(dir);
  for (CsvReader c(d, "radar.csv"); c.next();) {
    const auto m = c.message();
    b.radar(m.log_time_ns, m.sequence, c.get<als_wire_RadarSample>());
  }
  for (CsvReader c(d, "plans.csv"); c.next();) b.plan(c.message().log_time_ns, c.get<als_wire_ApproachPlan>());
  for (CsvReader c(d, "commands.csv"); c.next();) b.command(c.get<als_wire_PitchCommand>());
  // The lateral axis's (an export made before it has neither file).
  if (fs::exists(d / "lateral.csv"))
    for (CsvReader c(d, "lateral.csv"); c.next();) {
      const auto m = c.message();
      b.lateral(m.log_time_ns, m.sequence, c.get<als_wire_LateralSample>());
    }
  if (fs::exists(d / "bank.csv"))
    for (CsvReader c(d, "bank.csv"); c.next();) b.bank(c.get<als_wire_BankCommand>());
  if (fs::exists(d / "disposes.csv"))
    for (CsvReader c(d, "disposes.csv"); c.next();) {
      const auto m = c.message();
      Dispose x{c.cell("topic"), 0, std::nullopt};
      const auto number = [&](const char* column) {
        const std::string& v = c.cell(column);
        std::uint32_t out = 0;
        const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
        if (ec != std::errc() || p != v.data() + v.size())
          throw std::runtime_error(dir + "/disposes.csv: " + column + " = '" + v + "': expected an integer");
        return out;
      };
      x.key = number("key");
      if (!c.cell("data_sequence").empty()) x.sequence = number("data_sequence");
      b.dispose(m.log_time_ns, x);
    }
  b.recording().summary.complete = true;
  return b.finish();
}

}  // namespace

Recording load_recording(const std::string& path) {
  if (fs::is_directory(path)) return load_csv(path);
  Builder b(path);
  Reader reader(path);
  std::map<std::uint16_t, std::string> topic_of;
  Reader::Handlers h;
  h.channel = [&](const Channel& c) { topic_of[c.id] = c.topic; };
  h.metadata = [&](const Metadata& m) { b.recording().metadata[m.name] = m.entries; };
  h.message = [&](const MessageView& m) {
    const std::string& topic = topic_of[m.channel_id];
    try {
      if (topic == dds::kRadarTopic) {
        als_wire_RadarSample s{};
        decode(m.data, s);
        b.radar(m.log_time_ns, m.sequence, s);
      } else if (topic == dds::kPlanTopic) {
        als_wire_ApproachPlan p{};
        decode(m.data, p);
        b.plan(m.log_time_ns, p);
      } else if (topic == dds::kCommandTopic) {
        als_wire_PitchCommand c{};
        decode(m.data, c);
        b.command(c);
      } else if (topic == dds::kLateralTopic) {
        als_wire_LateralSample s{};
        decode(m.data, s);
        b.lateral(m.log_time_ns, m.sequence, s);
      } else if (topic == dds::kBankTopic) {
        als_wire_BankCommand c{};
        decode(m.data, c);
        b.bank(c);
      } else if (topic == kDisposeTopic) {
        b.dispose(m.log_time_ns, parse_dispose(m.data));
      } else if (topic == dds::kStatusTopic) {
        DecodedStatus s;
        decode(m.data, s);
        b.status(s);
      }
    } catch (const CdrError& e) {
      throw std::runtime_error(path + ": the " + topic + " message of sequence " + std::to_string(m.sequence) +
                               " does not decode: " + e.what());
    }
  };
  b.recording().summary = reader.read(h);
  return b.finish();
}

als_wire_PitchCommand pitch_form(const als_wire_BankCommand& b) noexcept {
  als_wire_PitchCommand c{};
  c.aircraft_id = b.aircraft_id;
  c.seq = b.seq;
  c.answers_seq = b.answers_seq;
  c.answers_measured_at_ns = b.answers_measured_at_ns;
  c.pitch_cmd_rad = b.bank_cmd_rad;
  c.state = b.state;
  c.reference_m = b.reference_m;
  c.position_m = b.position_m;
  c.error_m = b.error_m;
  c.ze_m = b.ze_m;
  c.error_rate_m_s = b.error_rate_m_s;
  c.error_acc_m_s2 = b.error_acc_m_s2;
  return c;
}

SeriesFigures figures(const std::vector<als_wire_PitchCommand>& commands, double dt_s) {
  SeriesFigures f;
  f.commands = commands.size();
  std::vector<double> errors;
  errors.reserve(commands.size());
  double e2 = 0.0, p2 = 0.0;
  for (const auto& c : commands) {
    const auto s = static_cast<unsigned>(c.state);
    if (s < f.by_state.size()) ++f.by_state[s];
    errors.push_back(c.error_m);
    e2 += c.error_m * c.error_m;
    p2 += c.pitch_cmd_rad * c.pitch_cmd_rad;
    f.error_max_abs_m = std::max(f.error_max_abs_m, std::abs(c.error_m));
    f.pitch_max_abs_rad = std::max(f.pitch_max_abs_rad, std::abs(c.pitch_cmd_rad));
  }
  if (!commands.empty()) {
    const auto n = static_cast<double>(commands.size());
    f.error_rms_m = std::sqrt(e2 / n);
    f.pitch_rms_rad = std::sqrt(p2 / n);
    f.cost_m2s = integral_square_error(errors, dt_s);
  }
  return f;
}

Comparison compare(const std::vector<als_wire_PitchCommand>& expected, const std::vector<als_wire_PitchCommand>& got) {
  Comparison c;
  std::map<std::uint64_t, const als_wire_PitchCommand*> by_seq;
  for (const auto& g : got) by_seq[g.seq] = &g;
  std::map<std::uint64_t, int> seen;
  for (const auto& e : expected) {
    const auto it = by_seq.find(e.seq);
    if (it == by_seq.end()) {
      ++c.missing;
      continue;
    }
    seen[e.seq] = 1;
    const als_wire_PitchCommand& g = *it->second;
    ++c.compared;
    const bool same = std::bit_cast<std::uint64_t>(e.pitch_cmd_rad) == std::bit_cast<std::uint64_t>(g.pitch_cmd_rad) &&
                      e.state == g.state;
    if (same) {
      ++c.equal;
    } else if (!c.first_divergence) {
      c.first_divergence = Divergence{e.seq, e.answers_seq, e.pitch_cmd_rad, g.pitch_cmd_rad, state_of(e.state),
                                      state_of(g.state)};
    }
    c.max_abs_difference_rad = std::max(c.max_abs_difference_rad, std::abs(e.pitch_cmd_rad - g.pitch_cmd_rad));
  }
  for (const auto& g : got)
    if (!seen.contains(g.seq)) ++c.extra;
  return c;
}

nlohmann::json fates_json(std::span<const std::uint64_t, 15> by_fate) {
  static_assert(kSampleFates == 15, "the wire's samples_by_fate has 15 entries");
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t k = 0; k < kSampleFates; ++k)
    if (by_fate[k] > 0) j[std::string(to_string(static_cast<SampleFate>(k)))] = by_fate[k];
  return j;
}

nlohmann::json to_json(const SeriesFigures& f) {
  return {{"commands", f.commands},
          {"commands_by_state",
           {{"acquiring", f.by_state[0]}, {"tracking", f.by_state[1]}, {"coasting", f.by_state[2]}, {"lost", f.by_state[3]}}},
          {"cost_m2s", f.cost_m2s},
          {"error_rms_m", f.error_rms_m},
          {"error_max_abs_m", f.error_max_abs_m},
          {"pitch_rms_rad", f.pitch_rms_rad},
          {"pitch_max_abs_rad", f.pitch_max_abs_rad}};
}

nlohmann::json to_json(const Comparison& c) {
  nlohmann::json j = {{"compared", c.compared},
                      {"equal", c.equal},
                      {"missing", c.missing},
                      {"extra", c.extra},
                      {"identical", c.identical()},
                      {"max_abs_difference_rad", c.max_abs_difference_rad}};
  if (c.first_divergence) {
    const auto& d = *c.first_divergence;
    j["first_divergence"] = {{"seq", d.seq},           {"answers_seq", d.answers_seq},
                             {"recorded_rad", d.expected_rad}, {"got_rad", d.got_rad},
                             {"recorded_state", d.expected_state}, {"got_state", d.got_state}};
  } else {
    j["first_divergence"] = nullptr;
  }
  return j;
}

std::vector<als_wire_PitchCommand> one_per_seq(std::vector<als_wire_PitchCommand> v) {
  std::stable_sort(v.begin(), v.end(),
                   [](const als_wire_PitchCommand& x, const als_wire_PitchCommand& y) { return x.seq < y.seq; });
  v.erase(std::unique(v.begin(), v.end(),
                      [](const als_wire_PitchCommand& x, const als_wire_PitchCommand& y) { return x.seq == y.seq; }),
          v.end());
  return v;
}

std::string commands_csv(const std::map<std::uint32_t, std::vector<als_wire_PitchCommand>>& commands) {
  std::string csv = "aircraft_id,seq,answers_seq,state,pitch_cmd_rad,error_m\n";
  char line[256];
  for (const auto& [id, cmds] : commands)
    for (const auto& c : one_per_seq(cmds)) {
      std::snprintf(line, sizeof line, "%u,%llu,%llu,%s,%.17g,%.17g\n", id, static_cast<unsigned long long>(c.seq),
                    static_cast<unsigned long long>(c.answers_seq), state_of(c.state).c_str(), c.pitch_cmd_rad,
                    c.error_m);
      csv += line;
    }
  return csv;
}

namespace {

// One aircraft's recorded series against got's: figures and comparison.
nlohmann::json compared(const std::vector<als_wire_PitchCommand>& recorded_commands,
                        const std::map<std::uint32_t, std::vector<als_wire_PitchCommand>>& got, std::uint32_t id,
                        double dt_s, const char* got_name, bool& all) {
  static const std::vector<als_wire_PitchCommand> none;
  const auto it = got.find(id);
  const auto mine = one_per_seq(it != got.end() ? it->second : none);
  const auto recorded = one_per_seq(recorded_commands);
  const Comparison c = compare(recorded, mine);
  all = all && c.identical();
  return {{"aircraft_id", id},
          {"recorded", to_json(figures(recorded, dt_s))},
          {got_name, to_json(figures(mine, dt_s))},
          {"comparison", to_json(c)}};
}

// A bank series' figures under their own names.
void bank_names(nlohmann::json& figures_json) {
  for (const char* k : {"pitch_rms_rad", "pitch_max_abs_rad"}) {
    std::string name(k);
    figures_json[name.replace(0, 5, "bank")] = figures_json[k];
    figures_json.erase(k);
  }
}

}  // namespace

nlohmann::json report(const Recording& r, const std::map<std::uint32_t, std::vector<als_wire_PitchCommand>>& got,
                      double dt_s, const char* got_name) {
  nlohmann::json j = {{"recording", r.path}, {"complete", r.summary.complete}, {"dt_s", dt_s},
                      {"aircraft", nlohmann::json::array()}};
  bool all = true;
  for (const auto& [id, a] : r.aircraft) {
    nlohmann::json x = compared(a.commands, got, id, dt_s, got_name, all);
    x["samples"] = a.samples;
    x["plans"] = a.plans;
    if (a.last_status) x["recorded_sample_fates"] = fates_json(a.last_status->samples_by_fate);
    j["aircraft"].push_back(x);
  }
  j["identical"] = all;
  return j;
}

nlohmann::json lateral_report(const Recording& r,
                              const std::map<std::uint32_t, std::vector<als_wire_PitchCommand>>& got, double dt_s,
                              const char* got_name) {
  nlohmann::json j = {{"aircraft", nlohmann::json::array()}};
  bool all = true;
  for (const auto& [id, a] : r.aircraft) {
    if (a.lateral_samples == 0) continue;
    nlohmann::json x = compared(a.bank_commands, got, id, dt_s, got_name, all);
    x["samples"] = a.lateral_samples;
    bank_names(x["recorded"]);
    bank_names(x[got_name]);
    j["aircraft"].push_back(x);
  }
  j["identical"] = all;
  return j;
}

}  // namespace als::record

#include "als/record/approach.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cmath>
#include <string_view>

#include "als/analysis/costs.hpp"
#include "als/loop/aircraft_track.hpp"
#include "als/record/wire_cdr.hpp"
#include "als_dds/topic_names.hpp"

namespace als::record {

namespace {

std::string state_of(als_wire_TrackState s) {
  const auto v = static_cast<unsigned>(s);
  return v <= static_cast<unsigned>(als_wire_TRACK_LOST) ? std::string(to_string(static_cast<TrackState>(v)))
                                                          : "unknown";
}

}  // namespace

Recording load_recording(const std::string& path) {
  Recording r;
  r.path = path;
  Reader reader(path);
  std::map<std::uint16_t, std::string> topic_of;
  std::map<std::uint32_t, std::size_t> radar_event;  // recorded sequence -> index in r.events
  Reader::Handlers h;
  h.channel = [&](const Channel& c) { topic_of[c.id] = c.topic; };
  h.metadata = [&](const Metadata& m) { r.metadata[m.name] = m.entries; };
  h.message = [&](const MessageView& m) {
    const std::string& topic = topic_of[m.channel_id];
    try {
      if (topic == dds::kRadarTopic) {
        PlayEvent e;
        e.log_time_ns = m.log_time_ns;
        decode(m.data, e.sample);
        auto& a = r.aircraft[e.sample.aircraft_id];
        a.id = e.sample.aircraft_id;
        ++a.samples;
        radar_event[m.sequence] = r.events.size();
        r.events.push_back(e);
      } else if (topic == dds::kPlanTopic) {
        PlayEvent e;
        e.kind = PlayEvent::Kind::kPlan;
        e.log_time_ns = m.log_time_ns;
        decode(m.data, e.plan);
        auto& a = r.aircraft[e.plan.aircraft_id];
        a.id = e.plan.aircraft_id;
        ++a.plans;
        r.events.push_back(e);
      } else if (topic == dds::kCommandTopic) {
        als_wire_PitchCommand c{};
        decode(m.data, c);
        auto& a = r.aircraft[c.aircraft_id];
        a.id = c.aircraft_id;
        a.commands.push_back(c);
      } else if (topic == kDisposeTopic) {
        const Dispose d = parse_dispose(m.data);
        if (d.topic != dds::kRadarTopic) return;  // the radar's disposes retire aircraft; others are not played
        if (d.sequence) {
          if (const auto it = radar_event.find(*d.sequence); it != radar_event.end()) r.events[it->second].retires = true;
        } else {
          PlayEvent e;
          e.kind = PlayEvent::Kind::kDispose;
          e.log_time_ns = m.log_time_ns;
          e.sample.aircraft_id = d.key;
          r.events.push_back(e);
        }
      } else if (topic == dds::kStatusTopic) {
        DecodedStatus s;
        decode(m.data, s);
        for (const auto& st : s.aircraft)
          if (auto it = r.aircraft.find(st.aircraft_id); it != r.aircraft.end()) it->second.last_status = st;
      }
    } catch (const CdrError& e) {
      throw std::runtime_error(path + ": the " + topic + " message of sequence " + std::to_string(m.sequence) +
                               " does not decode: " + e.what());
    }
  };
  r.summary = reader.read(h);
  // Reception order, a plan before a sample taken in the same instant (the
  // recorder takes a batch of each topic at one reception time).
  std::stable_sort(r.events.begin(), r.events.end(), [](const PlayEvent& a, const PlayEvent& b) {
    if (a.log_time_ns != b.log_time_ns) return a.log_time_ns < b.log_time_ns;
    return a.is_plan() && !b.is_plan();
  });
  for (auto& [id, a] : r.aircraft)
    std::stable_sort(a.commands.begin(), a.commands.end(),
                     [](const als_wire_PitchCommand& x, const als_wire_PitchCommand& y) { return x.seq < y.seq; });
  return r;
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

nlohmann::json report(const Recording& r, const std::map<std::uint32_t, std::vector<als_wire_PitchCommand>>& got,
                      double dt_s, const char* got_name) {
  nlohmann::json j = {{"recording", r.path}, {"complete", r.summary.complete}, {"dt_s", dt_s},
                      {"aircraft", nlohmann::json::array()}};
  bool all = true;
  for (const auto& [id, a] : r.aircraft) {
    static const std::vector<als_wire_PitchCommand> none;
    const auto it = got.find(id);
    const auto mine = one_per_seq(it != got.end() ? it->second : none);
    const auto recorded = one_per_seq(a.commands);
    const Comparison c = compare(recorded, mine);
    all = all && c.identical();
    nlohmann::json x = {{"aircraft_id", id},
                        {"samples", a.samples},
                        {"plans", a.plans},
                        {"recorded", to_json(figures(recorded, dt_s))},
                        {got_name, to_json(figures(mine, dt_s))},
                        {"comparison", to_json(c)}};
    if (a.last_status) {
      nlohmann::json fates;
      for (std::size_t k = 0; k < kSampleFates; ++k)
        if (a.last_status->samples_by_fate[k] > 0)
          fates[std::string(to_string(static_cast<SampleFate>(k)))] = a.last_status->samples_by_fate[k];
      x["recorded_sample_fates"] = fates;
    }
    j["aircraft"].push_back(x);
  }
  j["identical"] = all;
  return j;
}

}  // namespace als::record

#pragma once
// als-record's work: records every als topic into MCAP, and reads recordings back.
//
//   als-record record --output approach.mcap            # until SIGINT/SIGTERM
//   als-record record --output day.mcap --max-size-mb 256 --max-duration-s 3600
//                                    # day-20261217T080000Z-000.mcap, ...-001.mcap, ...
//   als-record info approach.mcap                        # what a recording holds (JSON)
//   als-record export --csv out/ approach.mcap           # one CSV per topic
//   als-record recover cut.mcap fixed.mcap               # a killed recording made whole
//
// Each message keeps the payload as DDS serialized it (CDR, channel message
// encoding "cdr"), the writer's source timestamp as its publish time and
// the reception time as its log time (both CLOCK_REALTIME ns). The schema
// is als.idl (encoding "omgidl"). Chunks close every chunk_kb or second and
// reach the file whole: kill -9 loses at most the open chunk.


#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

#include "als/cli/security_options.hpp"

namespace als::recorder {

//! What `als-record record` is asked to do.
struct RecordOptions {
  std::string output;
  std::uint64_t domain{0};
  double max_size_mb{0.0};
  double max_duration_s{0.0};
  double duration_s{0.0};
  std::size_t chunk_kb{1024};
  int zstd_level{3};
  bool radar_best_effort{false};
  //! Before the radar reader exists, wait this long at most for a tracker's
  //! command writer [s] (0: no wait). A simulator that waits for the
  //! recorder's radar reader then starts with the recorder connected to the
  //! tracker: the first commands are recorded too.
  double wait_for_tracker_s{0.0};
  std::string stats_json;
  cli::SecurityOptions security;
};

//! Records until stop is set (or the duration passes); 1 after a write error.
int run_record(const RecordOptions& o, const std::atomic<bool>& stop);
//! What a recording holds, as JSON on standard output.
int run_info(const std::string& path);
//! One CSV per topic into dir.
int run_export(const std::string& path, const std::string& dir);
//! Every complete chunk of in into the new file out.
int run_recover(const std::string& in, const std::string& out);

}  // namespace als::recorder

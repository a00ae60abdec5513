// libFuzzer: the MCAP reader and the CDR decoder on arbitrary bytes. A
// malformed file must end in FormatError (or read as a truncated one), a
// malformed payload in CdrError: never a crash, a read out of bounds or an
// allocation beyond the reader's limits.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "als/record/mcap.hpp"
#include "als/record/wire_cdr.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace als::record;
  Reader reader(std::vector<std::uint8_t>(data, data + size));
  try {
    Reader::Handlers h;
    std::uint64_t messages = 0;
    h.message = [&](const MessageView& m) {
      ++messages;
      try {
        als_wire_RadarSample r;
        decode(m.data, r);
      } catch (const CdrError&) {
      }
      try {
        als_wire_PitchCommand c;
        decode(m.data, c);
      } catch (const CdrError&) {
      }
      try {
        DecodedStatus s;
        decode(m.data, s);
      } catch (const CdrError&) {
      }
    };
    const ReadSummary s = reader.read(h);
    if (s.messages != messages) __builtin_trap();  // every message counted is one handed out
    if (s.complete && s.truncated_at) __builtin_trap();
  } catch (const FormatError&) {
  }
  return 0;
}

// libFuzzer: any text as a TOML configuration of the loop (the table every
// program reads: tracker, sim, study). It must be applied and validated or
// refused with an exception; never crash, hang or leave a value unvalidated.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string_view>

#include "als/config/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  als::LoopConfig c;
  try {
    c.explicitly_set = als::loop_parameter_table().apply_toml(c, text, "fuzz.toml");
    c.finalize();
  } catch (const std::exception&) {
    return 0;  // refused, with a message: fine
  }
  // Accepted: every value the blocks will run with is finite.
  if (!std::isfinite(c.params.ground.dt_s) || !(c.params.ground.dt_s > 0.0)) std::abort();
  if (!std::isfinite(c.params.ground.controller.k0_rad_per_m)) std::abort();
  return 0;
}

// als-study reproduce: the paper reproduced. The driver
// (tools/reproduce/reproduce.py) calls this same binary for every number and
// gnuplot for every figure.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>

#include "study.hpp"

namespace als::study {

Subcommand add_reproduce(CLI::App& parent) {
  struct Options {
    std::string out{"out/reproduction"};
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand("reproduce", "the paper reproduced: DIR/reproduction.md and every figure");
  app->add_option("--out", o->out, "output folder (created)");
  return {app, [o] {

    // The driver (tools/reproduce/reproduce.py) calls this same binary for
    // every number and gnuplot for every figure.
    std::string script = ALS_REPRODUCE_SOURCE;
    if (access(script.c_str(), R_OK) != 0) script = ALS_REPRODUCE_INSTALLED;
    if (access(script.c_str(), R_OK) != 0)
      throw std::runtime_error("reproduction driver not found (" + std::string(ALS_REPRODUCE_SOURCE) + ", " +
                               ALS_REPRODUCE_INSTALLED + ")");
    char self[4096];
    const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) throw std::runtime_error("cannot find this program's own path (/proc/self/exe)");
    self[n] = '\0';
    const std::string cmd = "python3 '" + script + "' --study '" + std::string(self) + "' --out '" + o->out + "'";
    const int rc = std::system(cmd.c_str());
    if (rc != 0) throw std::runtime_error("reproduction failed (" + cmd + ")");
    std::printf("reproduction: %s/reproduction.md\n", o->out.c_str());
      return 0;
          }};
}

}  // namespace als::study

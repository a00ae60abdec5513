// als-study reproduce: the paper reproduced. The driver
// (tools/reproduce/reproduce.py) calls this same binary for every number and
// gnuplot for every figure.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "study.hpp"

namespace als::study {
namespace {

// The driver: beside the sources in a build tree, else under share/als of
// the prefix this binary is installed in (bin/../share/als).
std::string driver() {
  const std::string source = ALS_REPRODUCE_SOURCE;
  if (access(source.c_str(), R_OK) == 0) return source;
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    self[n] = '\0';
    const std::string installed = std::filesystem::path(self).parent_path().parent_path() / "share/als/reproduce.py";
    if (access(installed.c_str(), R_OK) == 0) return installed;
  }
  throw std::runtime_error("reproduction driver not found (" + source + ", nor share/als/reproduce.py beside bin/)");
}

}  // namespace

Subcommand add_reproduce(CLI::App& parent) {
  struct Options {
    std::string out{"out/reproduction"};
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand("reproduce", "the paper reproduced: DIR/reproduction.md and every figure");
  app->add_option("--out", o->out, "output folder (created)");
  return {app, [o] {
            const std::string script = driver();
            char self[4096];
            const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
            if (n <= 0) throw std::runtime_error("cannot find this program's own path (/proc/self/exe)");
            self[n] = '\0';
            const std::string cmd = "python3 '" + script + "' --study '" + std::string(self) + "' --out '" + o->out + "'";
            if (std::system(cmd.c_str()) != 0) throw std::runtime_error("reproduction failed (" + cmd + ")");
            std::printf("reproduction: %s/reproduction.md\n", o->out.c_str());
            return 0;
          }};
}

}  // namespace als::study

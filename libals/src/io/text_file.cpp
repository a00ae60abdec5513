#include "als/io/text_file.hpp"

#include <cstdio>
#include <stdexcept>

namespace als::io {

void write_text_file(const std::string& path, const std::string& text) {
  if (path == "-") {  // the convention of every --csv and --json: standard output
    if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0)
      throw std::runtime_error("error while writing to standard output");
    return;
  }
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot open '" + path + "' for writing");
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("error while writing '" + path + "'");
}

}  // namespace als::io

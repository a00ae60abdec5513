#pragma once
// The DDS Security options of a program without a config file, as its
// library keeps them (the command line that fills them: als/cli/cli.hpp).
// Apart from cli.hpp so that a library holding them does not compile CLI11.

#include <string>

namespace als::cli {

//! --pki-dir, --identity, --private-key, --open.
struct SecurityOptions {
  std::string pki_dir{"/etc/als/pki"};
  std::string identity;
  std::string private_key;  //!< empty: <pki_dir>/<identity>.key
  bool open{false};
};

}  // namespace als::cli

#pragma once
// What every als program's command line shares: the exit codes, --version,
// and parse errors reported as usage errors (exit 2) naming the option or
// subcommand, instead of CLI11's own codes.
//
//   0 ok   1 runtime failure   2 usage or configuration error   3 unstable loop (als-study)

#include <cstdio>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "als/cli/security_options.hpp"
#include "als/version.hpp"

namespace als::cli {

enum ExitCode : int { kOk = 0, kFailure = 1, kUsage = 2, kUnstable = 3 };

//! Adds --version ("NAME VERSION") to the program.
inline void add_version(CLI::App& app, const std::string& program) {
  app.set_version_flag("--version", program + " " + kVersion, "print the version and exit");
}

//! The DDS Security options of a program without a config file:
//! --pki-dir, --identity (default_identity), --private-key, --open.
inline void add_security_options(CLI::App& app, SecurityOptions& o, const std::string& default_identity) {
  o.identity = default_identity;
  app.add_option("--pki-dir", o.pki_dir, "the folder als-pki made (CAs, governance, identities)")
      ->capture_default_str();
  app.add_option("--identity", o.identity, "this program's identity in --pki-dir")->capture_default_str();
  app.add_option("--private-key", o.private_key,
                 "the identity's key, when not in --pki-dir (a systemd credential: ${CREDENTIALS_DIRECTORY}/...)");
  app.add_flag("--open", o.open, "run without DDS Security (unauthenticated, plaintext; warned)");
}

//! Parses; returns the exit code when the program should stop now (help,
//! version: 0; a parse error: 2 with the message and a pointer to --help).
inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: usage error: %s\nRun with --help for the options.\n", app.get_name().c_str(), e.what());
    return kUsage;
  }
  return std::nullopt;
}

}  // namespace als::cli

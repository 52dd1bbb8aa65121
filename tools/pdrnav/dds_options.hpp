#pragma once
// The options every DDS command shares (live, replay, console), and its stop signal.
#include <atomic>
#include <csignal>
#include <memory>
#include <string>

#include "commands.hpp"
#include "pdrnav/live/dds_participant.hpp"

namespace pdrnav::cli {

inline void add_dds_options(CLI::App* cmd, live::DdsOptions& o) {
  cmd->add_option("--domain", o.domain, "DDS domain id (0..232); every node, replay and console of a team uses the same")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--dds-profile", o.profile_file,
                  "Fast DDS XML QoS profiles (default: config/dds/pdrnav.xml, installed or in the source tree)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--loopback", o.loopback, "Talk on 127.0.0.1 only (one host: tests, demos); default: every interface");
  cmd->add_flag("--secure", o.secure,
                "DDS Security: authentication (PKI-DH), encryption (AES-GCM-GMAC) and access control; needs --pki");
  cmd->add_option("--pki", o.pki_dir,
                  "With --secure: folder of ca.pem, IDENTITY.pem, IDENTITY.key, governance.p7s, permissions-IDENTITY.p7s "
                  "(tools/make-test-pki.sh makes a test one)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--identity", o.identity, "With --secure: whose certificate (default: the command's role)");
}

// SIGINT / SIGTERM ask a long-running command to stop cleanly (tracks flushed, summary printed).
inline std::atomic<bool>& stop_requested() {
  static std::atomic<bool> flag{false};
  return flag;
}
inline void install_stop_handlers() {
  auto handler = [](int) { stop_requested().store(true); };
  std::signal(SIGINT, handler);
  std::signal(SIGTERM, handler);
}

}  // namespace pdrnav::cli

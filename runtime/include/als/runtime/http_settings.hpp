#pragma once
// The [http] section of a program that serves the operator's endpoints
// (http_server.hpp): where it listens and the limits that protect it.

#include <cstdint>
#include <functional>
#include <string>

#include "als/config/parameter_table.hpp"

namespace als::runtime {

struct HttpSettings {
  bool enabled{false};
  std::string address{"127.0.0.1"};  //!< loopback by default; beyond it, put TLS and a token in front (docs/operations.md)
  std::uint64_t port{0};             //!< 0: the kernel picks one (logged)
  std::uint64_t max_connections{64};    //!< at once; one more is closed at accept
  std::uint64_t max_header_bytes{8192}; //!< a request's header [B]
  std::uint64_t max_body_bytes{4096};   //!< a request's body [B]
  double request_timeout_s{5.0};        //!< a request must arrive, and its answer drain, within this [s]
  double idle_timeout_s{30.0};          //!< an idle keep-alive connection is closed after this [s]
  //! Throws ParameterError naming the field (validate_section adds the section).
  void validate() const;
};

template <class Root>
void add_http_entries(ParameterTable<Root>& t, const std::string& section, std::function<HttpSettings&(Root&)> http,
                      const std::string& what) {
  const char* s = section.c_str();
  t.add(s, "enabled", "-", "serve " + what + " over HTTP", [http](Root& r) { return &http(r).enabled; });
  t.add(s, "address", "-", "the address to listen on (127.0.0.1: this host only)",
        [http](Root& r) { return &http(r).address; });
  t.add(s, "port", "-", "the TCP port (0: any free one, logged)", [http](Root& r) { return &http(r).port; });
  t.add(s, "max_connections", "-", "connections at once; one more is closed at once",
        [http](Root& r) { return &http(r).max_connections; });
  t.add(s, "max_header_bytes", "B", "the largest request header (more: 431, closed)",
        [http](Root& r) { return &http(r).max_header_bytes; });
  t.add(s, "max_body_bytes", "B", "the largest request body (more: 413, closed)",
        [http](Root& r) { return &http(r).max_body_bytes; });
  t.add(s, "request_timeout_s", "s", "a request must arrive whole, and its answer drain, within this",
        [http](Root& r) { return &http(r).request_timeout_s; });
  t.add(s, "idle_timeout_s", "s", "an idle keep-alive connection is closed after this",
        [http](Root& r) { return &http(r).idle_timeout_s; });
}

}  // namespace als::runtime

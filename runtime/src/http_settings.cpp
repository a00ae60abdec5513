#include "als/runtime/http_settings.hpp"

#include <boost/asio/ip/address.hpp>

#include "als/blocks/parameter_error.hpp"

namespace als::runtime {

void HttpSettings::validate() const {
  require_closed("port", static_cast<double>(port), 0.0, 65535.0);
  require_closed("max_connections", static_cast<double>(max_connections), 1.0, 100000.0);
  require_closed("max_header_bytes", static_cast<double>(max_header_bytes), 512.0, 1048576.0);
  require_closed("max_body_bytes", static_cast<double>(max_body_bytes), 0.0, 1048576.0);
  require_closed("request_timeout_s", request_timeout_s, 0.01, 3600.0);
  require_closed("idle_timeout_s", idle_timeout_s, 0.01, 86400.0);
  boost::system::error_code ec;
  boost::asio::ip::make_address(address, ec);
  if (ec) throw ParameterError("address", 0.0, "an IPv4 or IPv6 address, not '" + address + "'");
}

}  // namespace als::runtime

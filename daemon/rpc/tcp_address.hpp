// tcp_address.hpp: the rule for api.tcp.address, one home for the config check and the listener.
#pragma once

#include <string>

#include <boost/asio/ip/address.hpp>

#include "model/result.hpp"

namespace spmscan::rpc {

/// The address the TCP listener binds: `text` must be an IPv4 or IPv6 address literal (a host
/// name such as "localhost" is refused; the daemon resolves nothing). The error names the field
/// /api/tcp/address, the value and the allowed form.
Result<boost::asio::ip::address> tcp_bind_address(const std::string& text);

}  // namespace spmscan::rpc

// tcp_address.cpp: the rule for api.tcp.address (an IP address literal), via Boost.Asio.
#include "rpc/tcp_address.hpp"

namespace spmscan::rpc {

Result<boost::asio::ip::address> tcp_bind_address(const std::string& text) {
  boost::system::error_code ec;
  const auto address = boost::asio::ip::make_address(text, ec);
  if (ec) {
    return ParamError{"/api/tcp/address", "\"" + text + "\"",
                      "an IPv4 or IPv6 address literal (loopback: 127.0.0.1 or ::1)", ec.message()};
  }
  return address;
}

}  // namespace spmscan::rpc

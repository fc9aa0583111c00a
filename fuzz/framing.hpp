// framing.hpp: a byte stream cut into request lines as rpc::Session cuts a client's stream.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace spmscan::fuzz {

/// The lines rpc::Session hands to the dispatcher for `stream` (session.cpp, on_read and
/// handle): split at '\n'; the last piece without a newline is handled too (the client
/// half-closed); trailing '\n' and '\r' are stripped; lines of only spaces and tabs are framing
/// and skipped; NUL and every other byte stay in the line. A line longer than max_line_bytes
/// ends the stream (the session answers a parse error and closes): `*too_long` is then true.
inline std::vector<std::string> session_lines(std::string_view stream, std::size_t max_line_bytes,
                                              bool* too_long) {
  std::vector<std::string> lines;
  *too_long = false;
  while (!stream.empty()) {
    const std::size_t eol = stream.find('\n');
    const std::size_t n = eol == std::string_view::npos ? stream.size() : eol + 1;
    // The session's buffer holds max_line_bytes + 1 bytes: the line and its newline.
    if ((eol == std::string_view::npos ? n : n - 1) > max_line_bytes) {
      *too_long = true;
      break;
    }
    std::string line(stream.substr(0, n));
    stream.remove_prefix(n);
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r'))
      line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace spmscan::fuzz

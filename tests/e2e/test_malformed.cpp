// test_malformed.cpp: the malformed-input table (tests/e2e/malformed_cases.json, rendered as
// docs/malformed-input.md) against a real spmscand on the sim driver: every bad request gets its
// JSON-RPC error (or, as a notification, no reply) and changes nothing; every bad config makes
// --check-config exit 2 naming the field, never crash.
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <optional>
#include <sstream>

#include "daemon_fixture.hpp"

#include <chrono>
#include <thread>

namespace spmscan::e2e {
namespace {

/// Failures (and successes) recorded so far in the running test: a case failed when it grew.
int parts() {
  return ::testing::UnitTest::GetInstance()->current_test_info()->result()->total_part_count();
}

const fs::path kSourceRoot = fs::path(SPMSCAND_CONFIG).parent_path().parent_path();
const fs::path kCasesPath = kSourceRoot / "tests/e2e/malformed_cases.json";
const fs::path kDocPath = kSourceRoot / "docs/malformed-input.md";

json load_cases() {
  std::ifstream in(kCasesPath);
  json cases = json::parse(in, nullptr, false);
  if (cases.is_discarded() || !cases.contains("requests") || !cases.contains("configs")) {
    ADD_FAILURE() << kCasesPath << " is missing or not JSON";
    return json{{"requests", json::array()}, {"configs", json::array()}};
  }
  return cases;
}

/// The bytes of a case's input: "\xHH" is the byte HH, "<<TEXT*N>>" is TEXT repeated N times.
std::string expand(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    if (s.compare(i, 2, "\\x") == 0 && i + 4 <= s.size() && std::isxdigit(s[i + 2]) &&
        std::isxdigit(s[i + 3])) {
      out += static_cast<char>(std::stoi(s.substr(i + 2, 2), nullptr, 16));
      i += 4;
    } else if (s.compare(i, 2, "<<") == 0 && s.find(">>", i + 2) != std::string::npos) {
      const std::size_t end = s.find(">>", i + 2);
      const std::string body = s.substr(i + 2, end - i - 2);
      const std::size_t star = body.rfind('*');
      const std::string text = expand(body.substr(0, star));
      const long n = std::stol(body.substr(star + 1));
      for (long k = 0; k < n; ++k)
        out += text;
      i = end + 2;
    } else {
      out += s[i++];
    }
  }
  return out;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// Each entry of `words` ("a|b" = either) occurs in `text`, case-insensitive; the missing ones.
std::string missing_words(const json& words, const std::string& text) {
  std::string missing;
  const std::string t = lower(text);
  for (const auto& w : words) {
    std::istringstream alts(w.get<std::string>());
    bool found = false;
    for (std::string alt; std::getline(alts, alt, '|');)
      found = found || t.find(lower(alt)) != std::string::npos;
    if (!found) missing += " '" + w.get<std::string>() + "'";
  }
  return missing;
}

/// A raw connection: sends bytes as given (no newline added), half-closes, reads lines.
class RawConnection {
 public:
  explicit RawConnection(const fs::path& socket) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, socket.c_str(), sizeof addr.sun_path - 1);
    if (fd_ >= 0 && ::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~RawConnection() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;
  bool ok() const { return fd_ >= 0; }

  /// Sends every byte; false when the daemon closed first (EPIPE: an oversized line may be cut).
  bool send(const std::string& bytes) {
    for (std::size_t done = 0; done < bytes.size();) {
      const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }
  void shutdown_write() { ::shutdown(fd_, SHUT_WR); }

  /// The next line; nullopt at end of stream (eof() then true) or after `timeout`.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (const std::size_t nl = buf_.find('\n'); nl != std::string::npos) {
        std::string line = buf_.substr(0, nl);
        buf_.erase(0, nl + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0 || eof_) return std::nullopt;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char chunk[65536];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        eof_ = true;
        continue;
      }
      buf_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  bool eof() const { return eof_; }

 private:
  int fd_ = -1;
  std::string buf_;
  bool eof_ = false;
};

/// Everything a rejected request must leave as it was.
struct Snapshot {
  json getters;      ///< scan.frame.get, scan.mode.get, model.get, limits.get, drift.get
  json status;       ///< status.get's state, fault and settings_version
  std::string file;  ///< tunables.json, byte for byte
};

class MalformedTest : public DaemonTest {
 protected:
  /// The tests' config on the sim driver, without the sample record.
  json quiet_config() const {
    json c = config();
    c["driver"]["options"] = json::object();
    return c;
  }

  /// A fresh daemon with a fresh state directory, one accepted change persisted (so that
  /// tunables.json exists and must stay byte-identical), and its snapshot.
  bool restart() {
    if (daemon_.running()) stop();
    client_.close();
    fs::remove_all(state_dir());
    fs::create_directory(state_dir());
    if (!start(quiet_config())) return false;
    const json set = ok("scan.frame.set", {{"lines", 100}});
    if (set.is_null()) return false;
    // The RT thread takes the new snapshot within a period or so: the baseline waits for it,
    // so that status.get's settings_version is the accepted change's.
    const json version = set.value("settings_version", json());
    for (int i = 0; i < 200 && ok("status.get").value("settings_version", json()) != version; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!fs::exists(state_dir() / "tunables.json")) {
      ADD_FAILURE() << "no tunables.json after an accepted change";
      return false;
    }
    baseline_ = snapshot();
    return true;
  }

  Snapshot snapshot() {
    Snapshot s;
    for (const char* m :
         {"scan.frame.get", "scan.mode.get", "model.get", "limits.get", "drift.get"})
      s.getters[m] = ok(m);
    const json st = ok("status.get");
    if (st.is_object()) {
      s.status = {{"state", st.value("state", "")},
                  {"fault", st.value("fault", json())},
                  {"settings_version", st.value("settings_version", json())}};
    }
    std::ifstream in(state_dir() / "tunables.json", std::ios::binary);
    s.file.assign(std::istreambuf_iterator<char>(in), {});
    return s;
  }

  /// Nothing changed since the baseline; else a failure and a fresh daemon for the next case.
  void expect_unchanged(const std::string& id) {
    if (!daemon_.running()) {
      ADD_FAILURE() << id << ": spmscand died, exit " << daemon_.exit_code().value_or(-1);
      restart();
      return;
    }
    if (!client_.connected()) connect();
    const Snapshot now = snapshot();
    bool same = true;
    for (const auto& [method, before] : baseline_.getters.items()) {
      if (now.getters[method] != before) {
        ADD_FAILURE() << id << " changed " << method << ": " << now.getters[method].dump();
        same = false;
      }
    }
    if (now.status != baseline_.status) {
      ADD_FAILURE() << id << " changed the status: " << now.status.dump() << " (was "
                    << baseline_.status.dump() << ")";
      same = false;
    }
    if (now.file != baseline_.file) {
      ADD_FAILURE() << id << " changed tunables.json";
      same = false;
    }
    if (!same) restart();
  }

  /// One error object against its expectation {code, words, kind, id, id_text}.
  static void check_error(const std::string& id, const json& reply, const std::string& raw,
                          const json& expect) {
    if (!reply.is_object() || !reply.contains("error")) {
      ADD_FAILURE() << id << ": expected error " << expect.dump() << ", got " << raw.substr(0, 300);
      return;
    }
    const json& e = reply["error"];
    EXPECT_EQ(reply.value("jsonrpc", ""), "2.0") << id;
    EXPECT_EQ(e.value("code", 0), expect["code"].get<int>()) << id << ": " << raw.substr(0, 300);
    const std::string message = e.value("message", "");
    if (expect.contains("words")) {
      const std::string missing = missing_words(expect["words"], message);
      EXPECT_TRUE(missing.empty()) << id << ":" << missing << " not in the message: " << message;
    }
    if (expect.value("kind", false)) {
      const bool kind = e.contains("data") && e["data"].is_object() && e["data"].contains("kind") &&
                        e["data"]["kind"].is_string() &&
                        !e["data"]["kind"].get<std::string>().empty();
      EXPECT_TRUE(kind) << id << ": no error.data.kind in " << raw.substr(0, 300);
    }
    if (expect.contains("id")) {
      EXPECT_EQ(reply.value("id", json("(none)")), expect["id"])
          << id << ": " << raw.substr(0, 300);
    } else if (expect["code"] == -32700) {
      EXPECT_TRUE(reply.contains("id") && reply["id"].is_null())
          << id << ": " << raw.substr(0, 300);
    }
    if (expect.contains("id_text")) {
      EXPECT_NE(raw.find(expect["id_text"].get<std::string>()), std::string::npos)
          << id << ": the id is not echoed exactly: " << raw.substr(0, 300);
    }
  }

  /// A batch reply: one element per expected entry, in order.
  static void check_batch(const std::string& id, const json& reply, const std::string& raw,
                          const json& expect) {
    if (!reply.is_array() || reply.size() != expect.size()) {
      ADD_FAILURE() << id << ": expected a batch of " << expect.size() << " replies, got "
                    << raw.substr(0, 300);
      return;
    }
    for (std::size_t k = 0; k < expect.size(); ++k) {
      const std::string tag = id + "[" + std::to_string(k) + "]";
      if (expect[k].contains("result")) {
        EXPECT_TRUE(reply[k].contains("result")) << tag << ": " << reply[k].dump().substr(0, 300);
        EXPECT_EQ(reply[k].value("id", json()), expect[k]["id"]) << tag;
      } else {
        check_error(tag, reply[k], reply[k].dump(), expect[k]);
      }
    }
  }

  /// Sends one case on a connection of its own and judges the reply, then that the connection
  /// lives on (or closed, when the case says so).
  void run_request(const json& c) {
    const std::string id = c["id"];
    const json& expect = c["expect"];
    RawConnection conn(socket_path());
    ASSERT_TRUE(conn.ok()) << id << ": cannot connect";
    const bool eof = c.value("send", "line") == "eof";
    conn.send(expand(c["line"]) + (eof ? "" : "\n"));
    if (eof) conn.shutdown_write();
    const std::string alive = R"({"jsonrpc":"2.0","id":"alive","method":"status.get"})";
    if (expect.value("none", false)) {
      // No reply at all: the next line must answer the status.get sent after it.
      conn.send(alive + "\n");
      const auto line = conn.read_line(10s);
      const json r = json::parse(line.value_or("null"), nullptr, false);
      EXPECT_TRUE(r.is_object() && r.value("id", json()) == "alive" && r.contains("result"))
          << id << ": expected no reply, got " << line.value_or("(nothing: connection lost)");
      return;
    }
    const auto line = conn.read_line(10s);
    if (!line) {
      ADD_FAILURE() << id << ": no reply (" << (conn.eof() ? "connection closed" : "timeout")
                    << ")";
      return;
    }
    const json reply = json::parse(*line, nullptr, false);
    EXPECT_FALSE(reply.is_discarded()) << id << ": the reply is not JSON: " << line->substr(0, 300);
    if (expect.contains("batch")) {
      check_batch(id, reply, *line, expect["batch"]);
    } else {
      check_error(id, reply, *line, expect);
    }
    if (c.value("closes", false) || eof) {
      const auto more = conn.read_line(10s);
      EXPECT_TRUE(!more && conn.eof()) << id << ": the connection stayed open";
      return;
    }
    conn.send(alive + "\n");
    const auto next = conn.read_line(10s);
    const json r = json::parse(next.value_or("null"), nullptr, false);
    EXPECT_TRUE(r.is_object() && r.value("id", json()) == "alive" && r.contains("result"))
        << id << ": the connection did not survive: " << next.value_or("(nothing)");
  }

  /// The text of a config case: the tests' config with `patch` merged, "@RAW@" replaced by
  /// `raw`; or `text` alone.
  std::string config_text(const json& c) const {
    if (c.contains("text")) return expand(c["text"]);
    json base = quiet_config();
    base.merge_patch(c["patch"]);
    std::string text = base.dump(2);
    if (c.contains("raw")) {
      const std::string marker = "\"@RAW@\"";
      const std::size_t at = text.find(marker);
      EXPECT_NE(at, std::string::npos) << c["id"];
      if (at != std::string::npos) text.replace(at, marker.size(), expand(c["raw"]));
    }
    return text;
  }

  Snapshot baseline_;
};

TEST_F(MalformedTest, EveryBadRequestIsRefusedAndChangesNothing) {
  ASSERT_TRUE(restart());
  const json cases = load_cases();
  std::string failing;
  for (const json& c : cases["requests"]) {
    SCOPED_TRACE(c["id"].get<std::string>());
    const int before = parts();
    run_request(c);
    expect_unchanged(c["id"]);
    if (parts() != before) failing += " " + c["id"].get<std::string>();
  }
  std::cout << "[ malformed ] " << cases["requests"].size()
            << " requests sent; failing:" << (failing.empty() ? " none" : failing) << "\n";
}

TEST_F(MalformedTest, EveryBadConfigExits2NamingTheField) {
  const json cases = load_cases();
  std::string failing;
  for (const json& c : cases["configs"]) {
    const std::string id = c["id"];
    const int before = parts();
    const fs::path dir = dir_ / id;
    fs::create_directories(dir / "state");
    const fs::path file = dir / "spmscand.json";
    std::ofstream(file, std::ios::binary) << config_text(c);
    DaemonProcess check;
    ASSERT_TRUE(check.spawn(SPMSCAND, {"--check-config", "--config", file.string()},
                            {"STATE_DIRECTORY=" + (dir / "state").string(),
                             "RUNTIME_DIRECTORY=" + runtime_dir().string()},
                            dir / "stdout.txt", dir / "stderr.txt"))
        << check.error();
    const auto code = check.wait(30s);
    if (!code) check.stop(SIGKILL, 5s);
    std::ifstream in(dir / "stderr.txt");
    const std::string err{std::istreambuf_iterator<char>(in), {}};
    EXPECT_TRUE(code.has_value()) << id << ": --check-config did not finish in 30 s";
    EXPECT_EQ(code.value_or(-1), 2)
        << id << ": exit " << code.value_or(-1) << " (134/139: a crash): " << err;
    const std::string missing = missing_words(c["words"], err);
    EXPECT_TRUE(missing.empty()) << id << ":" << missing << " not in stderr: " << err;
    EXPECT_TRUE(fs::is_empty(dir / "state")) << id << ": --check-config wrote the state dir";
    if (parts() != before) failing += " " + id;
  }
  std::cout << "[ malformed ] " << cases["configs"].size()
            << " configs checked; failing:" << (failing.empty() ? " none" : failing) << "\n";
}

// The doc is rendered from the same file (tests/e2e/malformed_table.py): it lists every case.
TEST(MalformedTable, TheDocListsEveryCase) {
  const json cases = load_cases();
  std::ifstream in(kDocPath);
  const std::string doc{std::istreambuf_iterator<char>(in), {}};
  ASSERT_FALSE(doc.empty()) << kDocPath;
  for (const char* part : {"requests", "configs"})
    for (const json& c : cases[part])
      EXPECT_NE(doc.find("`" + c["id"].get<std::string>() + "`"), std::string::npos)
          << c["id"] << " is not in " << kDocPath << ": run tests/e2e/malformed_table.py";
  const std::string count = std::to_string(cases["requests"].size()) + " requests and " +
                            std::to_string(cases["configs"].size()) + " configs";
  EXPECT_NE(doc.find(count), std::string::npos)
      << kDocPath << " does not say \"" << count << "\": run tests/e2e/malformed_table.py";
  EXPECT_GE(cases["requests"].size() + cases["configs"].size(), 60u);
  EXPECT_GE(cases["configs"].size(), 10u);
}

}  // namespace
}  // namespace spmscan::e2e

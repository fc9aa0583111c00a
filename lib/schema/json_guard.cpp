// json_guard.cpp: the safe JSON parse — byte checks, then nlohmann's iterative SAX parse into a
// DOM with the depth, number and duplicate-key rules applied as it is built.
#include "schema/json_guard.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <new>
#include <optional>
#include <vector>

namespace spmscan::schema {

using nlohmann::json;

namespace {

/// " (line L, column C)" for a text of several lines, else "": a config file is read by line.
std::string line_of(std::string_view text, std::size_t offset) {
  const std::string_view before = text.substr(0, std::min(offset, text.size()));
  const std::size_t lines =
      static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
  if (lines == 0 && text.find('\n') == std::string_view::npos) return "";
  const std::size_t start = before.rfind('\n');
  const std::size_t column = start == std::string_view::npos ? offset + 1 : offset - start;
  return " (line " + std::to_string(lines + 1) + ", column " + std::to_string(column) + ")";
}

JsonError make_error(std::string_view text, JsonErrorKind kind, std::size_t offset,
                     const std::string& what, const std::string& detail = "") {
  return JsonError{kind, offset,
                   what + " at byte " + std::to_string(offset) + line_of(text, offset) +
                       (detail.empty() ? "" : ": " + detail)};
}

/// The length of the UTF-8 sequence at text[i] (Unicode 15, table 3-7), or 0 when ill-formed.
std::size_t utf8_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) {
    return i + k < text.size() ? static_cast<unsigned char>(text[i + k]) : 0u;
  };
  const auto cont = [&](std::size_t k, unsigned lo = 0x80, unsigned hi = 0xBF) {
    return byte(k) >= lo && byte(k) <= hi;
  };
  const unsigned b = byte(0);
  if (b < 0x80) return 1;
  if (b >= 0xC2 && b <= 0xDF) return cont(1) ? 2 : 0;
  if (b >= 0xE0 && b <= 0xEF) {
    const bool second = b == 0xE0 ? cont(1, 0xA0) : b == 0xED ? cont(1, 0x80, 0x9F) : cont(1);
    return second && cont(2) ? 3 : 0;
  }
  if (b >= 0xF0 && b <= 0xF4) {
    const bool second = b == 0xF0 ? cont(1, 0x90) : b == 0xF4 ? cont(1, 0x80, 0x8F) : cont(1);
    return second && cont(2) && cont(3) ? 4 : 0;
  }
  return 0;
}

/// The checks on bytes that need no parse: size, NUL bytes, UTF-8.
std::optional<JsonError> check_bytes(std::string_view text, const JsonLimits& limits) {
  if (text.size() > limits.max_bytes) {
    return make_error(text, JsonErrorKind::kTooLarge, limits.max_bytes, "text too large",
                      std::to_string(text.size()) + " bytes, allowed at most " +
                          std::to_string(limits.max_bytes));
  }
  if (const void* nul = std::memchr(text.data(), '\0', text.size())) {
    const auto at = static_cast<std::size_t>(static_cast<const char*>(nul) - text.data());
    return make_error(text, JsonErrorKind::kNulByte, at, "NUL byte");
  }
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_length(text, i);
    if (n == 0) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[i]));
      return make_error(text, JsonErrorKind::kInvalidUtf8, i, "invalid UTF-8",
                        std::string("byte ") + hex + " does not begin a well-formed sequence");
    }
    i += n;
  }
  return std::nullopt;
}

/// An input iterator over the text that records how many bytes the lexer has taken, so that
/// the SAX events can name their byte offset.
struct CountingIterator {
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  const char* p = nullptr;
  const char* base = nullptr;
  std::size_t* taken = nullptr;

  reference operator*() const { return *p; }
  CountingIterator& operator++() {
    ++p;
    *taken = static_cast<std::size_t>(p - base);
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator before = *this;
    ++*this;
    return before;
  }
  bool operator==(const CountingIterator& o) const { return p == o.p; }
  bool operator!=(const CountingIterator& o) const { return p != o.p; }
};

/// A token for a message: short ones whole, long ones cut ("1234567890… (309 characters)").
std::string short_token(const std::string& token) {
  constexpr std::size_t kShown = 24;
  if (token.size() <= kShown) return token;
  return token.substr(0, kShown) + "… (" + std::to_string(token.size()) + " characters)";
}

/// nlohmann's message without its "[json.exception…] parse error at line L, column C: " prefix.
std::string parse_detail(const std::string& what) {
  const std::size_t column = what.find("column ");
  const std::size_t colon = column == std::string::npos ? what.find("] ") : what.find(": ", column);
  if (colon == std::string::npos) return what;
  return what.substr(colon + 2);
}

/// Builds the DOM from SAX events (like nlohmann's own DOM parser, iteratively), refusing a
/// nesting deeper than the limit before it is built, and duplicate keys.
class GuardedDom {
 public:
  GuardedDom(std::string_view text, const std::size_t& taken, const JsonLimits& limits)
      : text_(text), taken_(taken), limits_(limits) {}

  bool null() { return place(nullptr) != nullptr; }
  bool boolean(bool v) { return place(v) != nullptr; }
  bool number_integer(json::number_integer_t v) { return place(v) != nullptr; }
  bool number_unsigned(json::number_unsigned_t v) { return place(v) != nullptr; }
  bool number_float(json::number_float_t v, const json::string_t& /*text*/) {
    return place(v) != nullptr;
  }
  bool string(json::string_t& v) { return place(std::move(v)) != nullptr; }
  bool binary(json::binary_t& v) { return place(json::binary(std::move(v))) != nullptr; }
  bool start_object(std::size_t /*size*/) { return open(json::object()); }
  bool start_array(std::size_t /*size*/) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& k) {
    json& object = *stack_.back();
    if (limits_.reject_duplicate_keys && object.contains(k)) {
      error_ = make_error(text_, JsonErrorKind::kDuplicateKey, key_start(), "duplicate key",
                          short_token(json(k).dump()) + " appears twice in one object");
      return false;
    }
    slot_ = &object[k];
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& e) {
    position = std::min(position, text_.size());
    if (dynamic_cast<const json::out_of_range*>(&e) != nullptr && e.id == 406) {
      // The lexer stopped at the end of the number: it starts a token's length before.
      const std::size_t start = position - std::min(position, last_token.size());
      error_ = make_error(text_, JsonErrorKind::kNumberOverflow, start, "number overflow",
                          short_token(last_token) + " is beyond ±1.8e308");
    } else {
      error_ = make_error(text_, JsonErrorKind::kSyntax, position > 0 ? position - 1 : 0,
                          "syntax error", parse_detail(e.what()));
    }
    return false;
  }

  json& root() { return root_; }
  const std::optional<JsonError>& error() const { return error_; }

 private:
  /// Stores a finished value where it belongs; the stored value.
  json* place(json v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    json& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(std::move(v));
      return &top.back();
    }
    *slot_ = std::move(v);
    return slot_;
  }

  bool open(json container) {
    if (stack_.size() >= limits_.max_depth) {
      error_ = make_error(text_, JsonErrorKind::kTooDeep, taken_ - 1,
                          "nesting deeper than " + std::to_string(limits_.max_depth) + " levels");
      return false;
    }
    stack_.push_back(place(std::move(container)));
    return true;
  }

  bool close() {
    stack_.pop_back();
    return true;
  }

  /// Where the key just read begins: its opening quote, found back from the closing one.
  std::size_t key_start() const {
    std::size_t i = taken_ >= 2 ? taken_ - 2 : 0;  // the last byte of the key's content
    while (i > 0) {
      if (text_[i] == '"') {
        std::size_t backslashes = 0;
        while (backslashes < i && text_[i - 1 - backslashes] == '\\')
          ++backslashes;
        if (backslashes % 2 == 0) return i;
      }
      --i;
    }
    return 0;
  }

  std::string_view text_;
  const std::size_t& taken_;
  const JsonLimits& limits_;
  json root_;
  std::vector<json*> stack_;
  json* slot_ = nullptr;
  std::optional<JsonError> error_;
};

}  // namespace

const char* json_error_kind_name(JsonErrorKind kind) {
  switch (kind) {
    case JsonErrorKind::kSyntax:
      return "syntax";
    case JsonErrorKind::kTooDeep:
      return "too_deep";
    case JsonErrorKind::kNumberOverflow:
      return "number_overflow";
    case JsonErrorKind::kNulByte:
      return "nul_byte";
    case JsonErrorKind::kInvalidUtf8:
      return "invalid_utf8";
    case JsonErrorKind::kDuplicateKey:
      return "duplicate_key";
    case JsonErrorKind::kTooLarge:
      return "too_large";
  }
  return "syntax";
}

JsonResult parse_json(std::string_view text, const JsonLimits& limits) {
  if (auto e = check_bytes(text, limits)) return *e;
  std::size_t taken = 0;
  GuardedDom dom(text, taken, limits);
  try {
    const CountingIterator first{text.data(), text.data(), &taken};
    const CountingIterator last{text.data() + text.size(), text.data(), &taken};
    if (json::sax_parse(first, last, &dom)) return std::move(dom.root());
  } catch (const std::bad_alloc&) {
    return make_error(text, JsonErrorKind::kTooLarge, taken, "out of memory");
  } catch (const json::exception& e) {
    return make_error(text, JsonErrorKind::kSyntax, taken, "syntax error", parse_detail(e.what()));
  }
  if (dom.error()) return *dom.error();
  return make_error(text, JsonErrorKind::kSyntax, taken, "syntax error");
}

}  // namespace spmscan::schema

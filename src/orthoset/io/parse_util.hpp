// Internal to the io module: bounds-checked scanning of text and binary buffers for the readers.
#pragma once

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

namespace orthoset::io_detail {

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}
inline bool is_blank(char c) {
  return is_space(c) || c == '\n';
}

/// A forward cursor over text that counts lines (1-based) for error messages. Never reads past end.
struct TextCursor {
  const char* p = nullptr;
  const char* end = nullptr;
  std::size_t line = 1;

  explicit TextCursor(std::string_view s) : p(s.data()), end(s.data() + s.size()) {}
  bool at_end() const { return p >= end; }
  /// Skips spaces and tabs, not newlines.
  void skip_spaces() {
    while (p < end && is_space(*p)) ++p;
  }
  /// Skips all whitespace including newlines (counting them).
  void skip_blanks() {
    while (p < end && is_blank(*p)) {
      if (*p == '\n') ++line;
      ++p;
    }
  }
  /// Moves to the start of the next line.
  void next_line() {
    while (p < end && *p != '\n') ++p;
    if (p < end) {
      ++p;
      ++line;
    }
  }
  bool at_line_end() {
    skip_spaces();
    return p >= end || *p == '\n';
  }
  /// The next whitespace-separated token on this line (empty at the end of the line).
  std::string_view token() {
    skip_spaces();
    const char* b = p;
    while (p < end && !is_blank(*p)) ++p;
    return {b, static_cast<std::size_t>(p - b)};
  }
  /// The next token across lines (empty at the end of the buffer).
  std::string_view token_any_line() {
    skip_blanks();
    return token();
  }
};

/// Parses a whole token as a number; false when it is not one (also for trailing junk).
template <class T>
bool parse_number(std::string_view tok, T& out) {
  if (tok.empty()) return false;
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (*b == '+') ++b;  // from_chars rejects a leading '+', which files do contain
  if constexpr (std::is_floating_point_v<T>) {
    auto r = std::from_chars(b, e, out);
    return r.ec == std::errc() && r.ptr == e;
  } else {
    auto r = std::from_chars(b, e, out);
    return r.ec == std::errc() && r.ptr == e;
  }
}

inline std::uint16_t byteswap(std::uint16_t v) {
  return __builtin_bswap16(v);
}
inline std::uint32_t byteswap(std::uint32_t v) {
  return __builtin_bswap32(v);
}
inline std::uint64_t byteswap(std::uint64_t v) {
  return __builtin_bswap64(v);
}

/// Loads a T stored at p in little- or big-endian byte order (p need not be aligned).
template <class T>
T load(const char* p, bool big_endian) {
  static_assert(std::is_trivially_copyable_v<T>);
  if constexpr (sizeof(T) == 1) {
    T v;
    std::memcpy(&v, p, 1);
    return v;
  } else {
    using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    U u;
    std::memcpy(&u, p, sizeof(U));
    if (big_endian != (std::endian::native == std::endian::big)) u = byteswap(u);
    return std::bit_cast<T>(u);
  }
}

/// Appends the bytes of v to out in little-endian order.
template <class T>
void store_le(std::string& out, T v) {
  static_assert(std::is_trivially_copyable_v<T>);
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  out.append(b, sizeof(T));
}

/// A short, printable excerpt of a token for error messages.
inline std::string excerpt(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 32)) out += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > 32) out += "...";
  return out;
}

}  // namespace orthoset::io_detail

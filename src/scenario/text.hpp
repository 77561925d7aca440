// Message helpers shared by the scenario reader and validate(): numbers and echoed values are
// printed so a message is always one short line that shows why a value fails.
#pragma once

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <string>

#include "bfsim/scenario/limits.hpp"

namespace bfsim::spec_text {

// 10 significant digits: enough for every value a person writes.
inline std::string fmt_num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// v for a message comparing it with `limit`: when the 10-digit form of v reads like the limit's
// (1000000.0000000005 against 1e6), as many digits as it takes to tell them apart (up to 17).
inline std::string fmt_near(double v, double limit) {
  std::string s = fmt_num(v);
  if (v == limit || s != fmt_num(limit)) return s;
  char mine[32], theirs[32];
  for (int p = 11; p <= 17; ++p) {
    std::snprintf(mine, sizeof mine, "%.*g", p, v);
    std::snprintf(theirs, sizeof theirs, "%.*g", p, limit);
    if (std::string(mine) != theirs) break;
  }
  return mine;
}

// Length of the valid UTF-8 sequence starting at s[i], or 0 if it is not one.
inline std::size_t utf8_length(const std::string& s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    const auto b = static_cast<unsigned char>(s[i + k]);
    if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return 0;
  }
  return n;
}

// `s` made safe for a one-line, valid-UTF-8 message: control characters and bytes that are not
// UTF-8 are written as \n, \t, \r or \xNN, and the result is cut after about `max_bytes`.
// Returns true when it was cut.
inline bool escape_into(const std::string& s, std::size_t max_bytes, std::string& out) {
  std::size_t i = 0;
  while (i < s.size()) {
    if (out.size() >= max_bytes) return true;
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = utf8_length(s, i);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (n == 0 || c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    } else {
      out.append(s, i, n);
      i += n;
      continue;
    }
    ++i;
  }
  return false;
}

// `s` printable (see escape_into); when cut, "…" and the original length follow.
inline std::string printable(const std::string& s, std::size_t max_bytes = limits::kEchoChars) {
  std::string out;
  if (escape_into(s, max_bytes, out)) out += "… (" + std::to_string(s.size()) + " bytes)";
  return out;
}

// A value echoed in a message: 'text', printable and cut after about 60 bytes:
// 'aaaa…' (100000000 bytes).
inline std::string quoted(const std::string& s) {
  std::string out = "'";
  if (escape_into(s, limits::kEchoChars, out)) {
    return out + "…' (" + std::to_string(s.size()) + " bytes)";
  }
  return out + "'";
}

// Scenario and robot names end up in folder names and CSV headers.
inline bool valid_identifier(const std::string& s) {
  if (s.empty() || s.size() > limits::kMaxNameChars) return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) {
           return std::isalnum(c) || c == '_' || c == '-' || c == '.';
         }) &&
         s != "." && s != "..";
}

}  // namespace bfsim::spec_text

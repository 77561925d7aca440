#include "bfsim/scenario/bound.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace bfsim {

namespace {

struct Parser {
  explicit Parser(const std::string& text) : s(text) {}
  const std::string& s;
  std::size_t at = 0;
  std::string problem;

  void skip() {
    while (at < s.size() && std::isspace(static_cast<unsigned char>(s[at]))) ++at;
  }
  bool eat(char c) {
    skip();
    if (at < s.size() && s[at] == c) {
      ++at;
      return true;
    }
    return false;
  }
  bool fail(const std::string& what) {
    if (problem.empty()) {
      problem = "at character " + std::to_string(at + 1) + ": expected " + what + " (a bound is a number, T, " +
                "number*T or T*number, joined by + or -, e.g. 1.02*T or T + 0.5)";
    }
    return false;
  }
  // A plain decimal number: digits, one '.', an optional exponent. No sign, inf, nan or hex.
  bool number(double& v) {
    skip();
    const std::size_t start = at;
    bool digits = false;
    while (at < s.size() && std::isdigit(static_cast<unsigned char>(s[at]))) ++at, digits = true;
    if (at < s.size() && s[at] == '.') {
      ++at;
      while (at < s.size() && std::isdigit(static_cast<unsigned char>(s[at]))) ++at, digits = true;
    }
    if (!digits) {
      at = start;
      return false;
    }
    if (at < s.size() && (s[at] == 'e' || s[at] == 'E')) {
      std::size_t e = at + 1;
      if (e < s.size() && (s[e] == '+' || s[e] == '-')) ++e;
      if (e < s.size() && std::isdigit(static_cast<unsigned char>(s[e]))) {
        while (e < s.size() && std::isdigit(static_cast<unsigned char>(s[e]))) ++e;
        at = e;
      }
    }
    v = std::strtod(s.substr(start, at - start).c_str(), nullptr);
    if (!std::isfinite(v)) {
      at = start;
      return fail("a finite number");
    }
    return true;
  }
  bool is_T() {
    skip();
    if (at < s.size() && s[at] == 'T') {
      ++at;
      return true;
    }
    return false;
  }
  // term: adds sign * term to (c, k).
  bool term(double sign, double& c, double& k) {
    double v = 0;
    if (number(v)) {
      if (eat('*')) {
        if (!is_T()) return fail("T after '*'");
        k += sign * v;
      } else {
        c += sign * v;
      }
      return true;
    }
    if (!problem.empty()) return false;
    if (is_T()) {
      if (eat('*')) {
        if (!number(v)) return fail("a number after 'T*'");
        k += sign * v;
      } else {
        k += sign;
      }
      return true;
    }
    return fail("a number or T");
  }
};

}  // namespace

std::optional<RelativeBound> parse_relative_bound(const std::string& text, std::string& problem) {
  Parser p(text);
  RelativeBound b;
  b.text = text;
  double sign = p.eat('-') ? -1.0 : 1.0;
  if (!p.term(sign, b.constant, b.per_T)) {
    problem = p.problem;
    return std::nullopt;
  }
  for (;;) {
    p.skip();
    if (p.at == text.size()) break;
    if (p.eat('+')) {
      sign = 1.0;
    } else if (p.eat('-')) {
      sign = -1.0;
    } else {
      p.fail("'+', '-' or the end");
      problem = p.problem;
      return std::nullopt;
    }
    if (!p.term(sign, b.constant, b.per_T)) {
      problem = p.problem;
      return std::nullopt;
    }
  }
  if (!std::isfinite(b.constant) || !std::isfinite(b.per_T)) {
    problem = "the bound is not finite";
    return std::nullopt;
  }
  return b;
}

}  // namespace bfsim

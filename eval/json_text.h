// The few pieces of JSON text the eval writers need (ape.json, map_eval.json): numbers with
// no NaN or infinity (JSON has neither: they become null), fixed-point stamps, quoted strings.
#pragma once

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <string>

namespace ealio::eval {

inline std::string JsonNumber(double v, int precision) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

// A stamp in fixed point with `decimals` digits after the point.
inline std::string JsonStamp(double t, int decimals) {
  if (!std::isfinite(t)) return "null";
  std::ostringstream os;
  os << std::fixed << std::setprecision(decimals) << t;
  return os.str();
}

inline std::string JsonQuote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace ealio::eval

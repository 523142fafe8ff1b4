#include "common/numfmt.h"

#include <charconv>
#include <cmath>

namespace phrisim {

void append_double(std::string& out, double x) {
  if (std::isnan(x)) {
    out += "nan";
    return;
  }
  if (std::isinf(x)) {
    out += x > 0 ? "inf" : "-inf";
    return;
  }
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, res.ptr);
}

std::string fmt_double(double x) {
  std::string s;
  append_double(s, x);
  return s;
}

}  // namespace phrisim

// CSV reader for planning references (t, zmp_x, zmp_y, zmp_z, cog_z).
#include "walk/lqsi/reference_csv.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace walk::lqsi {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

ReferenceSamples parseReferenceCsv(const std::string& text, const std::string& name,
                                   double dt_s) {
  auto fail = [&](const std::string& msg) { throw ReferenceCsvError(name + ": " + msg); };
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) fail("dt must be positive, got " + fmt(dt_s));
  int bin_line = 1, bin_col = 0;
  for (unsigned char ch : text) {
    ++bin_col;
    if (ch == '\n') {
      ++bin_line;
      bin_col = 0;
    } else if (ch == 0 || (ch < 0x20 && ch != '\r' && ch != '\t') || ch == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned>(ch));
      fail("not a CSV text file: binary byte " + std::string(hex) + " at line " +
           std::to_string(bin_line) + ", character " + std::to_string(bin_col));
    }
  }
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  // header
  while (std::getline(in, line)) {
    ++line_no;
    if (!trim(line).empty()) break;
  }
  if (trim(line).empty()) fail("empty file (expected a header t,zmp_x,zmp_y,zmp_z,cog_z)");
  const std::vector<std::string> header = splitFields(line);
  constexpr std::array<const char*, 5> kColumns = {"t", "zmp_x", "zmp_y", "zmp_z", "cog_z"};
  std::array<int, 5> col{-1, -1, -1, -1, -1};
  for (std::size_t i = 0; i < header.size(); ++i) {
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      if (header[i] == kColumns[c]) {
        if (col[c] >= 0) {
          fail("line " + std::to_string(line_no) + " (header): column '" + kColumns[c] +
               "' appears twice");
        }
        col[c] = static_cast<int>(i);
      }
    }
  }
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    if (col[c] < 0) {
      fail("line " + std::to_string(line_no) + " (header): missing column '" + kColumns[c] +
           "' (header is '" + trim(line) + "'; expected t,zmp_x,zmp_y,zmp_z,cog_z in any order)");
    }
  }
  ReferenceSamples r;
  r.dt_s = dt_s;
  std::array<std::vector<double>*, 5> dest = {&r.t_s, &r.zmp_x_m, &r.zmp_y_m, &r.zmp_z_m,
                                              &r.cog_z_m};
  int row = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    ++row;
    const std::string where = "row " + std::to_string(row) + " (line " + std::to_string(line_no) + ")";
    const std::vector<std::string> f = splitFields(line);
    if (f.size() != header.size()) {
      fail(where + ": " + std::to_string(f.size()) + " fields, the header has " +
           std::to_string(header.size()));
    }
    std::array<double, 5> v{};
    for (std::size_t c = 0; c < kColumns.size(); ++c) {
      const std::string& s = f[static_cast<std::size_t>(col[c])];
      const std::string at = where + ", column '" + kColumns[c] + "'";
      if (s.empty()) fail(at + ": empty field");
      char* end = nullptr;
      const double x = std::strtod(s.c_str(), &end);
      if (end != s.c_str() + s.size()) fail(at + ": '" + s + "' is not a number");
      if (!std::isfinite(x)) fail(at + ": value '" + s + "' is not finite");
      v[c] = x;
    }
    const double expected_t = static_cast<double>(row - 1) * dt_s;
    if (std::abs(v[0] - expected_t) > 1e-3 * dt_s) {
      fail(where + ", column 't': t = " + fmt(v[0]) + " s but expected " + fmt(expected_t) +
           " s (t must start at 0 and be evenly spaced by dt = " + fmt(dt_s) + " s)");
    }
    if (!(v[4] > v[3])) {
      fail(where + ", column 'cog_z': c_z = " + fmt(v[4]) + " m is not above zmp_z = " +
           fmt(v[3]) + " m");
    }
    for (std::size_t c = 0; c < kColumns.size(); ++c) dest[c]->push_back(v[c]);
  }
  if (row < 3) fail("only " + std::to_string(row) + " data rows; at least 3 are needed");
  return r;
}

ReferenceSamples readReferenceCsv(const std::string& path, double dt_s) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ReferenceCsvError(path + ": cannot open for reading");
  std::ostringstream s;
  s << f.rdbuf();
  return parseReferenceCsv(s.str(), path, dt_s);
}

}  // namespace walk::lqsi

// Reading a planning reference from CSV (the input of `walk-plan lqsi`):
// a header line naming the columns t, zmp_x, zmp_y, zmp_z, cog_z (any order, extra columns
// ignored), then one row per sample in SI units, t = 0, dt, 2 dt, ... Every problem is reported
// as ReferenceCsvError naming the file, the data row and line, and the column.
#pragma once

#include <stdexcept>
#include <string>

#include "walk/lqsi/offline_planner.hpp"

namespace walk::lqsi {

class ReferenceCsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Checks: every required column present once; each row has the header's field count; every
// field a finite number; t_k = k dt within 1e-3 dt; c_z > zmp_z; at least 3 rows.
ReferenceSamples readReferenceCsv(const std::string& path, double dt_s);

// The same on text already in memory; `name` is used in messages.
ReferenceSamples parseReferenceCsv(const std::string& text, const std::string& name, double dt_s);

}  // namespace walk::lqsi

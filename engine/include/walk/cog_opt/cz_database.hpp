#pragma once
// A database of optimised COG-height profiles (the future work of section 5.5 / chapter 8): for
// each robot, a grid over step length x step height (swing) x step time, one optimised profile
// per grid point, and a real-time lookup that interpolates a profile for parameters between
// the grid points (multilinear over the three axes).
//
// A profile is stored in normalised time: the knots of profileKnotTimes() of the canonical walk
// (cz_database_build.hpp: standing, two steps, settling) as (interval, fraction of the interval)
// with c_z above the initial ground. Interval 0 is the initial DSP, 1..4 SSP/DSP of the two
// steps, 5 the final DSP; knot 0 is t = 0. Knot c_z values are interpolated, the knot layout is
// the same at every grid point.
//
// File: JSON (docs/COG_HEIGHT_OPT.md), written by `walk-plan cz-database`.
#include <array>
#include <span>
#include <string>
#include <vector>

namespace walk::cog_opt {

// The three grid axes, in this order in CzDatabase::Robot::axes and CzQuery.
enum class CzAxis : int { StepLength = 0, StepHeight = 1, StepTime = 2 };
inline constexpr int kCzAxes = 3;
const char* czAxisName(CzAxis a);  // "step_length_m", "step_height_m", "step_time_s"

struct CzKnot {
  int interval = 0;       // index into the canonical walk's support intervals (0 = initial DSP)
  double fraction = 0.0;  // (t - t0) / duration within it, in (0, 1] (knot 0: interval 0, 0)
};

// One grid point's result, as built.
struct CzDatabaseEntry {
  std::vector<double> cz_m;           // knot c_z above the initial ground, one per knot
  double best_constant_cz_m = 0.0;    // from the constant scan (Fig. 5-4)
  double best_constant_cost = 0.0;
  double optimised_cost = 0.0;
  int iterations = 0;
};

struct CzDatabase {
  struct Robot {
    std::string name;                                // "small", "adult"
    double dsp_fraction = 0.2;                       // DSP time / step time of the canonical walk
    std::array<std::vector<double>, kCzAxes> axes;   // strictly increasing, >= 1 value each
    std::vector<CzKnot> knots;
    // Row-major over (step length, step height, step time): index (i * n1 + j) * n2 + k.
    std::vector<CzDatabaseEntry> entries;
    std::size_t entryIndex(int i, int j, int k) const {
      return (static_cast<std::size_t>(i) * axes[1].size() + static_cast<std::size_t>(j)) * axes[2].size() +
             static_cast<std::size_t>(k);
    }
  };
  std::vector<Robot> robots;

  // The robot by name; throws std::invalid_argument listing the robots in the database.
  const Robot& robot(const std::string& name) const;
};

// JSON text <-> database. parse throws std::invalid_argument naming the field (and the robot /
// entry) that is missing or inconsistent.
std::string toJson(const CzDatabase& db);
CzDatabase parseCzDatabase(const std::string& json_text);
CzDatabase loadCzDatabase(const std::string& path);  // errors prefixed with the path
void saveCzDatabase(const CzDatabase& db, const std::string& path);

// Parameters of one walk to look up.
struct CzQuery {
  double step_length_m = 0.0;
  double step_height_m = 0.0;
  double step_time_s = 0.0;
};

// The real-time lookup: multilinear interpolation over the grid (an axis with one value takes
// it as is, but the query must equal it). Construct once per robot; lookup() does not allocate
// on success. Out-of-grid queries throw std::out_of_range naming the parameter, its value and
// the grid's range, e.g. "cz database 'adult': step_length_m = 0.300 is outside the grid
// [0.050, 0.150]".
class CzLookup {
 public:
  explicit CzLookup(const CzDatabase::Robot& robot);

  int knots() const { return static_cast<int>(robot_->knots.size()); }
  const CzDatabase::Robot& robot() const { return *robot_; }
  // Knot c_z (knots() entries) for the query.
  void lookup(const CzQuery& query, std::span<double> cz_m) const;

 private:
  const CzDatabase::Robot* robot_;
};

}  // namespace walk::cog_opt

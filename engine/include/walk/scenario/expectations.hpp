// What a scenario run measured (RunOutcome) and the check of a scenario's expectations against
// it: goal reached within a distance, no fall, the gait completed, mean / max measured-ZMP error.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "walk/scenario/scenario.hpp"

namespace walk::scenario {

// Running statistics of |measured ZMP - reference ZMP| in the horizontal plane. No allocation.
class ZmpErrorStats {
 public:
  void add(const Eigen::Vector3d& p_WZmpRef, const Eigen::Vector3d& p_WZmpMeasured) {
    const double e = (p_WZmpMeasured.head<2>() - p_WZmpRef.head<2>()).norm();
    sum_ += e;
    max_ = e > max_ ? e : max_;
    ++count_;
  }
  int count() const { return count_; }
  double mean_m() const { return count_ > 0 ? sum_ / count_ : 0.0; }
  double max_m() const { return max_; }

 private:
  double sum_ = 0.0, max_ = 0.0;
  int count_ = 0;
};

struct RunOutcome {
  bool fell = false;
  std::string fall_description;     // "t = 3.215 s: link 'l_knee' touched 'ground'"
  bool completed = false;           // the controller executed the gait's last sample
  bool controller_failed = false;
  std::string controller_error;
  bool timed_out = false;
  Waypoint goal;                    // the goal the run was checked against
  Eigen::Vector2d final_feet_middle = Eigen::Vector2d::Zero();  // measured in Bullet at the end
  double final_heading_rad = 0.0;
  ZmpErrorStats zmp_error;
  double sim_time_s = 0.0;
};

struct ExpectationResult {
  std::string name;      // "goal", "no_fall", "complete", "mean_zmp_error", "max_zmp_error"
  bool passed = false;
  double measured = 0.0;
  double bound = 0.0;
  std::string detail;    // human-readable: "0.012 m from the goal (tolerance 0.050 m)"
};

struct Verdict {
  bool passed = true;
  std::vector<ExpectationResult> results;
  std::string summary() const;  // failed checks' details joined by "; " ("all expectations met")
};

// Every expectation that applies: goal (always), no_fall and complete when set, the ZMP bounds
// when given (a run without a valid measured-ZMP sample fails a ZMP bound).
Verdict checkExpectations(const Expectations& expect, const RunOutcome& outcome);

}  // namespace walk::scenario

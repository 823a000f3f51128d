#pragma once
// The measured ZMP of the two ankle force/torque sensors: defined with the sensor readings in
// hw/ (walk/hw/sensor_readings.hpp); these names keep the simulator's spelling.
#include "walk/hw/sensor_readings.hpp"

namespace walk::sim {

using hw::FootCop;
using hw::footCop;
using hw::MeasuredZmp;
using hw::measuredZmp;

}  // namespace walk::sim

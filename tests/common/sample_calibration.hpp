#pragma once
// A real magnetometer calibration (walk 32's turn), as the calibration-file tests store it.
#include "pdrnav/magnetometer/calibration_store.hpp"

namespace pdrnav::testing {

inline magnetometer::StoredCalibration sample_calibration() {
  using namespace magnetometer;
  StoredCalibration v;
  MagnetometerCalibration& c = v.calibration;
  c.misalignment << 0.999910279607123, 2.80811878441e-05, -0.0133952211118, 2.80811878441e-05, 0.999991210994,
      0.00419251081848, 0.0133952211118, -0.00419251081848, 0.9999014906;
  c.hard_iron_uT = {3.0971124393312345, -32.51756267491};
  c.soft_iron_correction << 1.00968127094, 0.0152329939637, 0.0152329939637, 0.990641376538;
  c.vertical_offset_uT = -1.25;
  c.field_radius_uT = 24.1864434144;
  c.stats = {14, 0.0287, 0.0351, 0.0339, 0.0419, 0.0714285714286, 0.0140364537717, 1.0366, 0.45068, 0.9656, 7, true};
  v.origin = {10.015, 25.57, "walk \"one\".csv", CalibrationSite{-31.9398, 115.9665, 20.0}, true};
  return v;
}

}  // namespace pdrnav::testing

// `pdrnav calibrate` on the simulator's calibration circle (scenario "short", t 10-26 s):
// the file it writes is compared with the simulator's true magnetometer errors (meta.json)
// where the two are comparable, and the calibrated heading with the true heading; plus the
// plot, a gate rejection, and one-line errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "cli_runner.hpp"
#include "pdrnav/magnetometer/calibration_store.hpp"

namespace {

namespace fs = std::filesystem;
namespace mag = pdrnav::magnetometer;
using pdrnav::testing::CliRun;
using pdrnav::testing::json_number;
using pdrnav::testing::run_cli;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first n numbers after "key": (brackets, commas and whitespace skipped).
std::vector<double> numbers_after(const std::string& json, const std::string& key, std::size_t n, std::size_t from = 0) {
  std::vector<double> v;
  std::size_t at = json.find("\"" + key + "\":", from);
  if (at == std::string::npos) return v;
  const char* p = json.c_str() + at + key.size() + 3;
  while (v.size() < n && *p) {
    if (*p == '[' || *p == ']' || *p == ',' || std::isspace(static_cast<unsigned char>(*p))) {
      ++p;
      continue;
    }
    char* end = nullptr;
    v.push_back(std::strtod(p, &end));
    if (end == p) break;
    p = end;
  }
  return v;
}

double wrap180(double d) { return std::remainder(d, 360.0); }

class CliCalibrate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("pdrnav_cli_calibrate_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    const CliRun sim = run_cli("simulate --scenario '" + std::string(PDRNAV_CONFIG_DIR) + "/scenarios/short.yaml' --output '" +
                               (*dir_ / "sim").string() + "' --seed 1");
    ASSERT_EQ(sim.status, 0) << sim.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string path(const std::string& name) { return (*dir_ / name).string(); }
  static std::string sim(const std::string& name) { return (*dir_ / "sim" / name).string(); }
  static fs::path* dir_;
};
fs::path* CliCalibrate::dir_ = nullptr;

TEST_F(CliCalibrate, CircleMatchesTheSimulatorsTruth) {
  const std::string meta = slurp(sim("meta.json"));
  const std::size_t circles = meta.find("\"calibration_circles\":");
  ASSERT_NE(circles, std::string::npos);
  const auto t0 = numbers_after(meta, "t_start", 1, circles), t1 = numbers_after(meta, "t_end", 1, circles);
  ASSERT_TRUE(t0.size() == 1 && t1.size() == 1);
  char window[64];
  std::snprintf(window, sizeof window, " --from %.3f --to %.3f", t0[0] - 0.5, t1[0] + 0.5);
  const CliRun r = run_cli("calibrate --input '" + sim("imu.csv") + "' --output '" + path("mag.yaml") + "' --plot '" +
                           path("mag.svg") + "' --json" + window);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\"accepted\":true"), std::string::npos) << r.output;
  EXPECT_GE(json_number(r.output, "points"), 12);

  const mag::LoadResult file = mag::load_calibration(path("mag.yaml"));
  ASSERT_TRUE(file.ok()) << file.message;
  const mag::MagnetometerCalibration& c = file.value->calibration;
  EXPECT_FALSE(file.value->origin.levelled_input);  // fitted and applied in the body frame

  // Truth: m = A S b + h. On a level turn the body-frame field traces the ellipse
  // centre (A S e_up B_up + h)_xy with shape (A S)_xy H, seen through the fit's plane rotation P.
  const auto a = numbers_after(meta, "misalignment", 9), s = numbers_after(meta, "soft_iron", 9);
  const auto h = numbers_after(meta, "hard_iron_uT", 3), enu = numbers_after(meta, "enu_uT", 3);
  const auto horiz = numbers_after(meta, "horizontal_nT", 1), decl = numbers_after(meta, "declination_deg", 1);
  ASSERT_TRUE(a.size() == 9 && s.size() == 9 && h.size() == 3 && enu.size() == 3 && horiz.size() == 1 && decl.size() == 1);
  const Eigen::Matrix3d A = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(a.data());
  const Eigen::Matrix3d S = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s.data());
  const Eigen::Matrix3d K = c.misalignment * A * S;
  const Eigen::Vector3d centre = c.misalignment * (A * S * Eigen::Vector3d(0, 0, enu[2]) + Eigen::Vector3d(h[0], h[1], h[2]));
  const double H = horiz[0] / 1000.0;
  const Eigen::Matrix2d K2 = K.topLeftCorner<2, 2>();
  const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(K2).singularValues();
  const double centre_error = (c.hard_iron_uT - centre.head<2>()).norm();
  // The correction must map the true ellipse onto a circle: C K2 H / R is a rotation.
  const Eigen::Matrix2d Q = c.soft_iron_correction * K2 * H / c.field_radius_uT;
  const double orthogonality = (Q.transpose() * Q - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff();
  std::printf("hard iron fit (%.2f, %.2f) truth (%.2f, %.2f) uT: error %.2f uT; axis ratio fit %.4f truth %.4f; radius fit %.2f truth %.2f uT; "
              "|Q^T Q - I| %.4f\n",
              c.hard_iron_uT.x(), c.hard_iron_uT.y(), centre.x(), centre.y(), centre_error, c.stats.axis_ratio, sv(0) / sv(1),
              c.field_radius_uT, H * std::sqrt(K2.determinant()), orthogonality);
  // Issue 5's targets: hard iron within 0.5 uT, soft iron within 1 %. (Fitted after levelling,
  // as before, the stance tilts turned the 31-uT hard iron by up to 0.35 uT.)
  EXPECT_LT(centre_error, 0.5);
  EXPECT_NEAR(c.stats.axis_ratio, sv(0) / sv(1), 0.01);
  EXPECT_NEAR(c.field_radius_uT, H * std::sqrt(K2.determinant()), 0.3);
  EXPECT_LT(orthogonality, 0.01);

  // Calibrated magnetic heading + declination vs the true heading at each circle footfall.
  std::vector<double> truth_t, truth_heading;
  {
    std::ifstream in(sim("footfalls.csv"));
    std::string line;
    std::getline(in, line);  // index,t,x,y,z,heading_deg,context
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
      ASSERT_GE(f.size(), 6u) << line;
      truth_t.push_back(std::stod(f[1]));
      truth_heading.push_back(std::stod(f[5]));
    }
  }
  double sum = 0, sum2 = 0;
  int n = 0;
  for (std::size_t at = r.output.find("\"footfalls\":["); (at = r.output.find("{\"t\":", at)) != std::string::npos; ++at) {
    const double t = json_number(r.output.substr(at), "t"), heading = json_number(r.output.substr(at), "heading_deg");
    std::size_t k = 0;
    for (std::size_t i = 1; i < truth_t.size(); ++i)
      if (std::abs(truth_t[i] - t) < std::abs(truth_t[k] - t)) k = i;
    // The truth's stance ends at heel-off; the detector's a little later, as the heel rises.
    ASSERT_LT(std::abs(truth_t[k] - t), 0.25) << t;
    const double e = wrap180(heading + decl[0] - truth_heading[k]);
    sum += e;
    sum2 += e * e;
    ++n;
  }
  ASSERT_GE(n, 12);
  const double mean = sum / n, rms = std::sqrt(sum2 / n), spread = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  std::printf("heading error at %d circle footfalls: mean %.2f deg, RMS %.2f deg, RMS about the mean %.2f deg\n", n, mean, rms, spread);
  // Issue 5: <= 1 deg RMS. The mean is the magnetometer's yaw misalignment (unobservable);
  // the spread is mostly the circle's pivot turns inside the stances, which the stance mean
  // averages while the truth is the stance's end.
  EXPECT_LT(rms, 1.0);
  EXPECT_LT(spread, 0.7);

  const std::string svg = slurp(path("mag.svg"));
  EXPECT_EQ(svg.rfind("<svg", 0), 0u) << svg.substr(0, 80);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

TEST_F(CliCalibrate, StraightWalkIsRejectedAndNothingWritten) {
  // 30-45 s is the straight leg: no turn, so the coverage gate (at least) rejects it.
  const CliRun r = run_cli("calibrate --input '" + sim("imu.csv") + "' --output '" + path("straight.yaml") + "' --from 30 --to 45");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_FALSE(fs::exists(path("straight.yaml")));
  EXPECT_NE(r.output.find("verdict      rejected"), std::string::npos) << r.output;
  const auto err = r.output.find("pdrnav: error: calibration rejected, not written: ");
  ASSERT_NE(err, std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\n', err), r.output.size() - 1) << r.output;  // one line, the last
}

TEST_F(CliCalibrate, TooFewFootfallsIsOneLineError) {
  const CliRun r = run_cli("calibrate --input '" + sim("imu.csv") + "' --output '" + path("few.yaml") + "' --from 0 --to 12");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output.rfind("pdrnav: error: ", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("need at least 5"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << r.output;
}

TEST_F(CliCalibrate, LogWithoutMagnetometerIsOneLineError) {
  // The simulated log with its magnetometer columns cut off.
  std::ifstream in(sim("imu.csv"));
  std::ofstream out(path("nomag.csv"));
  std::string line;
  for (int i = 0; i < 4000 && std::getline(in, line); ++i) {
    std::size_t cut = 0;
    for (int k = 0; k < 7 && cut != std::string::npos; ++k) cut = line.find(',', cut + (k ? 1 : 0));
    out << line.substr(0, cut) << "\n";
  }
  out.close();
  const CliRun r = run_cli("calibrate --input '" + path("nomag.csv") + "' --output '" + path("nomag.yaml") + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output, "pdrnav: error: " + path("nomag.csv") + ": no magnetometer in the log (no mx,my,mz columns)\n");
}

}  // namespace

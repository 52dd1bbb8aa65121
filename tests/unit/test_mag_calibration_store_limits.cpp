// Calibration file on hostile input (issue 10): intact but implausible values, counts that
// do not fit an integer, a FIFO, an oversized file, a symlinked file, control bytes.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <string>

#include "pdrnav/magnetometer/calibration_store.hpp"
#include "sample_calibration.hpp"
#include "scratch_dir_test.hpp"

using namespace pdrnav::magnetometer;
namespace fs = std::filesystem;

namespace {

StoredCalibration good() {
  StoredCalibration v = pdrnav::testing::sample_calibration();
  v.origin = {10.015, 25.57, "walk.csv", std::nullopt, false};
  return v;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class CalibrationStoreLimits : public pdrnav::testing::ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    file_ = (dir_ / "mag.yaml").string();
  }
  // Saves `v` (a good checksum) and loads it back.
  LoadResult round_trip(const StoredCalibration& v) {
    save_calibration(file_, v);
    return load_calibration(file_);
  }
  std::string file_;
};

TEST_F(CalibrationStoreLimits, TheGoodSampleIsPlausible) {
  EXPECT_EQ(implausibility(good().calibration), "");
  EXPECT_TRUE(round_trip(good()).ok());
}

TEST_F(CalibrationStoreLimits, IntactButImplausibleValuesAreRefusedWithAReason) {
  struct Case {
    const char* reason;
    void (*spoil)(MagnetometerCalibration&);
  };
  const Case cases[] = {
      {"hard_iron_uT 1e+30 uT is beyond any magnetometer's range", [](MagnetometerCalibration& c) { c.hard_iron_uT.x() = 1e30; }},
      {"hard_iron_uT 1414.21 uT", [](MagnetometerCalibration& c) { c.hard_iron_uT = {1000.0, -1000.0}; }},
      {"vertical_offset_uT -2000 uT", [](MagnetometerCalibration& c) { c.vertical_offset_uT = -2000.0; }},
      {"soft_iron_correction is not symmetric positive definite", [](MagnetometerCalibration& c) { c.soft_iron_correction.setZero(); }},
      {"soft_iron_correction is not symmetric positive definite",
       [](MagnetometerCalibration& c) { c.soft_iron_correction = -c.soft_iron_correction; }},
      {"soft_iron_correction is not symmetric positive definite",
       [](MagnetometerCalibration& c) { c.soft_iron_correction(0, 1) = 0.5; }},
      {"soft_iron_correction scales by ", [](MagnetometerCalibration& c) { c.soft_iron_correction *= 1e-6; }},
      {"soft_iron_correction has axis ratio 20", [](MagnetometerCalibration& c) { c.soft_iron_correction << 4.0, 0, 0, 0.2; }},
      {"field_radius_uT 0 uT is not an Earth field", [](MagnetometerCalibration& c) { c.field_radius_uT = 0.0; }},
      {"field_radius_uT 5000 uT is not an Earth field", [](MagnetometerCalibration& c) { c.field_radius_uT = 5000.0; }},
      {"misalignment is not a rotation", [](MagnetometerCalibration& c) { c.misalignment *= 2.0; }},
      {"misalignment is not a rotation", [](MagnetometerCalibration& c) { c.misalignment.row(2) *= -1.0; }},
      {"stats.points 2 outside [5, 1000000000]", [](MagnetometerCalibration& c) { c.stats.points = 2; }},
      {"stats.footfalls 15 exceeds stats.points", [](MagnetometerCalibration& c) { c.stats.footfalls = 15; }},
      {"a stats residual is negative", [](MagnetometerCalibration& c) { c.stats.ellipse_sigma_uT = -1.0; }},
      {"outside [0, 1]", [](MagnetometerCalibration& c) { c.stats.outlier_fraction = 2.0; }},
  };
  for (const Case& k : cases) {
    StoredCalibration v = good();
    k.spoil(v.calibration);
    const LoadResult r = round_trip(v);
    EXPECT_EQ(r.status, LoadStatus::kImplausible) << k.reason << ": " << r.message;
    EXPECT_FALSE(r.value) << k.reason;
    EXPECT_EQ(r.message.rfind(file_ + ": implausible calibration: ", 0), 0u) << r.message;
    EXPECT_NE(r.message.find(k.reason), std::string::npos) << r.message;
  }
}

TEST_F(CalibrationStoreLimits, CountsThatDoNotFitAreCorruptNotCast) {
  // 1e+30 points: converting it to size_t was undefined behaviour (UBSan float-cast-overflow),
  // and it happened before the checksum was looked at.
  save_calibration(file_, good());
  const std::string text = slurp(file_);
  for (const auto& [from, to, why] :
       {std::tuple<std::string, std::string, std::string>{"points: 14", "points: 1e+30", "stats.points: not a count"},
        {"points: 14", "points: -3", "stats.points: not a count"},
        {"solver_iterations: 7", "solver_iterations: 1e+30", "stats.solver_iterations: not a count"},
        {"solver_iterations: 7", "solver_iterations: 2.5", "stats.solver_iterations: not a count"},
        {"solver_iterations: 7", "solver_iterations: 3000000000", "stats.solver_iterations: not a count"}}) {
    std::string bad = text;
    ASSERT_NE(bad.find(from), std::string::npos) << from;
    bad.replace(bad.find(from), from.size(), to);
    std::ofstream(file_, std::ios::binary) << bad;
    const LoadResult r = load_calibration(file_);
    EXPECT_EQ(r.status, LoadStatus::kCorrupt) << to;
    EXPECT_EQ(r.message, file_ + ": corrupt: " + why) << to;
  }
}

TEST_F(CalibrationStoreLimits, AFifoIsRefusedWithoutBlocking) {
  ASSERT_EQ(::mkfifo(file_.c_str(), 0600), 0);
  auto result = std::async(std::launch::async, [&] { return load_calibration(file_); });
  if (result.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    ::close(::open(file_.c_str(), O_WRONLY | O_NONBLOCK));  // unblock the reader: it sees EOF
    FAIL() << "load_calibration blocked on a FIFO";
  }
  const LoadResult r = result.get();
  EXPECT_EQ(r.status, LoadStatus::kCorrupt);
  EXPECT_EQ(r.message, file_ + ": corrupt: not a regular file");
  const LoadResult d = load_calibration(dir_.string());
  EXPECT_EQ(d.message, dir_.string() + ": corrupt: is a directory");
}

TEST_F(CalibrationStoreLimits, AnOversizedFileIsRefused) {
  save_calibration(file_, good());
  std::ofstream(file_, std::ios::app | std::ios::binary) << "# " << std::string(kMaxCalibrationFileBytes, 'x') << "\n";
  const LoadResult r = load_calibration(file_);
  EXPECT_EQ(r.status, LoadStatus::kCorrupt);
  EXPECT_EQ(r.message, file_ + ": corrupt: larger than 64 KiB: not a calibration file");
}

TEST_F(CalibrationStoreLimits, SavingThroughASymlinkKeepsTheLink) {
  // A calibration kept in a shared place and linked into each configuration's folder.
  fs::create_directories(dir_ / "shared");
  const fs::path real = dir_ / "shared" / "mag.yaml";
  save_calibration(real.string(), good());
  const fs::path link = dir_ / "link.yaml";
  fs::create_symlink("shared/mag.yaml", link);  // relative, as ln -s makes it
  const fs::path link2 = dir_ / "link2.yaml";   // and a chain of two
  fs::create_symlink(link.filename(), link2);
  StoredCalibration next = good();
  next.calibration.field_radius_uT = 30.0;
  save_calibration(link2.string(), next);
  EXPECT_TRUE(fs::is_symlink(link2));
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(fs::read_symlink(link), fs::path("shared/mag.yaml"));
  const LoadResult r = load_calibration(real.string());
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.value->calibration.field_radius_uT, 30.0);
  // No temporary file left next to the link or the target.
  for (const auto& e : fs::recursive_directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  // A dangling link: the file it names is created, the link stays.
  const fs::path dangling = dir_ / "dangling.yaml";
  fs::create_symlink("shared/new.yaml", dangling);
  save_calibration(dangling.string(), good());
  EXPECT_TRUE(fs::is_symlink(dangling));
  EXPECT_TRUE(load_calibration((dir_ / "shared" / "new.yaml").string()).ok());
}

TEST_F(CalibrationStoreLimits, ControlBytesFromTheFileAreNotEchoed) {
  save_calibration(file_, good());
  std::string text = slurp(file_);
  const std::size_t at = text.find("checksum: \"") + 11;
  text.replace(at, 8, "\\e[2J\\e]0;pwned\\a");  // YAML escapes: ESC and BEL in the value
  std::ofstream(file_, std::ios::binary) << text;
  const LoadResult r = load_calibration(file_);
  EXPECT_EQ(r.status, LoadStatus::kCorrupt);
  for (const char c : r.message) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f) << r.message;
  EXPECT_NE(r.message.find("file says \\x1b[2J\\x1b]0;pwned\\x07"), std::string::npos) << r.message;
}

}  // namespace

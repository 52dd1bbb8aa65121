// Calibration file: exact round trip at the printed precision, every kind of corruption,
// a write cut off midway (the good file survives), a future version, a missing file.
#include <gtest/gtest.h>

#include "sample_calibration.hpp"
#include "scratch_dir_test.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "pdrnav/magnetometer/calibration_store.hpp"

using namespace pdrnav::magnetometer;
namespace fs = std::filesystem;

namespace {

StoredCalibration sample() { return pdrnav::testing::sample_calibration(); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

class CalibrationStore : public pdrnav::testing::ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    file_ = (dir_ / "mag.yaml").string();
  }
  std::string file_;
};

// Equal at 12 significant digits, the precision the file prints.
void expect_printed_equal(double a, double b) { EXPECT_NEAR(a, b, 1e-11 * std::max(1.0, std::abs(b))); }

TEST_F(CalibrationStore, RoundTripIsExactToThePrintedPrecision) {
  const StoredCalibration v = sample();
  save_calibration(file_, v);
  const LoadResult r = load_calibration(file_);
  ASSERT_TRUE(r.ok()) << r.message;
  const MagnetometerCalibration& a = r.value->calibration;
  const MagnetometerCalibration& b = v.calibration;
  for (int i = 0; i < 9; ++i) expect_printed_equal(a.misalignment(i), b.misalignment(i));
  for (int i = 0; i < 4; ++i) expect_printed_equal(a.soft_iron_correction(i), b.soft_iron_correction(i));
  expect_printed_equal(a.hard_iron_uT.x(), b.hard_iron_uT.x());
  expect_printed_equal(a.hard_iron_uT.y(), b.hard_iron_uT.y());
  EXPECT_EQ(a.vertical_offset_uT, b.vertical_offset_uT);
  expect_printed_equal(a.field_radius_uT, b.field_radius_uT);
  EXPECT_EQ(a.stats.points, 14u);
  EXPECT_EQ(a.stats.solver_iterations, 7);
  EXPECT_TRUE(a.stats.converged);
  expect_printed_equal(a.stats.outlier_fraction, b.stats.outlier_fraction);
  EXPECT_EQ(r.value->origin.source, v.origin.source);
  ASSERT_TRUE(r.value->origin.site);
  EXPECT_EQ(r.value->origin.site->longitude_deg, 115.9665);
  EXPECT_TRUE(r.value->origin.levelled_input);
  EXPECT_EQ(r.value->origin.data_t_end_s, 25.57);
  // What was read prints to the same text: nothing is lost beyond the printed digits.
  EXPECT_EQ(canonical_payload(*r.value), canonical_payload(v));
  const std::string first = slurp(file_);
  save_calibration(file_, *r.value);
  EXPECT_EQ(slurp(file_), first);
}

// Issue 9: the fit's quality figures travel with it, so the next walk can tell whether its
// own fit is better; the footfalls behind it are one of them (absent in older files: 0).
TEST_F(CalibrationStore, FootfallsRoundTripAndMayBeAbsent) {
  StoredCalibration v = sample();
  v.calibration.stats.points = 136;
  v.calibration.stats.footfalls = 17;
  save_calibration(file_, v);
  const LoadResult r = load_calibration(file_);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.value->calibration.stats.footfalls, 17u);
  EXPECT_EQ(r.value->calibration.stats.points, 136u);
  expect_printed_equal(r.value->calibration.heading_sigma_rad(), v.calibration.heading_sigma_rad());
  v.calibration.stats.footfalls = 0;
  save_calibration(file_, v);
  EXPECT_EQ(slurp(file_).find("footfalls"), std::string::npos);
  const LoadResult old = load_calibration(file_);
  ASSERT_TRUE(old.ok()) << old.message;
  EXPECT_EQ(old.value->calibration.stats.footfalls, 0u);
}

TEST_F(CalibrationStore, WithoutSiteLoads) {
  StoredCalibration v = sample();
  v.origin.site.reset();
  save_calibration(file_, v);
  const LoadResult r = load_calibration(file_);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.value->origin.site);
}

TEST_F(CalibrationStore, FlippedDigitIsAChecksumMismatch) {
  save_calibration(file_, sample());
  std::string text = slurp(file_);
  const auto at = text.find("field_radius_uT: 24.18");
  ASSERT_NE(at, std::string::npos);
  text[at + 20] = '9';  // 24.18... -> 24.19...
  spit(file_, text);
  const LoadResult r = load_calibration(file_);
  EXPECT_EQ(r.status, LoadStatus::kCorrupt);
  EXPECT_NE(r.message.find("corrupt: checksum mismatch"), std::string::npos) << r.message;
  EXPECT_FALSE(r.value);
}

TEST_F(CalibrationStore, ReformattedButEqualStillChecks) {
  save_calibration(file_, sample());
  std::string text = slurp(file_);
  const auto at = text.find("vertical_offset_uT: -1.25");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 25, "vertical_offset_uT:   -1.250");
  spit(file_, text);
  EXPECT_TRUE(load_calibration(file_).ok()) << load_calibration(file_).message;
}

TEST_F(CalibrationStore, TruncatedGarbageAndNonFiniteAreCorrupt) {
  save_calibration(file_, sample());
  const std::string text = slurp(file_);
  for (const std::size_t keep : {text.size() / 3, text.size() / 2, text.size() - 12}) {
    spit(file_, text.substr(0, keep));
    const LoadResult r = load_calibration(file_);
    EXPECT_EQ(r.status, LoadStatus::kCorrupt) << keep << ": " << r.message;
    EXPECT_NE(r.message.find(": corrupt: "), std::string::npos) << r.message;
  }
  spit(file_, "\x01\x02 [{{ not yaml ::: \xff\n");
  EXPECT_EQ(load_calibration(file_).status, LoadStatus::kCorrupt);
  spit(file_, "hello: world\n");
  EXPECT_NE(load_calibration(file_).message.find("not a pdrnav-magnetometer-calibration file"), std::string::npos);
  spit(file_, "");
  EXPECT_EQ(load_calibration(file_).status, LoadStatus::kCorrupt);

  std::string nan = text;
  nan.replace(nan.find("vertical_offset_uT: -1.25"), 25, "vertical_offset_uT: .nan");
  spit(file_, nan);
  const LoadResult r = load_calibration(file_);
  EXPECT_EQ(r.status, LoadStatus::kCorrupt);
  EXPECT_NE(r.message.find("vertical_offset_uT: not a finite number"), std::string::npos) << r.message;

  std::string missing = text;
  missing.erase(missing.find("field_radius_uT:"), missing.find('\n', missing.find("field_radius_uT:")) + 1 - missing.find("field_radius_uT:"));
  spit(file_, missing);
  EXPECT_NE(load_calibration(file_).message.find("missing field field_radius_uT"), std::string::npos)
      << load_calibration(file_).message;
}

TEST_F(CalibrationStore, WriteCutOffMidwayLeavesTheGoodFile) {
  const StoredCalibration good = sample();
  save_calibration(file_, good);
  const std::string before = slurp(file_);
  StoredCalibration next = sample();
  next.calibration.field_radius_uT = 30.0;
  SaveOptions crash;
  crash.simulate_crash_after_bytes = before.size() / 2;
  EXPECT_THROW(save_calibration(file_, next, crash), std::runtime_error);
  // The half-written temporary file is there, as after a real crash, and the target is not it.
  std::size_t temps = 0;
  for (const auto& e : fs::directory_iterator(dir_))
    if (e.path().filename().string().starts_with(".mag.yaml.tmp.")) {
      ++temps;
      EXPECT_EQ(fs::file_size(e.path()), before.size() / 2);
    }
  EXPECT_EQ(temps, 1u);
  EXPECT_EQ(slurp(file_), before);
  const LoadResult r = load_calibration(file_);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.value->calibration.field_radius_uT, good.calibration.field_radius_uT);
  // A later save succeeds despite the leftover.
  save_calibration(file_, next);
  EXPECT_EQ(load_calibration(file_).value->calibration.field_radius_uT, 30.0);
}

TEST_F(CalibrationStore, FirstWriteCutOffLeavesNoFile) {
  SaveOptions crash;
  crash.simulate_crash_after_bytes = 100;
  EXPECT_THROW(save_calibration(file_, sample(), crash), std::runtime_error);
  EXPECT_EQ(load_calibration(file_).status, LoadStatus::kMissing);
}

TEST_F(CalibrationStore, OtherVersionIsNotSupported) {
  save_calibration(file_, sample());
  std::string text = slurp(file_);
  text.replace(text.find("version: 1"), 10, "version: 2");
  spit(file_, text);
  const LoadResult r = load_calibration(file_);
  EXPECT_EQ(r.status, LoadStatus::kUnsupportedVersion);
  EXPECT_EQ(r.message, file_ + ": version 2 not supported (this build reads 1)");
}

TEST_F(CalibrationStore, MissingFile) {
  const LoadResult r = load_calibration((dir_ / "nope.yaml").string());
  EXPECT_EQ(r.status, LoadStatus::kMissing);
  EXPECT_NE(r.message.find("missing"), std::string::npos);
  EXPECT_FALSE(r.value);
}

TEST_F(CalibrationStore, UnwritableDirectoryThrowsAndNamesThePath) {
  const std::string bad = (dir_ / "no" / "such" / "dir" / "mag.yaml").string();
  try {
    save_calibration(bad, sample());
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad + ":", 0), 0u) << e.what();
  }
}

}  // namespace

// time_unit: samples: a sample index as the clock (SampleIndexClock, and ImuLogReader with a
// profile that uses it). Skips keep the index's time and are counted; a counter that wraps
// at a power of two goes on across the wrap; a restart goes on one sample after the last row.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "input_error_expectations.hpp"
#include "pdrnav/common/error.hpp"
#include "pdrnav/config/config_node.hpp"
#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/io/sample_index_clock.hpp"
#include "pdrnav/io/sensor_profile.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav {
namespace {

TEST(SampleIndexClock, TimeIsTheIndexOverTheRate) {
  SampleIndexClock c(200.0);
  EXPECT_EQ(c.time_of(10), 10 / 200.0);
  EXPECT_EQ(c.time_of(11), 11 / 200.0);
  EXPECT_EQ(c.time_of(11), 11 / 200.0);  // a repeated index: the TimestampGuard's business
  EXPECT_EQ(c.stats().skips, 0u);
  EXPECT_EQ(c.stats().wraps, 0u);
}

TEST(SampleIndexClock, ASkipKeepsTheTimeOfTheIndexAndIsCounted) {
  SampleIndexClock c(100.0);
  c.time_of(0);
  c.time_of(1);
  EXPECT_EQ(c.time_of(5), 0.05);  // 2, 3, 4 lost
  c.time_of(6);
  EXPECT_EQ(c.time_of(8), 0.08);  // 7 lost
  EXPECT_EQ(c.stats().skips, 2u);
  EXPECT_EQ(c.stats().missing, 4u);
  EXPECT_EQ(c.stats().wraps, 0u);
}

TEST(SampleIndexClock, ASixteenBitCounterGoesOnAcrossItsWrap) {
  SampleIndexClock c(400.0);
  c.time_of(65534);
  EXPECT_EQ(c.time_of(65535), 65535 / 400.0);
  EXPECT_EQ(c.time_of(0), 65536 / 400.0);
  EXPECT_EQ(c.time_of(1), 65537 / 400.0);
  // The next wrap lost 65534, 65535 and 0: the time says so.
  SampleIndexClock lossy(400.0);
  lossy.time_of(65532);
  lossy.time_of(65533);
  EXPECT_EQ(lossy.time_of(1), 65537 / 400.0);
  EXPECT_EQ(lossy.stats().wraps, 1u);
  EXPECT_EQ(lossy.stats().skips, 1u);
  EXPECT_EQ(lossy.stats().missing, 3u);
  // An 8-bit counter too.
  SampleIndexClock byte(100.0);
  for (int k = 250; k < 256; ++k) byte.time_of(k);
  EXPECT_EQ(byte.time_of(0), 256 / 100.0);
  EXPECT_EQ(byte.stats().wraps, 1u);
  EXPECT_EQ(byte.stats().missing, 0u);
}

TEST(SampleIndexClock, ARestartGoesOnOneSampleAfterTheLastRow) {
  // 40000 -> 3 is no wrap of a 16-bit counter (it would have lost 25539 samples, 2 min).
  SampleIndexClock c(200.0);
  c.time_of(39999);
  c.time_of(40000);
  EXPECT_EQ(c.time_of(3), 40001 / 200.0);
  EXPECT_EQ(c.time_of(4), 40002 / 200.0);
  EXPECT_EQ(c.stats().wraps, 1u);
  EXPECT_EQ(c.stats().skips, 0u);
}

TEST(SampleIndexClock, ALateRowKeepsItsOwnTimeForTheGuardToDrop) {
  SampleIndexClock c(100.0);
  c.time_of(100);
  c.time_of(101);
  c.time_of(103);
  EXPECT_EQ(c.time_of(102), 1.02);  // late by one: behind the newest, not a wrap
  EXPECT_EQ(c.time_of(104), 1.04);
  EXPECT_EQ(c.stats().wraps, 0u);
  EXPECT_EQ(c.stats().skips, 1u);   // 101 -> 103
}

class SampleIndexLog : public testing::ScratchDirTest {
 protected:
  SensorProfile profile(double rate_hz) const {
    const std::string path = write("index.yaml",
                                   "columns:\n"
                                   "  time: time_index\n"
                                   "  gyro: [gx, gy, gz]\n"
                                   "  accel: [ax, ay, az]\n"
                                   "time_unit: samples\n"
                                   "rate_hz: " + std::to_string(rate_hz) + "\n"
                                   "gyro_unit: rad/s\n"
                                   "accel_unit: m/s^2\n"
                                   "axes: [x, y, z]\n");
    return SensorProfile::load(path);
  }
  // A UCR-style log: the index, then the six channels.
  std::string log(const std::vector<std::string>& indices) const {
    std::string s = "time_index,gx,gy,gz,ax,ay,az\n";
    for (const auto& i : indices) s += i + ",0.01,0.02,0.03,0.1,0.2,9.8\n";
    return write("log.csv", s);
  }
};

TEST_F(SampleIndexLog, TheReaderTimesRowsByTheirIndexAndCountsSkipsAndWraps) {
  ImuLogReader reader(log({"65533", "65534", "65535", "0", "1", "4", "5"}), profile(200.0));
  std::vector<double> t;
  ImuSample s;
  while (reader.next(s)) t.push_back(s.t);
  EXPECT_EQ(t, (std::vector<double>{65533 / 200.0, 65534 / 200.0, 65535 / 200.0, 65536 / 200.0, 65537 / 200.0,
                                    65540 / 200.0, 65541 / 200.0}));
  EXPECT_EQ(reader.stats().index_wraps, 1u);
  EXPECT_EQ(reader.stats().index_skips, 1u);
  EXPECT_EQ(reader.stats().index_missing, 2u);
}

TEST_F(SampleIndexLog, AnIndexMustBeAWholeNumber) {
  const std::string path = log({"0", "1", "2.5", "3"});
  testing::expect_input_error(
      [&] {
        ImuLogReader reader(path, profile(100.0));
        ImuSample s;
        while (reader.next(s)) {
        }
      },
      path, 4, "column 'time_index': not a whole sample index (time_unit: samples): 2.5");
  // Skipped like any bad row when asked, and the clock never saw it.
  ImuLogReader lenient(path, profile(100.0), {.skip_bad_rows = true});
  ImuSample s;
  std::vector<double> t;
  while (lenient.next(s)) t.push_back(s.t);
  EXPECT_EQ(t, (std::vector<double>{0.0, 0.01, 0.03}));
  EXPECT_EQ(lenient.stats().rows_skipped, 1u);
  EXPECT_EQ(lenient.stats().index_skips, 1u);  // 1 -> 3 as far as the clock knows
}

}  // namespace
}  // namespace pdrnav

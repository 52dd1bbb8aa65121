// ImuLogReader: canonical and profiled logs, plain and gzip, and every kind of bad input.
#include <gtest/gtest.h>
#include <zlib.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "pdrnav/common/error.hpp"
#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/io/sensor_profile.hpp"

namespace pdrnav {
namespace {

namespace fs = std::filesystem;

const std::string kData = PDRNAV_TEST_DATA_DIR;
const std::string kSensors = std::string(PDRNAV_CONFIG_DIR) + "/sensors/";

const std::string kCanonical =
    "t,gx,gy,gz,ax,ay,az\n"
    "0,0.1,0.2,0.3,1,2,9.5\n"
    "0.005,-0.1,-0.2,-0.3,1.5,2.5,9.75\n"
    "0.01,1e-3,+2E-3,-3.5e+0,0,0,9.80665\n";

std::vector<ImuSample> read_all(const std::string& path, const SensorProfile& profile = SensorProfile::canonical(),
                                ImuLogReaderOptions options = {}) {
  ImuLogReader reader(path, profile, options);
  std::vector<ImuSample> out;
  ImuSample s;
  while (reader.next(s)) out.push_back(s);
  return out;
}

// The InputError message of reading `path` to the end, or "" when it reads cleanly.
std::string error_of(const std::string& path, const SensorProfile& profile = SensorProfile::canonical(),
                     ImuLogReaderOptions options = {}) {
  try {
    read_all(path, profile, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_same(const std::vector<ImuSample>& a, const std::vector<ImuSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].t, b[i].t) << i;
    ASSERT_EQ(a[i].gyro, b[i].gyro) << i;
    ASSERT_EQ(a[i].accel, b[i].accel) << i;
    ASSERT_EQ(a[i].mag, b[i].mag) << i;
    ASSERT_EQ(a[i].has_mag, b[i].has_mag) << i;
  }
}

class ImuLogReaderTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) /
           ("pdrnav_imu_log_reader_" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& content) const {
    const std::string path = (dir_ / name).string();
    std::ofstream out(path, std::ios::binary);
    out << content;
    return path;
  }
  std::string write_gz(const std::string& name, const std::string& content) const {
    const std::string path = (dir_ / name).string();
    gzFile gz = gzopen(path.c_str(), "wb");
    EXPECT_NE(gz, nullptr);
    EXPECT_EQ(gzwrite(gz, content.data(), unsigned(content.size())), int(content.size()));
    gzclose(gz);
    return path;
  }
  // "<path>:<line>: " as InputError writes it.
  static std::string at(const std::string& path, std::size_t line) { return path + ":" + std::to_string(line) + ": "; }

  fs::path dir_;
};

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST_F(ImuLogReaderTest, CanonicalWithoutMag) {
  const std::string path = write("a.csv", kCanonical);
  ImuLogReader reader(path, SensorProfile::canonical());
  EXPECT_FALSE(reader.has_mag());
  ImuSample s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(reader.line(), 2u);
  EXPECT_EQ(s.t, 0.0);
  EXPECT_EQ(s.gyro, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(s.accel, Eigen::Vector3d(1, 2, 9.5));
  EXPECT_FALSE(s.has_mag);
  EXPECT_EQ(s.mag, Eigen::Vector3d::Zero());
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(s.t, 0.005);
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(reader.line(), 4u);
  EXPECT_EQ(s.gyro, Eigen::Vector3d(1e-3, 2e-3, -3.5));
  EXPECT_EQ(s.accel.z(), 9.80665);
  EXPECT_FALSE(reader.next(s));
  EXPECT_EQ(reader.stats().rows_read, 3u);
  EXPECT_EQ(reader.stats().rows_skipped, 0u);
  EXPECT_EQ(reader.bytes_total(), kCanonical.size());
  EXPECT_EQ(reader.bytes_consumed(), kCanonical.size());
}

TEST_F(ImuLogReaderTest, CanonicalWithMagInAnyColumnOrder) {
  const std::string path = write("m.csv",
                                 "mx,my,mz,ax,ay,az,t,gx,gy,gz,extra\n"
                                 "20,-5,40,0,0,9.8,1.5,0.1,0.2,0.3,junk\n");
  ImuLogReader reader(path, SensorProfile::canonical());
  EXPECT_TRUE(reader.has_mag());
  ImuSample s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_TRUE(s.has_mag);
  EXPECT_EQ(s.t, 1.5);
  EXPECT_EQ(s.mag, Eigen::Vector3d(20, -5, 40));
  EXPECT_EQ(s.gyro, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(s.accel, Eigen::Vector3d(0, 0, 9.8));
}

TEST_F(ImuLogReaderTest, PartialMagColumnsAreAnError) {
  const std::string path = write("pm.csv", "t,gx,gy,gz,ax,ay,az,mx\n0,0,0,0,0,0,9.8,1\n");
  const std::string e = error_of(path);
  EXPECT_CONTAINS(e, at(path, 1) + "header lacks required columns 'my', 'mz'");
}

TEST_F(ImuLogReaderTest, CrLfBlankLinesSpacesAndBom) {
  const std::string path = write("crlf.csv",
                                 "\xEF\xBB\xBFt,gx,gy,gz,ax,ay,az\r\n"
                                 "\r\n"
                                 "0, 0.1 ,0.2,0.3,1,2,9.5\r\n"
                                 "   \r\n"
                                 "\n"
                                 "0.005,-0.1,-0.2,-0.3,1.5,2.5,9.75\r\n");
  ImuLogReader reader(path, SensorProfile::canonical());
  ImuSample s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(reader.line(), 3u);
  EXPECT_EQ(s.gyro.x(), 0.1);
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(reader.line(), 6u);
  EXPECT_EQ(s.accel.z(), 9.75);
  EXPECT_FALSE(reader.next(s));
}

TEST_F(ImuLogReaderTest, LastLineWithoutNewlineIsFineWhenComplete) {
  std::string text = kCanonical;
  text.pop_back();
  const auto samples = read_all(write("nonl.csv", text));
  ASSERT_EQ(samples.size(), 3u);
  EXPECT_EQ(samples[2].accel.z(), 9.80665);
}

TEST_F(ImuLogReaderTest, GzipGivesTheSameSamplesAsPlain) {
  // Large enough to cross several 1 MiB blocks, so rows straddle block ends.
  std::string text = "t,gx,gy,gz,ax,ay,az,mx,my,mz\n";
  for (int i = 0; i < 60000; ++i) {
    const double t = i / 200.0;
    text += std::to_string(t) + "," + std::to_string(std::sin(t)) + "," + std::to_string(std::cos(t)) + ",-0.0123456789," +
            std::to_string(i % 17) + ".25,-" + std::to_string(i % 5) + ".5,9.80665,12.5,-3.25,40.125\n";
  }
  ASSERT_GT(text.size(), 3u << 20);
  const auto plain = read_all(write("big.csv", text));
  ASSERT_EQ(plain.size(), 60000u);
  EXPECT_EQ(plain.back().t, std::stod(std::to_string(59999 / 200.0)));
  expect_same(plain, read_all(write_gz("big.csv.gz", text)));
  // gzip is recognised by its magic bytes, not by the name; a plain file named .gz still reads.
  expect_same(plain, read_all(write_gz("big_gzip_named.csv", text)));
  expect_same(plain, read_all(write("big_plain_named.csv.gz", text)));
}

TEST_F(ImuLogReaderTest, ProgressCountsCompressedBytes) {
  std::string text = "t,gx,gy,gz,ax,ay,az\n";
  for (int i = 0; i < 20000; ++i) text += std::to_string(i) + ",0.1,0.2,0.3,1,2,9.5\n";
  const std::string path = write_gz("p.csv.gz", text);
  ImuLogReader reader(path, SensorProfile::canonical());
  EXPECT_EQ(reader.bytes_total(), fs::file_size(path));
  ImuSample s;
  std::uint64_t last = 0;
  while (reader.next(s)) {
    ASSERT_GE(reader.bytes_consumed(), last);
    last = reader.bytes_consumed();
  }
  EXPECT_EQ(reader.bytes_consumed(), reader.bytes_total());

  const std::string plain = write("p.csv", text);
  ImuLogReader plain_reader(plain, SensorProfile::canonical());
  ASSERT_TRUE(plain_reader.next(s));
  EXPECT_EQ(plain_reader.bytes_consumed(), text.find("\n1,") + 1);  // header and one row
}

TEST_F(ImuLogReaderTest, TruncatedGzipIsAnInputError) {
  std::string text = "t,gx,gy,gz,ax,ay,az\n";
  for (int i = 0; i < 20000; ++i) text += std::to_string(i) + ",0.1,0.2,0.3,1,2," + std::to_string(i * 7) + "\n";
  const std::string full = write_gz("full.csv.gz", text);
  std::ifstream in(full, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string path = write("cut.csv.gz", bytes.substr(0, bytes.size() / 2));
  const std::string e = error_of(path);
  EXPECT_CONTAINS(e, path + ":");
  EXPECT_CONTAINS(e, "gzip data is truncated or corrupt");
}

TEST_F(ImuLogReaderTest, NumbersAreBitIdenticalToFromChars) {
  // The reader's fast decimal path must agree with std::from_chars to the last bit.
  std::vector<std::string> cells = {"0",     "-0",    "-0.0",  "1",     "1.",     ".5",     "-.25",
                                    "1e22",  "1e23",  "1e-22", "1e-23", "2.5E+3", "7e0",    "123456789012345678",
                                    "9007199254740992", "9007199254740993", "3.14159265358979323846",
                                    "4.9e-324", "1.7976931348623157e308", "0.000000000000000000001234"};
  std::uint64_t state = 12345;
  auto random = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  char text[64];
  for (int i = 0; i < 4000; ++i) {
    const double x = (random() - 0.5) * std::pow(10.0, std::floor(random() * 16 - 8));
    const char* formats[] = {"%.17g", "%.6f", "%.9g", "%e", "%.3f", "%.15g"};
    std::snprintf(text, sizeof text, formats[i % 6], x);
    cells.emplace_back(text);
  }
  std::string csv = "t,gx,gy,gz,ax,ay,az\n";
  for (const auto& c : cells) csv += "0," + c + ",0,0,0,0,9.8\n";
  const auto samples = read_all(write("n.csv", csv));
  ASSERT_EQ(samples.size(), cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::string& c = cells[i];
    double expected = 0;
    const char* first = c.data() + (c[0] == '+');
    std::from_chars(first, c.data() + c.size(), expected);
    // The axes product 1*x + 0*y + 0*z is exact but turns -0 into +0.
    if (expected == 0.0) ASSERT_EQ(samples[i].gyro.x(), 0.0) << c;
    else ASSERT_EQ(std::bit_cast<std::uint64_t>(samples[i].gyro.x()), std::bit_cast<std::uint64_t>(expected))
        << c << " read as " << samples[i].gyro.x();
  }
}

TEST_F(ImuLogReaderTest, EmptyFile) {
  const std::string path = write("empty.csv", "");
  try {
    ImuLogReader reader(path, SensorProfile::canonical());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), at(path, 1) + "empty file");
    EXPECT_EQ(e.line(), 1u);
  }
  EXPECT_CONTAINS(error_of(write("blank.csv", "\n \r\n\n")), "blank.csv:1: empty file");
  EXPECT_CONTAINS(error_of(write_gz("empty.csv.gz", "")), "empty.csv.gz:1: empty file");
  EXPECT_CONTAINS(error_of(write("empty.txt", ""), SensorProfile::load(kSensors + "openshoe.yaml")),
                  "empty.txt:1: empty file");
}

TEST_F(ImuLogReaderTest, HeaderOnly) {
  const std::string path = write("h.csv", "t,gx,gy,gz,ax,ay,az\n");
  EXPECT_CONTAINS(error_of(path), at(path, 1) + "no data rows");
}

TEST_F(ImuLogReaderTest, MissingFile) {
  const std::string path = (dir_ / "nope.csv").string();
  try {
    ImuLogReader reader(path, SensorProfile::canonical());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot open", 0), 0u) << e.what();
    EXPECT_EQ(e.line(), 0u);
  }
  EXPECT_CONTAINS(error_of(dir_.string()), "is a directory");
}

TEST_F(ImuLogReaderTest, HeaderMissingColumns) {
  const std::string path = write("h.csv", "t,gx,gy,ax,ay\n0,0,0,0,0\n");
  const std::string e = error_of(path);
  EXPECT_CONTAINS(e, at(path, 1) + "header lacks required columns 'gz', 'az'");
  // Header problems are never skipped.
  EXPECT_CONTAINS(error_of(path, SensorProfile::canonical(), {.skip_bad_rows = true}), at(path, 1));
  // A headerless file read as canonical: the message says what probably happened.
  const std::string data = write("d.csv", "0,1,2,3,4,5,6\n");
  EXPECT_CONTAINS(error_of(data), "looks like data");
}

TEST_F(ImuLogReaderTest, RowWithTooFewFields) {
  const std::string path = write("few.csv", "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,9.8\n0.01,0,0,0,0\n");
  const std::string e = error_of(path);
  EXPECT_CONTAINS(e, at(path, 3) + "row has 5 fields, expected at least 7");
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST_F(ImuLogReaderTest, NonNumericCell) {
  const std::string path = write("nn.csv", "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,9.8\n\n0.01,0,0,0,0,abc,9.8\n");
  EXPECT_CONTAINS(error_of(path), at(path, 4) + "column 'ay': not a number: 'abc'");
  const std::string trailing = write("nn2.csv", "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,1.5x,9.8\n");
  EXPECT_CONTAINS(error_of(trailing), at(trailing, 2) + "column 'ay': not a number: '1.5x'");
  const std::string empty = write("nn3.csv", "t,gx,gy,gz,ax,ay,az\n0,0,,0,0,0,9.8\n");
  EXPECT_CONTAINS(error_of(empty), at(empty, 2) + "column 'gy': empty cell");
}

TEST_F(ImuLogReaderTest, NanAndInfCells) {
  const std::string nan = write("nan.csv", "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,9.8\n0.01,0,NaN,0,0,0,9.8\n");
  EXPECT_CONTAINS(error_of(nan), at(nan, 3) + "column 'gy': not a finite number: 'NaN'");
  const std::string inf = write("inf.csv", "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,-inf,9.8\n");
  EXPECT_CONTAINS(error_of(inf), at(inf, 2) + "column 'ay': not a finite number: '-inf'");
  const std::string huge = write("huge.csv", "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,1e999,9.8\n");
  EXPECT_CONTAINS(error_of(huge), at(huge, 2) + "column 'ay': not a finite number");
}

TEST_F(ImuLogReaderTest, TruncatedLastLine) {
  const std::string few = write("t1.csv", "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,9.8\n0.01,0.1,0.2");
  EXPECT_CONTAINS(error_of(few), at(few, 3) + "truncated last line");
  const std::string cut = write("t2.csv", "t,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,9.8\n0.01,0.1,0.2,0.3,1,2,9.8e");
  EXPECT_CONTAINS(error_of(cut), at(cut, 3) + "truncated last line (no newline at end of file): column 'az'");
  // Cut inside the extra columns the profile ignores: still short of the header's width.
  const std::string extra = write("t3.csv", "t,gx,gy,gz,ax,ay,az,temp,id\n0,0,0,0,0,0,9.8,20,1\n1,0,0,0,0,0,9.8,2");
  EXPECT_CONTAINS(error_of(extra), at(extra, 3) + "truncated last line (no newline at end of file): 8 of 9 fields");
}

TEST_F(ImuLogReaderTest, SkipModeCountsBadRows) {
  const std::string path = write("skip.csv",
                                 "t,gx,gy,gz,ax,ay,az\n"
                                 "0,0,0,0,0,0,9.8\n"
                                 "0.01,0,0,0,0\n"          // too few fields
                                 "0.02,0,x,0,0,0,9.8\n"    // non-numeric
                                 "0.03,0,0,0,0,0,9.8\n"
                                 "0.04,nan,0,0,0,0,9.8\n"  // NaN
                                 "0.05,0,0,0,0,0,9.8\n"
                                 "0.06,0,0");              // truncated
  ImuLogReader reader(path, SensorProfile::canonical(), {.skip_bad_rows = true});
  ImuSample s;
  std::vector<double> times;
  std::vector<std::size_t> lines;
  while (reader.next(s)) {
    times.push_back(s.t);
    lines.push_back(reader.line());
  }
  EXPECT_EQ(times, (std::vector<double>{0.0, 0.03, 0.05}));
  EXPECT_EQ(lines, (std::vector<std::size_t>{2, 5, 7}));
  EXPECT_EQ(reader.stats().rows_read, 3u);
  EXPECT_EQ(reader.stats().rows_skipped, 4u);
  EXPECT_CONTAINS(reader.stats().first_skip_reason, at(path, 3) + "row has 5 fields");
  // Without skipping, the first bad row throws.
  EXPECT_CONTAINS(error_of(path), at(path, 3));
}

TEST_F(ImuLogReaderTest, RateTimeCountsSkippedRows) {
  SensorProfile p = SensorProfile::load(kSensors + "openshoe.yaml");
  const std::string path = write("r.txt", "0,0,9.8,0,0,0\n0,0,bad,0,0,0\n\n0,0,9.8,0,0,0\n");
  const auto samples = read_all(path, p, {.skip_bad_rows = true});
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[0].t, 0.0);
  EXPECT_EQ(samples[1].t, 2.0 / 820.0);  // the bad row keeps its slot; blank lines do not
}

TEST_F(ImuLogReaderTest, ProfileUnitsAxesDelimiterAndIndices) {
  SensorProfile p;
  p.name = "test";
  p.has_header = false;
  p.delimiter = ';';
  p.time = SensorProfile::Column{"", 6};
  p.time_to_s = 1e-3;
  for (int i = 0; i < 3; ++i) {
    p.accel[i].index = i;
    p.gyro[i].index = 3 + i;
  }
  p.gyro_to_rad_s = std::numbers::pi / 180.0;
  p.accel_to_m_s2 = 9.80665;
  p.axes_to_flu << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  const auto samples = read_all(write("p.txt", "0.5;0.25;-1;90;0;-180;1500\n"), p);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_DOUBLE_EQ(samples[0].t, 1.5);
  EXPECT_TRUE(samples[0].accel.isApprox(Eigen::Vector3d(0.5, -0.25, 1) * 9.80665));
  EXPECT_TRUE(samples[0].gyro.isApprox(Eigen::Vector3d(std::numbers::pi / 2, 0, std::numbers::pi)));
}

TEST_F(ImuLogReaderTest, SuffixNamesAndAmbiguity) {
  SensorProfile p = SensorProfile::load(kSensors + "lord-3dm-gx5-25.yaml");
  const std::string two = write("two.csv",
                                "Time,a:scaledAccelX,a:scaledAccelY,a:scaledAccelZ,a:scaledGyroX,a:scaledGyroY,"
                                "a:scaledGyroZ,a:scaledMagX,a:scaledMagY,a:scaledMagZ,b:scaledAccelX\n0,0,0,-1,0,0,0,0,0,0,0\n");
  EXPECT_CONTAINS(error_of(two, p), at(two, 1) + "column name 'scaledAccelX' is ambiguous");
  // "xscaledAccelX" does not end in ":scaledAccelX".
  const std::string near = write("near.csv",
                                 "Time,xscaledAccelX,a:scaledAccelY,a:scaledAccelZ,a:scaledGyroX,a:scaledGyroY,"
                                 "a:scaledGyroZ,a:scaledMagX,a:scaledMagY,a:scaledMagZ\n0,0,0,-1,0,0,0,0,0,0\n");
  EXPECT_CONTAINS(error_of(near, p), at(near, 1) + "header lacks required column 'scaledAccelX'");
}

TEST_F(ImuLogReaderTest, OverlongLineIsAnError) {
  const std::string path = write("long.csv", "t,gx,gy,gz,ax,ay,az\n" + std::string(3u << 20, '1') + "\n");
  EXPECT_CONTAINS(error_of(path), at(path, 2) + "line is longer than");
}

TEST(ImuLogReaderData, LordFirstRowInFlu) {
  const std::string path = kData + "/lord-3dm-gx5-25/SensorConnectData_31.csv.gz";
  ImuLogReader reader(path, SensorProfile::load(kSensors + "lord-3dm-gx5-25.yaml"));
  EXPECT_TRUE(reader.has_mag());
  ImuSample s;
  ASSERT_TRUE(reader.next(s));
  const double g = 9.80665;
  EXPECT_EQ(s.t, 0.0);
  EXPECT_TRUE(s.accel.isApprox(Eigen::Vector3d(0.580411494, -0.159624532, 0.801277399) * g, 1e-12)) << s.accel;
  EXPECT_NEAR(s.accel.norm(), 9.8, 0.15);
  EXPECT_GT(s.accel.z(), 0.0);  // up at rest
  EXPECT_TRUE(s.gyro.isApprox(Eigen::Vector3d(0.003722398, 0.002670883, -0.0052455), 1e-12)) << s.gyro;
  EXPECT_TRUE(s.mag.isApprox(Eigen::Vector3d(-10.8724631, -22.5793049, -35.4697555), 1e-12)) << s.mag;
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(s.t, 0.00499712);
  std::size_t rows = 2;
  while (reader.next(s)) ++rows;
  EXPECT_EQ(rows, 8549u);
  EXPECT_EQ(reader.stats().rows_skipped, 0u);
}

TEST(ImuLogReaderData, XioAtRestAndDegreesPerSecond) {
  const SensorProfile p = SensorProfile::load(kSensors + "xio-ngimu.yaml");
  for (const char* file : {"long_walk.csv.gz", "short_walk.csv.gz"}) {
    ImuLogReader reader(kData + "/xio-ngimu/" + file, p);
    EXPECT_FALSE(reader.has_mag());
    ImuSample s;
    for (int i = 0; i < 10; ++i) {
      ASSERT_TRUE(reader.next(s));
      EXPECT_GT(s.accel.norm(), 9.6) << file << " row " << i;
      EXPECT_LT(s.accel.norm(), 9.9) << file << " row " << i;
      EXPECT_GT(s.accel.z(), 0.8 * 9.80665) << file;
      EXPECT_LT(s.gyro.norm(), 0.05) << file;  // rad/s: a few deg/s at most
    }
    while (reader.next(s)) {
    }
    EXPECT_EQ(reader.stats().rows_skipped, 0u);
    EXPECT_GT(reader.stats().rows_read, 10000u);
  }
  ImuLogReader reader(kData + "/xio-ngimu/long_walk.csv.gz", p);
  ImuSample s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_DOUBLE_EQ(s.gyro.x(), 0.2509459 * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(s.accel.z(), 0.8569804 * 9.80665);
}

TEST(ImuLogReaderData, OpenShoeRateTimesAndGravityUp) {
  ImuLogReader reader(kData + "/openshoe-820hz/OpenShoeDataSet.txt.gz",
                      SensorProfile::load(kSensors + "openshoe.yaml"));
  EXPECT_FALSE(reader.has_mag());
  ImuSample s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(s.t, 0.0);
  EXPECT_EQ(s.accel, Eigen::Vector3d(0.19594386, -0.42454505, 9.86250782));
  EXPECT_EQ(s.gyro, Eigen::Vector3d(-0.00349064, -0.01745320, -0.02443448));
  std::size_t k = 1;
  while (reader.next(s)) {
    ASSERT_EQ(s.t, static_cast<double>(k) / 820.0) << k;
    ++k;
  }
  EXPECT_EQ(k, 51055u);
  EXPECT_EQ(reader.line(), 51055u);
}

}  // namespace
}  // namespace pdrnav

namespace pdrnav {
namespace {

// Issue 10: block_size lets a fuzz harness force refills; a line split across any block
// boundary must parse exactly as when it sits inside one block.
TEST_F(ImuLogReaderTest, EveryBlockSizeReadsTheSameSamples) {
  const std::string gz = kData + "/lord-3dm-gx5-25/SensorConnectData_31.csv.gz";
  const SensorProfile lord = SensorProfile::load(kSensors + "lord-3dm-gx5-25.yaml");
  const auto reference = read_all(gz, lord);
  ASSERT_GT(reference.size(), 1000u);
  // The same log uncompressed, so plain reads are split too (not only the inflated output).
  std::string text;
  {
    gzFile in = gzopen(gz.c_str(), "rb");
    ASSERT_NE(in, nullptr);
    char chunk[65536];
    for (int n; (n = gzread(in, chunk, sizeof chunk)) > 0;) text.append(chunk, std::size_t(n));
    gzclose(in);
  }
  const std::string plain = write("lord31.csv", text);
  for (const std::size_t block : {std::size_t(1), std::size_t(7), std::size_t(4096)}) {
    SCOPED_TRACE("block_size " + std::to_string(block));
    ImuLogReaderOptions options;
    options.block_size = block;
    expect_same(reference, read_all(gz, lord, options));
    expect_same(reference, read_all(plain, lord, options));
  }
  // A BOM, CRLF and a last line without "\n", one byte at a time.
  std::string crlf = "\xEF\xBB\xBF" + kCanonical;
  for (std::size_t i = 0; (i = crlf.find('\n', i)) != std::string::npos; i += 2) crlf.insert(i, "\r");
  crlf.pop_back();
  ImuLogReaderOptions tiny;
  tiny.block_size = 1;
  expect_same(read_all(write("c.csv", kCanonical)), read_all(write("crlf.csv", crlf), SensorProfile::canonical(), tiny));
  expect_same(read_all(write("c.csv", kCanonical)), read_all(write_gz("crlf.csv.gz", crlf), SensorProfile::canonical(), tiny));
  // The line limit does not depend on the block size.
  tiny.block_size = 7;
  const std::string path = write("long.csv", "t,gx,gy,gz,ax,ay,az\n" + std::string(3u << 20, '1') + "\n");
  EXPECT_CONTAINS(error_of(path, SensorProfile::canonical(), tiny), at(path, 2) + "line is longer than");
  tiny.block_size = 0;  // taken as 1
  EXPECT_EQ(read_all(write("c0.csv", kCanonical), SensorProfile::canonical(), tiny).size(), 3u);
}

TEST_F(ImuLogReaderTest, ConcatenatedGzipMembersAreOneLog) {
  // `cat a.gz b.gz` is valid gzip (gzip -d reads both): the second member's rows must not be lost.
  const std::string first = kCanonical.substr(0, kCanonical.find("0.005"));
  const std::string second = kCanonical.substr(first.size());
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string both = bytes(write_gz("a.gz", first)) + bytes(write_gz("b.gz", second));
  const std::string path = write("both.csv.gz", both);
  const auto expected = read_all(write("all.csv", kCanonical));
  for (const std::size_t block : {std::size_t(1), std::size_t(3), std::size_t(1) << 20}) {
    ImuLogReaderOptions options;
    options.block_size = block;
    expect_same(expected, read_all(path, SensorProfile::canonical(), options));
  }
}

TEST_F(ImuLogReaderTest, DataAfterTheGzipStreamIsAnInputError) {
  // zlib's gzread stops at the first non-gzip byte after a member and reports a clean end:
  // a log with a corrupted tail (or two files glued together) would lose rows silently.
  std::ifstream in(write_gz("ok.csv.gz", kCanonical), std::ios::binary);
  const std::string gz((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string& tail : {std::string("0.015,1,2,3,4,5,6\n"), std::string("\x1f"), std::string(1, '\0')}) {
    const std::string path = write("tail.csv.gz", gz + tail);
    for (const std::size_t block : {std::size_t(1), std::size_t(1) << 20}) {
      ImuLogReaderOptions options;
      options.block_size = block;
      const std::string e = error_of(path, SensorProfile::canonical(), options);
      EXPECT_EQ(e.rfind(path + ": ", 0), 0u) << e;
      EXPECT_CONTAINS(e, "unexpected data after the gzip stream at byte " + std::to_string(gz.size()));
    }
  }
}

}  // namespace
}  // namespace pdrnav

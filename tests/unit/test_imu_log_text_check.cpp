// A binary file given as an IMU log gets "FILE: not a CSV text file (...)", not a header or
// column error: real binaries (a PNG made here, /bin/true, random bytes, gzip of a binary),
// UTF-16 and Latin-1 text; and text stays text (UTF-8 in the header, a BOM, tabs).
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "input_error_expectations.hpp"
#include "pdrnav/io/imu_log_reader.hpp"
#include "pdrnav/io/text_content.hpp"
#include "png_image.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav {
namespace {

namespace fs = std::filesystem;

const std::string kCanonical =
    "t,gx,gy,gz,ax,ay,az\n"
    "0,0.1,0.2,0.3,1,2,9.5\n"
    "0.005,-0.1,-0.2,-0.3,1.5,2.5,9.75\n";

class ImuLogTextCheck : public testing::ScratchDirTest {
 protected:
  std::string gzip(const std::string& name, const std::string& content) const {
    const std::string path = (dir_ / name).string();
    gzFile gz = gzopen(path.c_str(), "wb");
    gzwrite(gz, content.data(), static_cast<unsigned>(content.size()));
    gzclose(gz);
    return path;
  }
  static std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  // Expects the one-line InputError for the whole file, with every block size alike.
  static void expect_not_text(const std::string& path, const std::string& why) {
    for (const std::size_t block : {std::size_t(1), std::size_t(7), std::size_t(1) << 20}) {
      ImuLogReaderOptions options;
      options.block_size = block;
      testing::expect_input_error([&] { ImuLogReader reader(path, SensorProfile::canonical(), options); }, path, 0,
                                  "not a CSV text file (" + why + ")");
    }
  }
};

TEST_F(ImuLogTextCheck, APngImageIsNamed) {
  expect_not_text(write("walk.csv", testing::png_image()), "PNG image");
}

TEST_F(ImuLogTextCheck, AnExecutableIsNamedAndItsGzipToo) {
  const std::string exe = (dir_ / "true.csv").string();
  fs::copy_file("/bin/true", exe);
  expect_not_text(exe, "ELF executable or library");
  expect_not_text(gzip("true.csv.gz", file_bytes("/bin/true")), "gzip-compressed content: ELF executable or library");
}

TEST_F(ImuLogTextCheck, RandomBytesAreNotText) {
  std::mt19937 rng(12);
  std::string bytes(10000, '\0');
  for (char& c : bytes) c = static_cast<char>(rng() & 0xFF);
  bytes[0] = 't';  // no known magic: the first NUL, control or non-UTF-8 byte says it
  const std::string why = why_not_text(bytes, true);
  ASSERT_FALSE(why.empty());
  expect_not_text(write("random.csv", bytes), why);
  expect_not_text(gzip("random.csv.gz", bytes), "gzip-compressed content: " + why);
}

TEST_F(ImuLogTextCheck, TheOffendingByteAndItsOffsetAreGiven) {
  expect_not_text(write("nul.csv", kCanonical + std::string("0.01,0,0\0,0,0,0,9.8\n", 21)), "NUL byte at offset 84");
  expect_not_text(write("ctl.csv", "t,gx,gy,gz,ax,ay,az\x01\n"), "control byte 0x01 at offset 19");
  // Many bytes that are not UTF-8: the first is named.
  expect_not_text(write("latin1.csv", "t (s),gx (\xB0/s)\xB0\xB0\xB0\xB0\n"),
                  "byte 0xb0 at offset 10 and 4 more are not UTF-8 (binary data, or text in another encoding: convert "
                  "it to UTF-8)");
  expect_not_text(write("utf16.csv", std::string("\xFF\xFEt\0,\0g\0", 8)), "UTF-16 text: convert it to UTF-8");
  expect_not_text(write("walk.csv.xz", std::string("\xFD" "7zXZ\0\0\x04", 8)),
                  "xz-compressed: only gzip is read, unpack it with xz -d");
}

TEST_F(ImuLogTextCheck, AFewLatin1BytesAreStillText) {
  // A Windows export with a Latin-1 degree sign in its header: the columns are fine.
  EXPECT_EQ(why_not_text("t (s),gx (\xB0/s),gy (\xB0/s),gz (\xB0/s),ax,ay,az\n0,0,0,0,0,0,9.8\n", true), "");
}

TEST_F(ImuLogTextCheck, TextStaysText) {
  // UTF-8 names, a BOM, tabs and CRLF are all CSV text.
  const std::string text = "\xEF\xBB\xBFt,gx,gy,gz,ax,ay,az,note \xC2\xB0/s \xE2\x86\x92\r\n0,0,0,0,0,0,9.8,\tok\r\n";
  EXPECT_EQ(why_not_text(text, true), "");
  ImuLogReader reader(write("utf8.csv", text), SensorProfile::canonical());
  ImuSample s;
  EXPECT_TRUE(reader.next(s));
  // A UTF-8 sequence cut by the check's window is not held against the file...
  EXPECT_EQ(why_not_text("abc\xE2\x86", false), "");
  // ...and at the end of the content it is one foreign byte: a few are text, many are not.
  EXPECT_EQ(why_not_text("abc\xE2\x86", true), "");
  EXPECT_NE(why_not_text("a\xE2\x86 b\xE2\x86 c\xE2\x86 d\xE2\x86 e\xE2\x86", true), "");
}

TEST_F(ImuLogTextCheck, OnlyTheFirst4KiBAreJudged) {
  // Beyond them a bad byte is a bad cell, reported with its line as before.
  std::string log = kCanonical;
  while (log.size() < kTextCheckBytes + 100) log += "0.01,0,0,0,0,0,9.8\n";
  const std::string path = write("late.csv", log + "0.02,0,\x01,0,0,0,9.8\n");
  testing::expect_input_error(
      [&] {
        ImuLogReader reader(path, SensorProfile::canonical());
        ImuSample s;
        while (reader.next(s)) {
        }
      },
      path, static_cast<std::size_t>(std::count(log.begin(), log.end(), '\n') + 1), "column 'gy': not a number: '\\x01'");
}

}  // namespace
}  // namespace pdrnav

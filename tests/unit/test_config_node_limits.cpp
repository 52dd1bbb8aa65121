// ConfigNode on hostile input (issue 10): integers exact over the whole 64-bit range, a file
// that is not a regular file or is too large refused before parsing, file bytes escaped.
#include <gtest/gtest.h>

#include "config_errors.hpp"
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <future>
#include <limits>
#include <string>

#include "pdrnav/common/error.hpp"
#include "pdrnav/config/config_node.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav {
namespace {

using testing::config_error;

TEST(ConfigNodeIntegers, ExactOverTheFullSignedRange) {
  const ConfigNode n = ConfigNode::parse("max: 9223372036854775807\nmin: -9223372036854775808\n"
                                         "near: 9007199254740993\nplus: +42\nfloat_form: 4.27e+02\nzero: -0\n",
                                         "c.yaml");
  // Through a double, 2^63 - 1 became 2^63 (and the cast back was undefined).
  EXPECT_EQ(n.integer("max", 0), std::numeric_limits<long>::max());
  EXPECT_EQ(n.integer("min", 0), std::numeric_limits<long>::min());
  EXPECT_EQ(n.integer("near", 0), 9007199254740993L);  // 2^53 + 1: not a double
  EXPECT_EQ(n.integer("plus", 0), 42);
  EXPECT_EQ(n.integer("float_form", 0), 427);
  EXPECT_EQ(n.integer("zero", 7), 0);
}

TEST(ConfigNodeIntegers, ExactOverTheFullUnsignedRange) {
  const ConfigNode n = ConfigNode::parse("seed: 18446744073709551615\nsmall: 3\nneg_zero: -0\n", "c.yaml");
  EXPECT_EQ(n.unsigned_integer("seed", 0), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(n.unsigned_integer("small", 0), 3u);
  EXPECT_EQ(n.unsigned_integer("neg_zero", 1), 0u);
  EXPECT_EQ(n.unsigned_integer("absent", 9), 9u);
}

TEST(ConfigNodeIntegers, OutOfRangeIsAFileLineKeyError) {
  const ConfigNode n = ConfigNode::parse("a:\n  big: 9223372036854775808\n  small: -9223372036854775809\n"
                                         "  neg: -1\n  huge: 18446744073709551616\n  e: 1e300\n  half: 0.5\n"
                                         "  bounded: 11\n",
                                         "c.yaml");
  const ConfigNode a = n.child("a");
  EXPECT_EQ(config_error([&] { a.integer("big", 0); }),
            "c.yaml:2: a.big: value 9223372036854775808 out of range: must be a 64-bit integer");
  EXPECT_EQ(config_error([&] { a.integer("small", 0); }),
            "c.yaml:3: a.small: value -9223372036854775809 out of range: must be a 64-bit integer");
  EXPECT_EQ(config_error([&] { a.unsigned_integer("neg", 0); }),
            "c.yaml:4: a.neg: value -1 out of range: must be a 64-bit unsigned integer");
  EXPECT_EQ(config_error([&] { a.unsigned_integer("huge", 0); }),
            "c.yaml:5: a.huge: value 18446744073709551616 out of range: must be a 64-bit unsigned integer");
  EXPECT_EQ(config_error([&] { a.integer("e", 0); }),
            "c.yaml:6: a.e: whole number 1e300 is too large to be exact: write it in digits");
  EXPECT_EQ(config_error([&] { a.integer("half", 0); }), "c.yaml:7: a.half: expected a whole number, got 0.5");
  EXPECT_EQ(config_error([&] { a.integer("bounded", 0, 0, 10); }),
            "c.yaml:8: a.bounded: value 11 out of range: must be in [0, 10]");
  EXPECT_EQ(config_error([&] { a.unsigned_integer("bounded", 0, 12); }),
            "c.yaml:8: a.bounded: value 11 out of range: must be >= 12");
}

// YAML allows a list or a mapping as a key; reading the keys of such a mapping let yaml-cpp's
// TypedBadConversion escape every documented error type (a fuzz finding).
TEST(ConfigNodeText, AKeyThatIsNotPlainTextIsAConfigError) {
  const ConfigNode root = ConfigNode::parse("name: x\n[0, 1, 2]: Time\n", "p.yaml");
  try {
    root.keys();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("p.yaml:2: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("a key must be plain text"), std::string::npos) << e.what();
  }
  EXPECT_THROW(root.reject_unknown_keys(), ConfigError);
}

TEST(ConfigNodeText, FileBytesInMessagesAreEscaped) {
  const ConfigNode n = ConfigNode::parse("flag: \"y\\e[31mes\"\nnum: \"1\\x07\"\n\"k\\e]0;x\": 1\n", "c.yaml");
  const std::string b = config_error([&] { n.boolean("flag", false); });
  EXPECT_EQ(b, "c.yaml:1: flag: expected true or false, got 'y\\x1b[31mes'");
  const std::string x = config_error([&] { n.number("num", 0.0); });
  EXPECT_EQ(x, "c.yaml:2: num: expected a number, got '1\\x07'");
  const std::string k = config_error([&] { n.reject_unknown_keys(); });
  EXPECT_EQ(k.find('\x1b'), std::string::npos) << k;
  EXPECT_NE(k.find("k\\x1b]0;x: unknown key"), std::string::npos) << k;
}

class ConfigNodeFile : public pdrnav::testing::ScratchDirTest {};

TEST_F(ConfigNodeFile, AFifoIsRefusedWithoutBlocking) {
  const std::string fifo = (dir_ / "config.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opening a FIFO for reading blocks until a writer comes: run it aside, with a deadline.
  auto result = std::async(std::launch::async, [&] { return config_error([&] { ConfigNode::load_file(fifo); }); });
  if (result.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    ::close(::open(fifo.c_str(), O_WRONLY | O_NONBLOCK));  // a writer comes and goes: the reader sees EOF
    FAIL() << "load_file blocked on a FIFO";
  }
  EXPECT_EQ(result.get(), fifo + ": cannot open configuration file: not a regular file");
  EXPECT_EQ(config_error([&] { ConfigNode::load_file(dir_.string()); }),
            dir_.string() + ": cannot open configuration file: is a directory");
}

TEST_F(ConfigNodeFile, ATooLargeFileIsRefusedBeforeParsing) {
  std::string text = "a: 1\n# " + std::string(ConfigNode::kMaxFileBytes, 'x') + "\n";
  const std::string big = write("big.yaml", text);
  EXPECT_EQ(config_error([&] { ConfigNode::load_file(big); }),
            big + ": configuration file is larger than 4 MiB; refused before parsing");
  text.resize(ConfigNode::kMaxFileBytes - 1);
  text += "\n";
  const std::string fits = write("fits.yaml", text);
  EXPECT_EQ(ConfigNode::load_file(fits).integer("a", 0), 1);
}

}  // namespace
}  // namespace pdrnav

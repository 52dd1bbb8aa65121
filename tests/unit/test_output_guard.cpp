// OutputGuard: an output that is the same file as an input, or as another output, is refused
// whatever its spelling (relative, "..", hard link, symlink), before anything is written.
#include "pdrnav/io/output_guard.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include "pdrnav/common/error.hpp"
#include "scratch_dir_test.hpp"

namespace pdrnav {
namespace {

namespace fs = std::filesystem;

class OutputGuardTest : public testing::ScratchDirTest {};

TEST_F(OutputGuardTest, DistinctFilesPass) {
  const auto in = write("walk.csv", "t\n");
  EXPECT_NO_THROW(OutputGuard().input("--input", in).output("--output", (dir_ / "track.csv").string()).check());
  // Not given and stdout are not files to compare.
  EXPECT_NO_THROW(OutputGuard().input("--input", in).input("--config", "").output("--output", "-").output("--aid-log", "").check());
}

TEST_F(OutputGuardTest, SameFileUnderAnotherSpellingIsRefused) {
  const auto in = write("walk.csv.gz", "data");
  const std::string other = (dir_ / "sub" / ".." / "walk.csv.gz").string();
  fs::create_directories(dir_ / "sub");
  try {
    OutputGuard().input("--input", in).output("--output", other).check();
    FAIL() << "not refused";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), other + ": --output is the same file as --input (" + in + "): refusing to overwrite it");
  }
}

TEST_F(OutputGuardTest, HardLinksAndSymlinksAreTheSameFile) {
  const auto in = write("walk.csv", "data");
  fs::create_hard_link(in, dir_ / "hard.csv");
  fs::create_symlink(in, dir_ / "soft.csv");
  EXPECT_THROW(OutputGuard().input("--input", in).output("--output", (dir_ / "hard.csv").string()).check(), InputError);
  EXPECT_THROW(OutputGuard().input("--config", in).output("--output", (dir_ / "soft.csv").string()).check(), InputError);
}

TEST_F(OutputGuardTest, TwoOutputsOnOneFileAreRefusedEvenBeforeItExists) {
  const std::string a = (dir_ / "track.csv").string();
  const std::string b = (dir_ / "sub" / ".." / "track.csv").string();
  fs::create_directories(dir_ / "sub");
  EXPECT_THROW(OutputGuard().output("--output", a).output("--aid-log", b).check(), InputError);
  EXPECT_THROW(OutputGuard().output("--output", "-").output("--aid-log", "-").check(), InputError);
  EXPECT_FALSE(fs::exists(a));  // nothing was created by the check
}

}  // namespace
}  // namespace pdrnav

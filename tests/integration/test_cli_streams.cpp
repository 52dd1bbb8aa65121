// Pipes and streams (issue 12): `--input -` and FIFOs give the file's track byte for byte,
// gzip included; track rows reach a pipe, a FIFO or a file at their footfall while the input
// is still open; a sample index as the clock (time_unit: samples); an accelerometer range
// on a walk clipped at 4 g; binary files refused as not CSV text.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "png_image.hpp"
#include "scratch_dir_test.hpp"

namespace {

namespace fs = std::filesystem;
using pdrnav::testing::CliRun;
using pdrnav::testing::run_cli_shell;
using pdrnav::testing::json_number;

const std::string kCli = PDRNAV_CLI;
const std::string kConfig = std::string(PDRNAV_CONFIG_DIR) + "/pdr-only.yaml";
const std::string kLordProfile = std::string(PDRNAV_CONFIG_DIR) + "/sensors/lord-3dm-gx5-25.yaml";
const std::string kLord = std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_";
const std::string kWalk32 = kLord + "32.csv.gz";

std::string q(const std::string& s) { return "'" + s + "'"; }

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::size_t newlines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

class CliStreams : public pdrnav::testing::ScratchDirTest {
 protected:
  // A shell command line, stderr merged, killed after 120 s so that a blocked pipe fails the
  // test instead of hanging it.
  static CliRun shell(const std::string& command) { return run_cli_shell("timeout -s KILL 120 sh -c " + q(command) + " 2>&1"); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string run_args(const std::string& input, const std::string& output, const std::string& sensor = "lord-3dm-gx5-25") {
    return q(kCli) + " run --config " + q(kConfig) + (sensor.empty() ? "" : " --sensor " + sensor) + " --input " + input +
           " --output " + output + " --no-progress --json";
  }
  // Walk 32 as canonical CSV (pdrnav convert), up to `seconds` of it.
  std::string canonical_walk(const std::string& name, double seconds = 1e9) const {
    const std::string full = path("walk32-canonical.csv");
    if (!fs::exists(full)) {
      const CliRun c = shell(q(kCli) + " convert --input " + q(kWalk32) + " --sensor lord-3dm-gx5-25 --output " + q(full));
      EXPECT_EQ(c.status, 0) << c.output;
    }
    std::ifstream in(full);
    std::ofstream out(path(name));
    std::string line;
    std::getline(in, line);
    out << line << '\n';
    while (std::getline(in, line) && std::stod(line) < seconds) out << line << '\n';
    return path(name);
  }
};

// ---- --input - and FIFOs ------------------------------------------------------------------

TEST_F(CliStreams, StdinAndAFifoGiveTheFilesTrackByteForByte) {
  const CliRun file = shell(run_args(q(kWalk32), q(path("file.csv"))));
  ASSERT_EQ(file.status, 0) << file.output;
  const std::string track = file_bytes(path("file.csv"));
  ASSERT_GT(newlines(track), 50u);

  const CliRun gz = shell("cat " + q(kWalk32) + " | " + run_args("-", q(path("gz.csv"))));
  ASSERT_EQ(gz.status, 0) << gz.output;
  EXPECT_EQ(file_bytes(path("gz.csv")), track);
  EXPECT_EQ(json_number(gz.output, "samples"), json_number(file.output, "samples"));

  const CliRun plain = shell("gunzip -c " + q(kWalk32) + " | " + run_args("-", q(path("plain.csv"))));
  ASSERT_EQ(plain.status, 0) << plain.output;
  EXPECT_EQ(file_bytes(path("plain.csv")), track);

  for (const bool compressed : {true, false}) {
    const std::string fifo = path(compressed ? "in-gz.fifo" : "in.fifo");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string out = path(compressed ? "fifo-gz.csv" : "fifo.csv");
    const CliRun f = shell("timeout 60 " + std::string(compressed ? "cat " : "gunzip -c ") + q(kWalk32) + " > " + q(fifo) +
                           " & " + run_args(q(fifo), q(out)) + "; wait");
    ASSERT_EQ(f.status, 0) << f.output;
    EXPECT_EQ(file_bytes(out), track) << (compressed ? "gzip" : "plain") << " through a FIFO";
  }
}

TEST_F(CliStreams, ErrorsOnStdinNameStdin) {
  const CliRun r = shell("printf 't,gx\\n0,1\\n' | " + run_args("-", q(path("t.csv")), ""));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_EQ(lines_of(r.output).size(), 1u) << r.output;
  EXPECT_EQ(r.output.rfind("pdrnav: error: stdin:1: header lacks required columns", 0), 0u) << r.output;
  // A stream cannot be read twice: bench replays the log after a whole run.
  const CliRun bench = shell("cat " + q(kWalk32) + " | " + q(kCli) + " bench --config " + q(kConfig) +
                             " --sensor lord-3dm-gx5-25 --input -");
  EXPECT_EQ(bench.status, 1) << bench.output;
  EXPECT_NE(bench.output.find("stdin: already read: a stream can be read only once"), std::string::npos) << bench.output;
}

TEST_F(CliStreams, StdinFromAFileIsThatFileForTheOutputGuard) {
  // `--input - < walk.csv --output walk.csv` would truncate the walk while reading it.
  const std::string log = canonical_walk("walk.csv", 10.0);
  const std::string before = file_bytes(log);
  const CliRun r = shell(run_args("-", q(log), "") + " < " + q(log));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find(log + ": --output is the same file as --input (/dev/stdin): refusing to overwrite it"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(file_bytes(log), before);
  // Another file is fine.
  EXPECT_EQ(shell(run_args("-", q(path("t.csv")), "") + " < " + q(log)).status, 0);
}

TEST_F(CliStreams, ConvertReadsStdinButCannotRepeatIt) {
  const CliRun file = shell(q(kCli) + " convert --input " + q(kWalk32) + " --sensor lord-3dm-gx5-25 --output " + q(path("a.csv")));
  ASSERT_EQ(file.status, 0) << file.output;
  const CliRun pipe = shell("cat " + q(kWalk32) + " | " + q(kCli) + " convert --input - --sensor lord-3dm-gx5-25 --output " +
                            q(path("b.csv")));
  ASSERT_EQ(pipe.status, 0) << pipe.output;
  EXPECT_EQ(file_bytes(path("b.csv")), file_bytes(path("a.csv")));
  const CliRun repeat = shell("cat " + q(kWalk32) + " | " + q(kCli) +
                              " convert --input - --sensor lord-3dm-gx5-25 --repeat 2 --output " + q(path("c.csv")));
  EXPECT_NE(repeat.status, 0);
  EXPECT_NE(repeat.output.find("--repeat: needs a file: stdin can be read only once"), std::string::npos) << repeat.output;
}

// `--output -` is stdout (it used to make a file named "-"), with the summary on stderr so
// that the stream is the CSV alone, byte for byte the file's.
TEST_F(CliStreams, ConvertWritesStdoutWithTheSummaryOnStderr) {
  const CliRun file = shell(q(kCli) + " convert --input " + q(kWalk32) + " --sensor lord-3dm-gx5-25 --output " + q(path("a.csv")));
  ASSERT_EQ(file.status, 0) << file.output;
  const CliRun out = shell("cd " + q(path("")) + " && " + q(kCli) + " convert --input " + q(kWalk32) +
                           " --sensor lord-3dm-gx5-25 --output - 2>" + q(path("err.txt")) + " >" + q(path("b.csv")));
  ASSERT_EQ(out.status, 0) << out.output << file_bytes(path("err.txt"));
  EXPECT_EQ(file_bytes(path("b.csv")), file_bytes(path("a.csv")));
  EXPECT_NE(file_bytes(path("err.txt")).find("wrote -: 14601 samples"), std::string::npos) << file_bytes(path("err.txt"));
  EXPECT_FALSE(fs::exists(path("-")));
  // A stdout that cannot be written is an error, not exit 0.
  const CliRun full = shell(q(kCli) + " convert --input " + q(kWalk32) + " --sensor lord-3dm-gx5-25 --output - >/dev/full");
  EXPECT_EQ(full.status, 1) << full.output;
  EXPECT_NE(full.output.find("-: write failed"), std::string::npos) << full.output;
}

TEST_F(CliStreams, HelpSaysStdinAndThatRowsAreFlushedAtEveryFootfall) {
  const CliRun run = shell(q(kCli) + " run --help");
  EXPECT_NE(run.output.find("'-' = stdin"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("no --flush needed"), std::string::npos) << run.output;
  const CliRun convert = shell(q(kCli) + " convert --help");
  EXPECT_NE(convert.output.find("'-' = stdin"), std::string::npos) << convert.output;
}

// ---- rows at every footfall, while the input is still open --------------------------------

enum class Sink { stdout_pipe, fifo, file };

void PrintTo(Sink s, std::ostream* os) { *os << (s == Sink::stdout_pipe ? "--output -" : s == Sink::fifo ? "a FIFO" : "a file"); }

// Feeds the first 30 s of walk 32 to `pdrnav run --input -` from a shell that then holds the
// pipe open until the test creates `release`; reads the track as it comes. The rows of the
// footfalls so far (all but the stance still open at the cut) must arrive before release.
class CliStreamsFlush : public CliStreams, public ::testing::WithParamInterface<Sink> {
 protected:
  void expect_rows_before_the_input_closes(Sink sink) {
    const std::string log = canonical_walk("first30.csv", 30.0);
    const CliRun ref = shell(run_args(q(log), q(path("ref.csv")), ""));
    ASSERT_EQ(ref.status, 0) << ref.output;
    const std::string expected = file_bytes(path("ref.csv"));
    const std::size_t rows = newlines(expected) - 1;
    ASSERT_GT(rows, 20u);

    const std::string release = path("release");
    const std::string feed = "( cat " + q(log) + "; i=0; while [ ! -e " + q(release) +
                             " ] && [ $i -lt 1200 ]; do sleep 0.1; i=$((i+1)); done )";
    const std::string track = sink == Sink::fifo ? path("track.fifo") : path("track.csv");
    const std::string output = sink == Sink::stdout_pipe ? "-" : q(track);
    int fd = -1;
    if (sink == Sink::fifo) {
      ASSERT_EQ(::mkfifo(track.c_str(), 0600), 0);
      fd = ::open(track.c_str(), O_RDONLY | O_NONBLOCK);  // before the run opens it for writing
      ASSERT_GE(fd, 0);
    }
    const std::string cmd = feed + " | " + q(kCli) + " run --config " + q(kConfig) + " --input - --output " + output +
                            " --no-progress 2>" + q(path("stderr.txt")) + (sink == Sink::stdout_pipe ? "" : " >/dev/null");
    FILE* pipe = ::popen(("timeout -s KILL 120 sh -c " + q(cmd)).c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    if (sink == Sink::stdout_pipe) fd = ::fileno(pipe);

    // What has arrived so far, until `rows - 1` rows (and the header) are in or 60 s pass.
    std::string got;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    auto pull = [&](int timeout_ms) {
      if (sink == Sink::file) {
        ::usleep(static_cast<useconds_t>(timeout_ms) * 1000);
        got = file_bytes(track);
        return true;
      }
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, timeout_ms) <= 0) return true;
      char buf[4096];
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n > 0) got.append(buf, static_cast<std::size_t>(n));
      return n != 0;  // 0: the writer closed
    };
    // A run that failed says so on stderr: no need to wait for the deadline then.
    auto failed = [&] { return file_bytes(path("stderr.txt")).find("error") != std::string::npos; };
    while (newlines(got) < rows && std::chrono::steady_clock::now() < deadline && !failed() && pull(100)) {
    }
    const std::size_t before = newlines(got) - (got.empty() ? 0 : 1);

    std::ofstream(release).put('\n');  // closes the run's input
    while (sink != Sink::file && !failed() && pull(200) &&
           std::chrono::steady_clock::now() < deadline + std::chrono::seconds(30)) {
    }
    if (sink == Sink::file) {
      char buf[4096];
      while (std::fread(buf, 1, sizeof buf, pipe) > 0) {
      }
    }
    const int status = ::pclose(pipe);
    if (sink == Sink::fifo) ::close(fd);
    if (sink == Sink::file) got = file_bytes(track);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << file_bytes(path("stderr.txt"));

    // Every footfall but the stance still open at the cut was out before the input ended.
    EXPECT_GE(before + 1, rows) << before << " of " << rows << " rows before the input was closed";
    EXPECT_EQ(got, expected);
  }
};

TEST_P(CliStreamsFlush, RowsArriveBeforeTheInputCloses) { expect_rows_before_the_input_closes(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Sinks, CliStreamsFlush, ::testing::Values(Sink::stdout_pipe, Sink::fifo, Sink::file),
                         [](const ::testing::TestParamInfo<Sink>& i) {
                           return i.param == Sink::stdout_pipe ? std::string("StdoutPipe")
                                                               : i.param == Sink::fifo ? std::string("Fifo")
                                                                                       : std::string("RegularFile");
                         });

// ---- time_unit: samples --------------------------------------------------------------------

// Walk 32 (200 Hz) with its time column rewritten: `index` gets a sample index, `seconds`
// the same rows timed index / 200 in seconds, so the two must navigate identically.
class CliSampleIndex : public CliStreams {
 protected:
  void write_pair(const std::string& index_name, const std::string& seconds_name, long first_index, long modulus,
                  const std::vector<long>& dropped = {}) {
    std::ifstream in(canonical_walk("walk32.csv"));
    std::ofstream index(path(index_name)), seconds(path(seconds_name));
    std::string line;
    std::getline(in, line);
    index << "time_index" << line.substr(line.find(',')) << '\n';
    seconds << line << '\n';
    char t[32];
    for (long k = 0; std::getline(in, line); ++k) {
      if (std::find(dropped.begin(), dropped.end(), k) != dropped.end()) continue;
      const std::string rest = line.substr(line.find(','));
      index << (first_index + k) % modulus << rest << '\n';
      std::snprintf(t, sizeof t, "%.3f", static_cast<double>(first_index + k) / 200.0);  // exact: 5-ms steps
      seconds << t << rest << '\n';
    }
  }
  std::string profile() const {
    const std::string p = path("index.yaml");
    std::ofstream(p) << "name: indexed\n"
                        "columns:\n"
                        "  time: time_index\n"
                        "  gyro: [gx, gy, gz]\n"
                        "  accel: [ax, ay, az]\n"
                        "  mag: [mx, my, mz]\n"
                        "time_unit: samples\n"
                        "rate_hz: 200\n"
                        "gyro_unit: rad/s\n"
                        "accel_unit: m/s^2\n"
                        "mag_unit: uT\n"
                        "axes: [x, y, z]\n";
    return p;
  }
  void expect_same_track(const std::string& index_log, const std::string& seconds_log, CliRun& indexed) {
    indexed = shell(run_args(q(index_log), q(path("index-track.csv")), q(profile())));
    ASSERT_EQ(indexed.status, 0) << indexed.output;
    const CliRun timed = shell(run_args(q(seconds_log), q(path("seconds-track.csv")), ""));
    ASSERT_EQ(timed.status, 0) << timed.output;
    const std::string track = file_bytes(path("index-track.csv"));
    EXPECT_GT(newlines(track), 50u);
    EXPECT_EQ(track, file_bytes(path("seconds-track.csv")));
  }
};

TEST_F(CliSampleIndex, AnIndexAt200HzNavigatesLikeItsTimesInSeconds) {
  write_pair("index.csv", "seconds.csv", 0, 1L << 40);
  CliRun r;
  expect_same_track(path("index.csv"), path("seconds.csv"), r);
  EXPECT_EQ(json_number(r.output, "index_skips"), 0);
  EXPECT_EQ(json_number(r.output, "index_wraps"), 0);
  EXPECT_EQ(r.output.find("sample index"), std::string::npos) << r.output;
}

TEST_F(CliSampleIndex, SkippedSamplesKeepTheirTimeAndAreReported) {
  write_pair("index.csv", "seconds.csv", 0, 1L << 40, {1000, 3000, 3001, 9000});
  CliRun r;
  expect_same_track(path("index.csv"), path("seconds.csv"), r);
  EXPECT_EQ(json_number(r.output, "index_skips"), 3);
  EXPECT_EQ(json_number(r.output, "index_missing"), 4);
  EXPECT_NE(r.output.find("sample index (time_unit: samples): 3 skips (4 samples missing), 0 wraps or restarts"),
            std::string::npos)
      << r.output;
}

TEST_F(CliSampleIndex, ASixteenBitCounterWrapsMidWalkAndTheTrackGoesOn) {
  // 65536 - 7000: the counter wraps 35 s into the walk; the times go on past 65535 / 200.
  write_pair("index.csv", "seconds.csv", 65536 - 7000, 65536);
  CliRun r;
  expect_same_track(path("index.csv"), path("seconds.csv"), r);
  EXPECT_EQ(json_number(r.output, "index_wraps"), 1);
  EXPECT_EQ(json_number(r.output, "index_missing"), 0);
  EXPECT_EQ(json_number(r.output, "clock_jumps"), 0);
}

TEST_F(CliSampleIndex, TheProfileNeedsTheRate) {
  std::string yaml = file_bytes(profile());
  yaml.erase(yaml.find("rate_hz: 200\n"), 13);
  std::ofstream(path("norate.yaml")) << yaml;
  const CliRun r = shell(run_args(q(kWalk32), q(path("t.csv")), q(path("norate.yaml"))));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_EQ(lines_of(r.output).size(), 1u) << r.output;
  EXPECT_NE(r.output.find(path("norate.yaml") + ":7: time_unit: samples needs rate_hz"), std::string::npos) << r.output;
}

// ---- accel_range_g ---------------------------------------------------------------------------

TEST_F(CliStreams, AWalkClippedAt4gKeepsItsStancesWithTheRangeSet) {
  // Walk 35 (peaks 13.9 g) with its accelerometer clipped at +-4 g as a 4-g unit would log it.
  gzFile in = gzopen((kLord + "35.csv.gz").c_str(), "rb");
  ASSERT_NE(in, nullptr);
  std::ofstream out(path("clipped35.csv"));
  char buf[1 << 12];
  std::vector<std::size_t> accel;
  std::size_t clipped_rows = 0;
  for (bool header = true; gzgets(in, buf, sizeof buf);) {
    std::string line(buf);
    std::vector<std::string> cells;
    std::istringstream fields(line.substr(0, line.find_last_not_of("\r\n") + 1));
    for (std::string c; std::getline(fields, c, ',');) cells.push_back(c);
    if (header) {
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i].find("scaledAccel") != std::string::npos) accel.push_back(i);
      ASSERT_EQ(accel.size(), 3u);
      header = false;
    } else {
      bool clipped = false;
      for (const std::size_t i : accel) {
        const double g = std::stod(cells[i]);
        if (std::abs(g) < 0.995 * 4.0) continue;  // the last half percent counts as the limit
        cells[i] = g > 0 ? "4.0" : "-4.0";
        clipped = true;
      }
      clipped_rows += clipped;
    }
    for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
    out << '\n';
  }
  gzclose(in);
  out.close();
  ASSERT_GT(clipped_rows, 100u);
  std::ofstream(path("lord-4g.yaml")) << file_bytes(kLordProfile) << "accel_range_g: 4\n";

  const std::string gcp = q(kLord + "35_GCP.csv");
  const CliRun with = shell(run_args(q(path("clipped35.csv")), q(path("with.csv")), q(path("lord-4g.yaml"))));
  ASSERT_EQ(with.status, 0) << with.output;
  EXPECT_EQ(json_number(with.output, "accel_saturated_samples"), static_cast<double>(clipped_rows));
  EXPECT_NE(with.output.find(std::to_string(clipped_rows) + " samples with the accelerometer at its range limit"),
            std::string::npos)
      << with.output;
  const CliRun without = shell(run_args(q(path("clipped35.csv")), q(path("without.csv"))));
  ASSERT_EQ(without.status, 0) << without.output;
  EXPECT_EQ(json_number(without.output, "accel_saturated_samples"), 0);

  const CliRun e_with = shell(q(kCli) + " evaluate " + q(path("with.csv")) + " --gcp " + gcp + " --json");
  const CliRun e_without = shell(q(kCli) + " evaluate " + q(path("without.csv")) + " --gcp " + gcp + " --json");
  ASSERT_EQ(e_with.status, 0) << e_with.output;
  ASSERT_EQ(e_without.status, 0) << e_without.output;
  // The clipped heel strikes no longer cost a stride, and the track stays within 2 % of
  // the distance on average (unclipped walk 35: 0.5 %).
  EXPECT_EQ(json_number(e_with.output, "missed"), 0) << e_with.output;
  EXPECT_LT(json_number(e_with.output, "mean_pct"), 2.0) << e_with.output;
  EXPECT_LE(json_number(e_with.output, "mean_pct"), json_number(e_without.output, "mean_pct"));
  EXPECT_LE(json_number(e_with.output, "missed"), json_number(e_without.output, "missed"));
}

// ---- binary files ----------------------------------------------------------------------------

TEST_F(CliStreams, BinaryFilesAreNotCsvText) {
  std::ofstream(path("image.csv"), std::ios::binary) << pdrnav::testing::png_image();
  fs::copy_file("/bin/true", path("true.csv"));
  std::mt19937 rng(7);
  std::string noise(8192, '\0');
  for (char& c : noise) c = static_cast<char>(rng() & 0xFF);
  std::ofstream(path("noise.csv"), std::ios::binary) << noise;
  ASSERT_EQ(shell("gzip -c /bin/true > " + q(path("true.csv.gz"))).status, 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {path("image.csv"), "(PNG image)"},
      {path("true.csv"), "(ELF executable or library)"},
      {path("noise.csv"), "("},
      {path("true.csv.gz"), "(gzip-compressed content: ELF executable or library)"},
  };
  for (const auto& [file, why] : cases) {
    const CliRun r = shell(run_args(q(file), q(path("t.csv"))));
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_EQ(lines_of(r.output).size(), 1u) << r.output;
    EXPECT_EQ(r.output.rfind("pdrnav: error: " + file + ": not a CSV text file " + why, 0), 0u) << r.output;
  }
  const CliRun piped = shell("cat /bin/true | " + run_args("-", q(path("t.csv"))));
  EXPECT_EQ(piped.status, 1) << piped.output;
  EXPECT_EQ(piped.output, "pdrnav: error: stdin: not a CSV text file (ELF executable or library)\n");
}

}  // namespace

// `pdrnav evaluate --truth DIR` end to end on a synthetic simulator output folder (the
// simulator itself is tested elsewhere): JSON and table, --align, and bad input.
#include <gtest/gtest.h>

#include "scratch_dir_test.hpp"

#include "cli_runner.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

namespace {

namespace fs = std::filesystem;

struct CliResult {
  int status = -1;
  std::string out;
  std::string err;
};

// Top-level keys come before "contexts", so the first occurrence is the top-level one.
using pdrnav::testing::json_number;

class EvaluateTruthCli : public pdrnav::testing::ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    std::filesystem::create_directories(dir_ / "sim");
    write_sim();
  }

  std::string sim() const { return (dir_ / "sim").string(); }

  // 200 Hz truth: a 20 m square side east in the open, then 8 m north in a tunnel; a stance
  // ending every 0.5 s (every 0.5 m).
  static void pose(double t, double& x, double& y, double& heading, std::string& context) {
    if (t <= 20.0) {
      x = t, y = 0.0, heading = 90.0, context = "outdoor";
    } else {
      x = 20.0, y = t - 20.0, heading = 0.0, context = "tunnel";
    }
  }

  void write_sim() {
    std::ofstream truth(dir_ / "sim" / "truth.csv");
    truth << "t,x,y,z,heading_deg,stance,context\n";
    char line[160];
    double x, y, h;
    std::string c;
    for (int k = 0; k <= 5600; ++k) {
      pose(k / 200.0, x, y, h, c);
      std::snprintf(line, sizeof line, "%.3f,%.17g,%.17g,0,%g,%d,%s\n", k / 200.0, x, y, h,
                    k % 100 < 40 ? 1 : 0, c.c_str());
      truth << line;
    }
    std::ofstream footfalls(dir_ / "sim" / "footfalls.csv");
    footfalls << "index,t,x,y,z,heading_deg,context\n";
    for (int i = 1; i <= 56; ++i) {
      pose(i * 0.5, x, y, h, c);
      footfalls << i - 1 << ',' << i * 0.5 << ',' << x << ',' << y << ",0," << h << ',' << c
                << '\n';
    }
    std::ofstream(dir_ / "sim" / "meta.json") << "{\"scenario\":\"square.yaml\",\"seed\":1234}\n";
  }

  // The truth at each stance end, rotated counter-clockwise by `deg`, as `pdrnav run` writes
  // it (extra columns included). The last stance is left out: one missed.
  std::string track(double deg) {
    const auto path = (dir_ / "track.csv").string();
    std::ofstream out(path);
    out.precision(17);
    out << "t,x,y,z,heading_deg,vx,vy,vz,step_m,source,context\n";
    const double a = deg * std::numbers::pi / 180.0;
    double x, y, h;
    std::string c;
    for (int i = 1; i <= 55; ++i) {
      pose(i * 0.5, x, y, h, c);
      out << i * 0.5 << ',' << std::cos(a) * x - std::sin(a) * y << ','
          << std::sin(a) * x + std::cos(a) * y << ",0," << std::fmod(h - deg + 360.0, 360.0)
          << ",0,0,0,0.5,pdr,default\n";
    }
    return path;
  }

  CliResult run(const std::string& args) {
    const auto out = (dir_ / "stdout.txt").string();
    const auto err = (dir_ / "stderr.txt").string();
    const std::string cmd =
        std::string("'") + PDRNAV_CLI + "' " + args + " > '" + out + "' 2> '" + err + "'";
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  static std::string slurp(const std::string& path) {
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

};

}  // namespace

TEST_F(EvaluateTruthCli, JsonWithAndWithoutAlignment) {
  const auto t = track(10.0);
  const auto plain = run("evaluate '" + t + "' --truth '" + sim() + "' --json");
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(plain.out.rfind("{\"format_version\":1,\"pdrnav_version\":", 0), 0u) << plain.out;
  EXPECT_NE(plain.out.find("\"command\":\"evaluate\",\"mode\":\"truth\","), std::string::npos) << plain.out;
  EXPECT_EQ(plain.out.back(), '\n');
  EXPECT_EQ(json_number(plain.out, "footfalls"), 55.0);
  EXPECT_EQ(json_number(plain.out, "matched"), 55.0);
  EXPECT_EQ(json_number(plain.out, "missed"), 1.0);
  EXPECT_NEAR(json_number(plain.out, "distance_m"), 27.5, 1e-9);
  // The final footfall (20, 7.5) rotated 10 deg: off by 2 r sin(5 deg).
  const double chord = 2.0 * std::sin(5.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(json_number(plain.out, "final_m"), chord * std::hypot(20.0, 7.5), 1e-9);
  EXPECT_NEAR(json_number(plain.out, "heading_mean_abs_deg"), 10.0, 1e-9);
  EXPECT_NE(plain.out.find("\"aligned\":false"), std::string::npos);
  EXPECT_NE(plain.out.find("\"tunnel\":{\"footfalls\":15,"), std::string::npos) << plain.out;
  EXPECT_NE(plain.out.find("\"seed\":1234}"), std::string::npos) << plain.out;

  const auto aligned = run("evaluate '" + t + "' --truth '" + sim() + "' --align 5 --json");
  ASSERT_EQ(aligned.status, 0) << aligned.err;
  EXPECT_NE(aligned.out.find("\"aligned\":true"), std::string::npos);
  EXPECT_NEAR(json_number(aligned.out, "rotation_deg"), -10.0, 1e-9);
  EXPECT_NEAR(json_number(aligned.out, "max_m"), 0.0, 1e-9);
  EXPECT_NEAR(json_number(aligned.out, "heading_max_deg"), 0.0, 1e-9);
}

TEST_F(EvaluateTruthCli, Table) {
  const auto r = run("evaluate '" + track(0.0) + "' --truth '" + sim() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("55 footfalls in the track, 56 truth stances (seed 1234)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("55 matched"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 missed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("alignment: none"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\noutdoor "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\ntunnel "), std::string::npos) << r.out;
}

TEST_F(EvaluateTruthCli, UsageAndInputErrors) {
  const auto t = track(0.0);
  EXPECT_NE(run("evaluate '" + t + "' --truth '" + sim() + "' --loop").status, 0);
  EXPECT_NE(run("evaluate '" + t + "' --loop --align 5").status, 0);  // --align needs --truth
  EXPECT_NE(run("evaluate '" + t + "' --truth '" + sim() + "' --align -1").status, 0);
  EXPECT_NE(run("evaluate '" + t + "' --truth '" + sim() + "' --stride-times x.csv").status, 0);

  // A broken truth row: one line naming file and line, exit 1.
  {
    std::ofstream(dir_ / "sim" / "truth.csv", std::ios::app) << "28.005,20,8,0,0,3,tunnel\n";
  }
  const auto bad = run("evaluate '" + t + "' --truth '" + sim() + "'");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("truth.csv:5603: column 'stance': must be 0 or 1"), std::string::npos)
      << bad.err;
  EXPECT_EQ(bad.err.find('\n'), bad.err.size() - 1) << bad.err;

  const auto none = run("evaluate '" + t + "' --truth '" + (dir_ / "nowhere").string() + "'");
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.err.find("not a directory"), std::string::npos) << none.err;
}

namespace {

// The context agreement end to end: a simulated walk through three contexts, replayed with a
// --context timeline taken from its meta.json (the host then follows the truth) and with the
// same timeline shifted.
class EvaluateContextAgreementCli : public pdrnav::testing::ScratchDirTest {
 protected:
  static std::string slurp(const std::string& path) {
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  pdrnav::testing::CliRun cli(const std::string& args) {
    auto r = pdrnav::testing::run_cli(args);
    EXPECT_EQ(r.status, 0) << args << "\n" << r.output;
    return r;
  }
  // "T:CONTEXT,..." from meta.json's contexts [{"context":..,"t_start":..,..},..], each time + shift_s.
  static std::string timeline(const std::string& meta, double shift_s) {
    std::string out;
    for (auto at = meta.find("{\"context\":\""); at != std::string::npos; at = meta.find("{\"context\":\"", at + 1)) {
      const auto name_at = at + 12;
      const std::string name = meta.substr(name_at, meta.find('"', name_at) - name_at);
      const double t = json_number(meta.substr(at), "t_start");
      out += (out.empty() ? "" : ",") + std::to_string(t == 0.0 ? 0.0 : t + shift_s) + ":" + name;
    }
    return out;
  }
  // The "agreement" figures of context_agreement (the overall one first).
  static double agreement(const std::string& json, const std::string& key) {
    const auto at = json.find("\"context_agreement\":{");
    return at == std::string::npos ? std::nan("") : json_number(json.substr(at), key);
  }
};

}  // namespace

TEST_F(EvaluateContextAgreementCli, TimelineFromTheTruthAgreesAShiftedOneDoesNot) {
  const std::string scenario = write("walk.yaml",
                                     "name: three-contexts\n"
                                     "segments:\n"
                                     "  - {type: straight, length_m: 80, context: outdoor}\n"
                                     "  - {type: waypoints, context: indoor, points_m: [[0, 40], [30, 40], [30, 0]]}\n"
                                     "  - {type: straight, length_m: 40, context: tunnel}\n"
                                     "  - {type: straight, length_m: 100, context: outdoor}\n");
  const std::string sim = (dir_ / "sim").string();
  cli("simulate --scenario '" + scenario + "' --output '" + sim + "' --seed 3 --json");
  const std::string meta = slurp(sim + "/meta.json");
  const std::string matched = timeline(meta, 0.0), shifted = timeline(meta, 60.0);
  ASSERT_EQ(std::count(matched.begin(), matched.end(), ','), 3) << meta;

  const std::string config = std::string(PDRNAV_CONFIG_DIR) + "/pdr-only.yaml";
  auto score = [&](const std::string& context, const std::string& extra) {
    const std::string track = (dir_ / "track.csv").string();
    cli("run --config '" + config + "' --input '" + sim + "/imu.csv' --output '" + track + "' --no-progress" +
        (context.empty() ? "" : " --context " + context));
    return cli("evaluate '" + track + "' --truth '" + sim + "' --align 5 --json" + extra).output;
  };
  const std::string good = score(matched, "");
  EXPECT_GE(agreement(good, "overall"), 0.99) << good;
  EXPECT_EQ(agreement(good, "grace_s"), 20.0);
  EXPECT_EQ(agreement(good, "changes"), 3.0);
  EXPECT_NE(good.find("\"tunnel\":{\"footfalls\":"), std::string::npos) << good;

  // 60 s late: after each change the 40 s beyond the 20-s grace are wrong (the last 9 s of
  // the 29-s tunnel), about half of what is scored.
  const std::string late = score(shifted, "");
  EXPECT_LE(agreement(late, "overall"), 0.6) << late;
  EXPECT_GE(agreement(late, "overall"), 0.3) << late;
  // A grace longer than the shift hides it.
  const std::string lenient = score(shifted, " --context-grace 70");
  EXPECT_GE(agreement(lenient, "overall"), 0.99) << lenient;

  // A replay without a host has no context: null, and the rest is scored as ever.
  const std::string none = score("", "");
  EXPECT_NE(none.find("\"context_agreement\":null"), std::string::npos) << none;

  // The option's errors name it.
  const auto negative = pdrnav::testing::run_cli("evaluate '" + (dir_ / "track.csv").string() + "' --truth '" + sim +
                                                 "' --context-grace -1");
  EXPECT_NE(negative.status, 0);
  EXPECT_NE(negative.output.find("--context-grace"), std::string::npos) << negative.output;
  const auto alone = pdrnav::testing::run_cli("evaluate '" + (dir_ / "track.csv").string() + "' --loop --context-grace 5");
  EXPECT_NE(alone.status, 0);
  EXPECT_NE(alone.output.find("--context-grace"), std::string::npos) << alone.output;
}

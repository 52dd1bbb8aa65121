// `pdrnav plot` end to end: a real walk (LORD walk 32) against its ground-control points, and
// a simulated building walk run with config/auto.yaml (a context column) against the
// simulator's truth. The SVG is parsed as XML and its elements checked against the track, the
// truth and the evaluator's figures; bad input gives one line and leaves no file behind.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "pdrnav/eval/ground_truth.hpp"
#include "pdrnav/eval/scoring.hpp"
#include "pdrnav/eval/track_file.hpp"
#include "scratch_dir_test.hpp"

namespace {

namespace fs = std::filesystem;
using pdrnav::testing::json_number;
using pdrnav::testing::run_cli;
using tinyxml2::XMLElement;

const std::string kConfig = PDRNAV_CONFIG_DIR;
const std::string kWalk = std::string(PDRNAV_TEST_DATA_DIR) + "/lord-3dm-gx5-25/SensorConnectData_32";

struct Xy {
  double x = 0.0, y = 0.0;
};

std::vector<Xy> parse_points(const char* attr) {
  std::vector<Xy> pts;
  std::istringstream in(attr ? attr : "");
  std::string pair;
  while (in >> pair) {
    const auto comma = pair.find(',');
    pts.push_back({std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1))});
  }
  return pts;
}

double attr(const XMLElement* e, const char* name) { return e->DoubleAttribute(name, std::nan("")); }

// Every element below `e` whose class is `cls`, in document order.
void collect(const XMLElement* e, const std::string& cls, std::vector<const XMLElement*>& out) {
  for (const XMLElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    const char* v = c->Attribute("class");
    if (v != nullptr && cls == v) out.push_back(c);
    collect(c, cls, out);
  }
}

// All text below e, concatenated.
std::string all_text(const XMLElement* e) {
  std::string s;
  if (e->GetText() != nullptr) s += e->GetText();
  for (const XMLElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) s += all_text(c);
  return s;
}

class Svg {
 public:
  explicit Svg(const std::string& path) {
    ok_ = doc_.LoadFile(path.c_str()) == tinyxml2::XML_SUCCESS;
    EXPECT_TRUE(ok_) << path << ": " << doc_.ErrorStr();
  }
  const XMLElement* root() const { return doc_.RootElement(); }
  std::vector<const XMLElement*> all(const std::string& cls) const {
    std::vector<const XMLElement*> v;
    if (ok_) collect(root(), cls, v);
    return v;
  }
  const XMLElement* one(const std::string& cls) const {
    const auto v = all(cls);
    EXPECT_EQ(v.size(), 1u) << "class " << cls;
    return v.empty() ? nullptr : v.front();
  }
  // The texts of the legend entries.
  std::vector<std::string> legend() const {
    std::vector<std::string> v;
    for (const auto* e : all("legend-entry")) v.push_back(all_text(e));
    return v;
  }
  // Pixels per metre in the plan view, from the scale bar: its path's horizontal run is the
  // length its label gives.
  double pixels_per_metre() const {
    const XMLElement* bar = one("scale-bar");
    if (bar == nullptr) return std::nan("");
    const std::string d = bar->FirstChildElement("path")->Attribute("d");
    const std::string label = bar->FirstChildElement("text")->GetText();
    EXPECT_EQ(label.substr(label.size() - 2), " m") << label;
    // "Mx0 y0-6Vy0Hx1V..."
    const double x0 = std::stod(d.substr(1));
    const double x1 = std::stod(d.substr(d.find('H') + 1));
    return (x1 - x0) / std::stod(label);
  }

 private:
  tinyxml2::XMLDocument doc_;
  bool ok_ = false;
};

bool has_entry(const std::vector<std::string>& legend, const std::string& part) {
  for (const auto& s : legend)
    if (s.find(part) != std::string::npos) return true;
  return false;
}

std::string fixed2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::size_t lines_of(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n + (!s.empty() && s.back() != '\n');
}

class PlotCli : public pdrnav::testing::ScratchDirTest {
 protected:
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Walk 32 with the PDR-only deployment, as the task's reference figure.
  std::string walk32() {
    const std::string track = path("walk32.csv");
    const auto r = run_cli("run --config " + kConfig + "/pdr-only.yaml --sensor lord-3dm-gx5-25 --input " + kWalk +
                           ".csv.gz --output " + track + " --no-progress");
    EXPECT_EQ(r.status, 0) << r.output;
    return track;
  }

  // The track rotated counter-clockwise by `deg` about the start, only the required columns.
  std::string rotated_copy(const std::string& track, double deg, const std::string& name) {
    const double a = deg * std::numbers::pi / 180.0;
    std::ofstream out(path(name));
    out.precision(12);
    out << "t,x,y,z,heading_deg\n";
    for (const auto& r : pdrnav::eval::read_track_csv(track))
      out << r.t << ',' << std::cos(a) * r.x - std::sin(a) * r.y << ',' << std::sin(a) * r.x + std::cos(a) * r.y
          << ',' << r.z << ',' << std::fmod(r.heading_deg - deg + 360.0, 360.0) << '\n';
    return path(name);
  }
};

TEST_F(PlotCli, Walk32OverItsGroundControlPoints) {
  const std::string track = walk32();
  const std::string gcp = kWalk + "_GCP.csv";
  const std::string svg_path = path("walk32.svg");
  const auto r = run_cli("plot " + track + " --gcp " + gcp + " --output " + svg_path + " --title 'walk 32' --json",
                         path("stderr.txt"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto eval = run_cli("evaluate " + track + " --gcp " + gcp + " --json", path("stderr.txt"));
  ASSERT_EQ(eval.status, 0) << eval.output;

  const auto rows = pdrnav::eval::read_track_csv(track);
  const auto truth = pdrnav::eval::read_gcp_ground_truth(gcp, pdrnav::eval::resolve_stride_times_path(gcp));
  const auto score = pdrnav::eval::score_gcp(rows, truth);
  ASSERT_GT(rows.size(), 50u);

  Svg svg(svg_path);
  ASSERT_NE(svg.root(), nullptr);
  EXPECT_STREQ(svg.root()->Name(), "svg");
  // The title carries the evaluator's own figures.
  const XMLElement* title = svg.one("title");
  ASSERT_NE(title, nullptr);
  const std::string title_text = title->GetText();
  EXPECT_EQ(title_text.rfind("walk 32: ", 0), 0u) << title_text;
  EXPECT_NE(title_text.find("mean " + fixed2(json_number(eval.output, "mean_pct")) + " % / max " +
                            fixed2(json_number(eval.output, "max_pct")) + " %"),
            std::string::npos)
      << title_text << "\n" << eval.output;

  // One polyline, one vertex per footfall, with its start and end marks on its ends.
  const auto tracks = svg.all("track");
  ASSERT_EQ(tracks.size(), 1u);
  const auto pts = parse_points(tracks[0]->Attribute("points"));
  ASSERT_EQ(pts.size(), rows.size());
  const XMLElement* start = svg.one("start");
  const XMLElement* end = svg.one("end");
  ASSERT_TRUE(start && end);
  EXPECT_NEAR(attr(start, "cx"), pts.front().x, 0.02);
  EXPECT_NEAR(attr(start, "cy"), pts.front().y, 0.02);
  EXPECT_NEAR(attr(end, "x") + 0.5 * attr(end, "width"), pts.back().x, 0.02);
  EXPECT_NEAR(attr(end, "y") + 0.5 * attr(end, "height"), pts.back().y, 0.02);

  // Equal axes: a step's length in pixels over its length in metres is the same whatever its
  // direction, and it is the scale bar's.
  const double ppm = svg.pixels_per_metre();
  ASSERT_TRUE(ppm > 0.0);
  double worst = 0.0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double m = std::hypot(rows[i].x - rows[i - 1].x, rows[i].y - rows[i - 1].y);
    if (m < 0.3) continue;
    const double px = std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
    worst = std::max(worst, std::fabs(px / m - ppm) * m);  // in pixels
  }
  EXPECT_LT(worst, 0.05);
  // North is up: the track's y grows as the pixel y falls.
  EXPECT_LT((pts.back().y - pts.front().y) * (rows.back().y - rows.front().y), 0.0);

  // Every GCP is a marker, placed where the evaluation aligned it: its distance to the
  // matched footfall is that stride's error.
  const auto gcps = svg.all("gcp");
  ASSERT_EQ(gcps.size(), truth.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < gcps.size(); ++i) {
    const auto& s = score.per_stride[i];
    ASSERT_GE(s.footfall, 0);
    const Xy& p = pts[static_cast<std::size_t>(s.footfall)];
    const double err = std::hypot(attr(gcps[i], "cx") - p.x, attr(gcps[i], "cy") - p.y) / ppm;
    EXPECT_NEAR(err, s.error_m, 0.01) << "stride " << s.stride;
    sum += err;
  }
  EXPECT_NEAR(sum / static_cast<double>(gcps.size()), json_number(eval.output, "mean_m"), 0.005);
  EXPECT_GE(svg.all("gcp-path").size(), 1u);

  // The legend names the file with its figures, the GCPs and the marks; the scale bar is there.
  const auto legend = svg.legend();
  EXPECT_TRUE(has_entry(legend, "walk32.csv")) << ::testing::PrintToString(legend);
  EXPECT_TRUE(has_entry(legend, "ground-control point"));
  EXPECT_TRUE(has_entry(legend, "start"));
  EXPECT_TRUE(has_entry(legend, "end"));
  // A PDR-only run has an empty context column: nothing to shade.
  EXPECT_TRUE(svg.all("context-band").empty());

  // The error panel: one point per GCP, against the distance along the GCPs.
  const auto series = svg.all("error-series");
  ASSERT_EQ(series.size(), 1u);
  EXPECT_EQ(parse_points(series[0]->Attribute("points")).size(), truth.size());
  // Units on every axis.
  std::set<std::string> titles;
  for (const auto* e : svg.all("axis-title")) titles.insert(e->GetText());
  EXPECT_EQ(titles, (std::set<std::string>{"east (m)", "north (m)", "distance walked (m)", "error at GCP (m)"}));

  // --json says what was drawn.
  EXPECT_EQ(json_number(r.output, "points"), static_cast<double>(rows.size()));
  EXPECT_EQ(json_number(r.output, "gcp_markers"), static_cast<double>(truth.size()));
  EXPECT_DOUBLE_EQ(json_number(r.output, "mean_pct"), json_number(eval.output, "mean_pct"));
  EXPECT_DOUBLE_EQ(json_number(r.output, "max_pct"), json_number(eval.output, "max_pct"));
}

// A second track turned 30 deg about the start: the GCP alignment turns it back, so both draw
// on top of each other and of the same markers.
TEST_F(PlotCli, SeveralTracksShareTheGcpFrame) {
  const std::string track = walk32();
  const std::string turned = rotated_copy(track, 30.0, "turned.csv");
  const std::string svg_path = path("two.svg");
  const auto r = run_cli("plot " + track + " " + turned + " --gcp " + kWalk + "_GCP.csv -o " + svg_path);
  ASSERT_EQ(r.status, 0) << r.output;
  Svg svg(svg_path);
  const auto tracks = svg.all("track");
  ASSERT_EQ(tracks.size(), 2u);
  const auto a = parse_points(tracks[0]->Attribute("points"));
  const auto b = parse_points(tracks[1]->Attribute("points"));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].x, b[i].x, 0.05) << i;
    EXPECT_NEAR(a[i].y, b[i].y, 0.05) << i;
  }
  EXPECT_EQ(svg.all("start").size(), 2u);
  EXPECT_EQ(svg.all("end").size(), 2u);
  const auto legend = svg.legend();
  EXPECT_TRUE(has_entry(legend, "walk32.csv  mean"));
  EXPECT_TRUE(has_entry(legend, "turned.csv  mean"));
  EXPECT_EQ(svg.all("error-series").size(), 2u);
}

// A simulated building walk run with config/auto.yaml: truth path, context bands along the
// track, position and heading error panels shaded by the true context.
TEST_F(PlotCli, SimulatedWalkOverItsTruthWithContexts) {
  const std::string sim = path("sim");
  auto r = run_cli("simulate --scenario " + kConfig + "/scenarios/building.yaml --output " + sim +
                   " --seed 1 --no-progress");
  ASSERT_EQ(r.status, 0) << r.output;
  // The site from meta.json, for the magnetometer's IGRF-14 reference.
  std::ifstream meta_file(sim + "/meta.json");
  const std::string meta(std::istreambuf_iterator<char>(meta_file), {});
  const std::string site = meta.substr(meta.find("\"site\":{"));
  const auto number = [&](const char* a, const char* b) {
    const double v = json_number(site, a);
    return std::isnan(v) ? json_number(site, b) : v;
  };
  char site_arg[160];
  std::snprintf(site_arg, sizeof site_arg, "%.6f,%.6f,%.1f,%s", number("lat_deg", "latitude_deg"),
                number("lon_deg", "longitude_deg"), number("alt_m", "altitude_m"),
                site.substr(site.find("\"date\":\"") + 8, 10).c_str());
  // auto.yaml keeps its calibration next to itself: a copy here, never the repository's.
  fs::copy_file(kConfig + "/auto.yaml", dir_ / "auto.yaml");
  const std::string track = sim + "/track.csv";
  r = run_cli("run --config " + path("auto.yaml") + " --input " + sim + "/imu.csv --output " + track +
              " --site=" + site_arg + " --no-progress");
  ASSERT_EQ(r.status, 0) << r.output;

  const std::string svg_path = path("sim.svg");
  r = run_cli("plot " + track + " --truth " + sim + " --output " + svg_path + " --json", path("stderr.txt"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto eval = run_cli("evaluate --truth " + sim + " " + track + " --json", path("stderr.txt"));
  ASSERT_EQ(eval.status, 0) << eval.output;

  const auto rows = pdrnav::eval::read_track_csv(track);
  ASSERT_GT(rows.size(), 500u);
  Svg svg(svg_path);
  ASSERT_NE(svg.root(), nullptr);
  EXPECT_STREQ(svg.root()->Name(), "svg");
  const std::string title = svg.one("title")->GetText();
  EXPECT_EQ(title.rfind("track.csv: ", 0), 0u) << title;
  EXPECT_NE(title.find("mean " + fixed2(json_number(eval.output, "mean_pct")) + " % / max " +
                       fixed2(json_number(eval.output, "max_pct")) + " %"),
            std::string::npos)
      << title;

  const auto tracks = svg.all("track");
  ASSERT_EQ(tracks.size(), 1u);
  const auto pts = parse_points(tracks[0]->Attribute("points"));
  ASSERT_EQ(pts.size(), rows.size());
  const XMLElement* truth = svg.one("truth");
  ASSERT_NE(truth, nullptr);
  const auto truth_pts = parse_points(truth->Attribute("points"));
  EXPECT_GT(truth_pts.size(), 500u);
  // Both start at the origin, in the same frame: the truth's first vertex is the start, and
  // the track's first footfall is near it.
  const double ppm = svg.pixels_per_metre();
  EXPECT_LT(std::hypot(truth_pts.front().x - pts.front().x, truth_pts.front().y - pts.front().y) / ppm, 1.0);
  EXPECT_EQ(svg.all("start").size(), 1u);
  EXPECT_EQ(svg.all("end").size(), 1u);

  // Context bands: every step of the track in exactly one band, of its footfall's context.
  std::map<std::string, int> contexts;
  for (std::size_t i = 1; i < rows.size(); ++i) ++contexts[rows[i].context];
  ASSERT_EQ(contexts.count(""), 0u) << "auto.yaml writes a context at every footfall";
  const auto bands = svg.all("context-band");
  ASSERT_FALSE(bands.empty());
  std::map<std::string, int> banded;
  for (const auto* b : bands) {
    const auto n = parse_points(b->Attribute("points")).size();
    ASSERT_GE(n, 2u);
    banded[b->Attribute("data-context")] += static_cast<int>(n - 1);
  }
  EXPECT_EQ(banded, contexts);
  const auto legend = svg.legend();
  for (const auto& [c, n] : contexts) EXPECT_TRUE(has_entry(legend, "context: " + c)) << c;
  EXPECT_TRUE(has_entry(legend, "truth"));
  EXPECT_TRUE(has_entry(legend, "track.csv  mean"));
  const auto* bar = svg.one("scale-bar");
  EXPECT_NE(bar, nullptr);

  // The two panels, one vertex per footfall; the building's indoor part shades them.
  const auto series = svg.all("error-series");
  ASSERT_EQ(series.size(), 2u);
  for (const auto* s : series) EXPECT_EQ(parse_points(s->Attribute("points")).size(), rows.size());
  std::set<std::string> shaded;
  for (const auto* g : svg.all("truth-context"))
    for (const XMLElement* e = g->FirstChildElement("rect"); e != nullptr; e = e->NextSiblingElement("rect"))
      shaded.insert(e->Attribute("data-context"));
  EXPECT_TRUE(shaded.count("indoor") && shaded.count("outdoor")) << ::testing::PrintToString(shaded);
  std::set<std::string> titles;
  for (const auto* e : svg.all("axis-title")) titles.insert(e->GetText());
  EXPECT_EQ(titles, (std::set<std::string>{"east (m)", "north (m)", "distance walked (m)", "position error (m)",
                                           "time (s)", "heading error (deg)"}));
  EXPECT_EQ(json_number(r.output, "points"), static_cast<double>(rows.size()));
  EXPECT_DOUBLE_EQ(json_number(r.output, "max_pct"), json_number(eval.output, "max_pct"));
}

TEST_F(PlotCli, BadInputIsOneLineAndWritesNothing) {
  const std::string out = path("out.svg");
  const auto expect_error = [&](const std::string& args, const std::string& where) {
    const auto r = run_cli(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(lines_of(r.output), 1u) << r.output;
    EXPECT_NE(r.output.find(where), std::string::npos) << r.output;
  };
  // A missing track.
  expect_error("plot " + path("nosuch.csv") + " --output " + out, path("nosuch.csv") + ":");
  EXPECT_FALSE(fs::exists(out));

  // A GCP file that does not parse: the old figure is kept whole.
  std::ofstream(out) << "old figure";
  const std::string track = walk32();
  const std::string bad = path("bad_GCP.csv");
  std::ofstream(bad) << "stride_number,gcp_x_m,gcp_y_m\n0,0,0\n1,abc,0\n";
  expect_error("plot " + track + " --gcp " + bad + " --stride-times " + kWalk +
                   "_strideIndex_timestamp_gcpX_gcpY.csv --output " + out,
               bad + ":3:");
  std::ifstream kept(out);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(kept), {}), "old figure");
  // A truth folder without truth.
  fs::create_directories(dir_ / "empty");
  expect_error("plot " + track + " --truth " + path("empty") + " --output " + out, "truth.csv");

  // An output that is an input is refused before anything is read or written.
  const auto before = fs::file_size(track);
  expect_error("plot " + track + " --output " + track, "refusing to overwrite");
  EXPECT_EQ(fs::file_size(track), before);
  // A folder that does not exist.
  expect_error("plot " + track + " --output " + path("no/such/dir.svg"), path("no/such/dir.svg"));

  // No --output: a usage error naming the option, one line.
  const auto r = run_cli("plot " + track);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.output, "pdrnav: usage error: --output is required (see --help)\n") << r.output;
  // Nothing left behind: no temporary files.
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

// A file name is bytes: markup characters are escaped and a byte that is not UTF-8 becomes
// U+FFFD, so the document still parses and the legend still names the file.
TEST_F(PlotCli, HostileFileNamesStayWellFormed) {
  const std::string name = "w&<1>\"x\xff.csv";
  std::ofstream(path(name)) << "t,x,y,z,heading_deg\n1,0,0,0,0\n2,0.7,0,0,90\n3,1.4,0.7,0,45\n";
  const std::string svg_path = path("hostile.svg");
  const auto r = run_cli("plot '" + path(name) + "' -o " + svg_path);
  ASSERT_EQ(r.status, 0) << r.output;
  Svg svg(svg_path);
  ASSERT_NE(svg.root(), nullptr);
  EXPECT_TRUE(has_entry(svg.legend(), "w&<1>\"x\xEF\xBF\xBD.csv")) << ::testing::PrintToString(svg.legend());
  EXPECT_EQ(parse_points(svg.one("track")->Attribute("points")).size(), 3u);
}

TEST_F(PlotCli, HelpNamesTheOptions) {
  const auto r = run_cli("plot --help");
  EXPECT_EQ(r.status, 0);
  for (const char* o : {"--gcp", "--truth", "--output", "--title", "--json", "--align", "--stride-times"})
    EXPECT_NE(r.output.find(o), std::string::npos) << o;
}

}  // namespace

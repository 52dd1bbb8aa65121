// pdrnav command: one Command to a walker (or '*', every walker) of the nodes on DDS
// (docs/live.md), sent once a node listens and confirmed by its acknowledgment.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <vector>

#include <Eigen/Core>

#include "commands.hpp"
#include "dds_options.hpp"
#include "pdrnav/common/json_provenance.hpp"
#include "pdrnav/common/json_writer.hpp"
#include "pdrnav/live/live_messages.hpp"
#include "pdrnav/live/team_watcher.hpp"

namespace pdrnav::cli {

namespace {

struct CommandOptions {
  std::string walker, context, mark;
  double heading_deg = 0.0;
  bool heading = false;  // --heading given
  bool reset = false, json = false;
  double wait_s = 10.0;
  live::DdsOptions dds;
};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// "X,Y[,Z]" in metres, each finite.
Eigen::Vector3d parse_mark(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    char* end = nullptr;
    const double d = std::strtod(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size() || !std::isfinite(d))
      throw CLI::ValidationError("--mark", "expected X,Y[,Z] in metres, got '" + text + "'");
    v.push_back(d);
  }
  if (v.size() < 2 || v.size() > 3 || text.back() == ',')
    throw CLI::ValidationError("--mark", "expected X,Y[,Z] in metres, got '" + text + "'");
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

}  // namespace

void add_command_command(CLI::App& app) {
  auto opt = std::make_shared<CommandOptions>();
  CLI::App* cmd = app.add_subcommand("command", "Send one command to a walker on DDS (context, position, heading or reset)");
  cmd->add_option("--walker", opt->walker, "The walker's name, or '*' for every walker of every node")->required();
  cmd->add_option("--context", opt->context, "Set the environment context (a name of the deployment), or 'auto' for the classifier");
  cmd->add_option("--mark", opt->mark, "The walker is at X,Y[,Z] now (ENU metres of its track)");
  CLI::Option* heading = cmd->add_option("--heading", opt->heading_deg, "The walker walks towards DEG now (compass degrees, clockwise from north)")
      ->check(finite_number());
  cmd->add_flag("--reset", opt->reset, "Restart the walker's navigation (the track goes on from its last point)");
  cmd->add_option("--wait", opt->wait_s, "Wait up to S seconds for a node, then as long for its acknowledgment")
      ->check(finite_number())
      ->check(CLI::NonNegativeNumber)
      ->default_val(10.0);
  cmd->add_flag("--json", opt->json, "Print the result as one JSON object");
  add_dds_options(cmd, opt->dds);
  cmd->callback([opt, heading]() {
    opt->heading = heading->count() > 0;
    if (opt->walker != "*")
      if (const std::string problem = live::walker_name_problem(opt->walker); !problem.empty())
        throw CLI::ValidationError("--walker", problem);
    const int actions = !opt->context.empty() + !opt->mark.empty() + opt->heading + opt->reset;
    if (actions != 1)
      throw CLI::ValidationError("command", "give exactly one of --context, --mark, --heading, --reset");
    live::Command c;
    c.walker(opt->walker);
    std::string action, detail;
    if (!opt->context.empty()) {
      if (opt->context.size() > live::kMaxWalkerName) throw CLI::ValidationError("--context", "longer than 64 characters");
      c.kind(live::CommandKind::SET_CONTEXT);
      c.text(opt->context);
      action = "context";
      detail = opt->context;
    } else if (!opt->mark.empty()) {
      const Eigen::Vector3d p = parse_mark(opt->mark);
      c.kind(live::CommandKind::MARK_POSITION);
      c.x(p.x());
      c.y(p.y());
      c.z(p.z());
      action = "mark";
      detail = opt->mark;
    } else if (opt->heading) {
      c.kind(live::CommandKind::SET_HEADING);
      c.heading_rad(std::fmod(opt->heading_deg, 360.0) * std::numbers::pi / 180.0);  // 1e308 * pi overflows
      action = "heading";
      detail = number(opt->heading_deg) + " deg";
    } else {
      c.kind(live::CommandKind::RESET);
      action = "reset";
    }

    if (const std::string problem = live::command_problem(c); !problem.empty())
      throw CLI::ValidationError("command", problem);  // what every node would refuse

    live::TeamWatcherOptions wo;
    wo.dds = opt->dds;
    wo.subscribe = false;  // a command needs no tracks (and not their whole history)
    live::TeamWatcher watcher(wo);
    if (!watcher.wait_for_node(opt->wait_s))
      throw std::runtime_error("no node listened for commands on domain " + std::to_string(opt->dds.domain) + " within " +
                               number(opt->wait_s) + " s");
    const std::uint64_t id = watcher.send(c);
    const bool acked = watcher.wait_for_acknowledgments(opt->wait_s);
    const int nodes = watcher.matched_nodes();
    if (opt->json) {
      JsonWriter w;
      w.begin_object();
      write_json_provenance(w);
      w.field("command", "command").field("domain", opt->dds.domain).field("walker", opt->walker).field("action", action);
      if (!opt->context.empty()) w.field("context", opt->context);
      if (!opt->mark.empty()) w.key("mark").begin_array().value(c.x()).value(c.y()).value(c.z()).end_array();
      if (opt->heading) w.field("heading_deg", opt->heading_deg);
      w.field("id", id).field("nodes", nodes).field("acknowledged", acked).end_object();
      std::printf("%s\n", w.str().c_str());
    } else {
      std::printf("pdrnav command: %s%s%s to walker %s: id %llu, %s by %d node%s\n", action.c_str(), detail.empty() ? "" : " ",
                  detail.c_str(), opt->walker.c_str(), static_cast<unsigned long long>(id),
                  acked ? "acknowledged" : "NOT acknowledged", nodes, nodes == 1 ? "" : "s");
    }
    // The node refuses a bad command (an unknown context) in its own log and status warnings.
    if (!acked) throw std::runtime_error("the command was not acknowledged within " + number(opt->wait_s) + " s");
  });
}

}  // namespace pdrnav::cli

#include "pdrnav/web/console_command.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>

#include "pdrnav/live/live_messages.hpp"
#include "pdrnav/sdk/angles.hpp"

namespace pdrnav::web {

live::Command console_command(const std::string& body, const LastHeight& last_z) {
  YAML::Node n;
  try {
    n = YAML::Load(body);  // JSON is YAML's flow style: yaml-cpp reads it
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("the body is not JSON: ") + e.what());
  }
  if (!n.IsMap()) throw std::invalid_argument("the body must be a JSON object");
  if (!n["walker"] || !n["walker"].IsScalar()) throw std::invalid_argument("\"walker\" (a name or \"*\") is missing");
  const std::string walker = n["walker"].as<std::string>();
  if (walker != "*") {
    const std::string problem = live::walker_name_problem(walker);
    if (!problem.empty()) throw std::invalid_argument("walker: " + problem);
  }
  auto number = [](const YAML::Node& v, const char* what) {
    double d = NAN;
    if (v.IsScalar()) {
      try {
        d = v.as<double>();
      } catch (const YAML::Exception&) {
      }
    }
    if (!std::isfinite(d)) throw std::invalid_argument(std::string(what) + " must be a finite number");
    return d;
  };
  live::Command c;
  c.walker(walker);
  if (n["context"]) {
    const std::string context = n["context"].IsScalar() ? n["context"].as<std::string>() : "";
    if (context.empty() || context.size() > live::kMaxWalkerName || !live::text_problem(context).empty())
      throw std::invalid_argument("context must be a context name or \"auto\" (1 to 64 characters of UTF-8 text)");
    c.kind(live::CommandKind::SET_CONTEXT);
    c.text(context);
  } else if (n["mark"]) {
    const YAML::Node m = n["mark"];
    if (!m.IsSequence() || m.size() < 2 || m.size() > 3)
      throw std::invalid_argument("mark must be [x, y] or [x, y, z] (ENU m)");
    c.kind(live::CommandKind::MARK_POSITION);
    c.x(number(m[0], "mark x"));
    c.y(number(m[1], "mark y"));
    // No height given: where the walker is (a click on a plan says nothing about the floor).
    // A height that came off the wire may be NaN: then as unknown.
    const std::optional<double> z = walker == "*" ? std::nullopt : last_z(walker);
    c.z(m.size() == 3 ? number(m[2], "mark z") : (z && std::isfinite(*z) ? *z : 0.0));
  } else if (n["heading_deg"]) {
    c.kind(live::CommandKind::SET_HEADING);
    // Within a turn first: 1e308 deg times pi overflowed to an infinite heading.
    c.heading_rad(std::fmod(number(n["heading_deg"], "heading_deg"), 360.0) * angles::kDegToRad);
  } else if (n["reset"]) {
    c.kind(live::CommandKind::RESET);
  } else {
    throw std::invalid_argument("say what to do: context, mark, heading_deg or reset");
  }
  // What a node would refuse (a mark beyond a local frame) is refused here, where the operator
  // sees why.
  if (const std::string problem = live::command_problem(c); !problem.empty()) throw std::invalid_argument(problem);
  return c;
}

}  // namespace pdrnav::web

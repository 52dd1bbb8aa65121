// The body of the browser console's POST /api/command (docs/console.md), which any page or
// script that reaches the console may send: web::console_command, what WebConsole calls. The
// last height a mark without z takes is the feed's: 3.5 m for "red", unknown for the others,
// NaN for "grey" (a footfall off the wire may carry one). Oracles: no crash, no exception but
// std::invalid_argument (the 400 with its reason); an accepted command goes to "*" or a walker
// name walker_name_problem accepts, is of a known kind, with a context of 1 to 64 bytes and
// no control byte, or finite numbers (a heading within one turn), and is one a node takes
// (command_problem).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "fuzz_common.hpp"
#include "pdrnav/live/live_messages.hpp"
#include "pdrnav/web/console_command.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pdrnav_fuzz;
  namespace live = pdrnav::live;
  const std::string body(reinterpret_cast<const char*>(data), size);
  const auto last_z = [](const std::string& walker) -> std::optional<double> {
    if (walker == "red") return 3.5;
    if (walker == "grey") return NAN;
    return std::nullopt;
  };
  std::optional<live::Command> c;
  expect_documented([&] {
    try {
      c = pdrnav::web::console_command(body, last_z);
    } catch (const std::invalid_argument& e) {
      require(*e.what() != '\0', "a refusal without a reason");
    }
  });
  if (!c) return 0;
  const std::string walker = c->walker().to_string();
  require(walker == "*" || live::walker_name_problem(walker).empty(), "accepted a walker name that is refused");
  switch (c->kind()) {
    case live::CommandKind::SET_CONTEXT: {
      const std::string text = c->text().to_string();
      require(!text.empty() && text.size() <= live::kMaxWalkerName, "accepted a context of " + std::to_string(text.size()) + " bytes");
      for (const char ch : text)
        require(static_cast<unsigned char>(ch) >= 0x20 && ch != 0x7f, "accepted a context with a control byte");
      break;
    }
    case live::CommandKind::MARK_POSITION:
      require(std::isfinite(c->x()) && std::isfinite(c->y()) && std::isfinite(c->z()), "accepted a mark that is not finite");
      break;
    case live::CommandKind::SET_HEADING:
      require(std::isfinite(c->heading_rad()) && std::fabs(c->heading_rad()) <= 2 * std::numbers::pi,
              "accepted a heading that is not finite or beyond a turn");
      break;
    case live::CommandKind::RESET: break;
    default: finding("accepted an unknown command kind");
  }
  const std::string problem = live::command_problem(*c);
  require(problem.empty(), "accepted a command a node refuses: " + problem);
  return 0;
}

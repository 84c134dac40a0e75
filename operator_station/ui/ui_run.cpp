#include "operator_station/ui/ui_run.h"

#include "common/runtime/runtime.h"
#include "common/scenario/scenario.h"

#include <filesystem>
#include <stdexcept>

namespace teleprog::ui {

OperatorKind operator_for(const scenario::Scenario& s, const std::string& kind) {
  if (kind == "human") return OperatorKind::kHuman;
  if (kind == "scripted") {
    if (!s.plan) throw std::invalid_argument("--operator scripted: " + s.source + " has no plan: section");
    return OperatorKind::kScripted;
  }
  if (kind == "auto") return s.plan ? OperatorKind::kScripted : OperatorKind::kHuman;
  throw std::invalid_argument("--operator: unknown operator '" + kind + "' (expected auto, human or scripted)");
}

void check_flags_without_ui(const UiOptions& o) {
  if (o.enabled) return;
  // A person operates through the display (its buttons select modes, its view is all she sees).
  if (o.operator_kind == "human") throw std::invalid_argument("--operator human needs --ui (a person operates through the display)");
  if (o.input != "browser") throw std::invalid_argument("--input " + o.input + " needs --ui (the display's buttons select modes)");
}

std::string default_assets_dir() {
  return (std::filesystem::path(runtime::executable_dir()) / ".." / "share" / "teleprog" / "web").lexically_normal().string();
}

UiRun start_ui(const scenario::Scenario& s, const station::StationOptions& options, const link::LinkProfile& link,
               const UiOptions& o) {
  const OperatorKind kind = operator_for(s, o.operator_kind);
  if (o.input != "browser" && o.input != "spacemouse") {
    throw std::invalid_argument("--input: unknown input '" + o.input + "' (expected browser or spacemouse)");
  }
  UiRun run;
  if (o.input == "spacemouse") {
    if (kind != OperatorKind::kHuman) throw std::invalid_argument("--input spacemouse: the scripted operator drives this session (use --operator human)");
    std::string why;
    run.device = master::SpaceMouseSource::open({}, &why);
    if (!run.device) {
      throw std::invalid_argument("--input spacemouse: no SpaceMouse: " + why +
                                  " (install libspnav0 and spacenavd, plug the device in, start spacenavd)");
    }
  }
  ServerOptions so;
  so.address = o.address;
  so.port = o.port;
  so.token = o.token;
  so.assets_dir = o.assets_dir.empty() ? default_assets_dir() : o.assets_dir;
  if (!std::filesystem::exists(std::filesystem::path(so.assets_dir) / "index.html")) {
    throw std::runtime_error("the browser display is not built: no index.html in " + so.assets_dir +
                             " (scripts/build builds it; it needs Node.js and `npm ci` in web/)");
  }
  run.station = UiStation::make(s, options, kind);
  if (run.device) run.station->set_device(run.device.get());
  run.server = std::make_unique<UiServer>(run.station->display_model(link), so);
  run.station->attach(run.server.get());
  return run;
}

}  // namespace teleprog::ui

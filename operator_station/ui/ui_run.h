#pragma once
// What `operator_station --ui` and `teleprog run --ui` share: the flags' values, the choice of
// operator (a person at the browser, or the scenario's scripted plan watched), the input device,
// and the browser server started on the live session.
//
//   ui::UiRun ui = ui::start_ui(scenario, station::options_for(...), link_profile, ui_options);
//   print ui.server->url(); drive *ui.station like any station::Station.

#include "operator_station/master/source.h"
#include "operator_station/ui/server.h"
#include "operator_station/ui/ui_station.h"

#include <memory>
#include <string>

namespace teleprog::ui {

struct UiOptions {
  bool enabled = false;              ///< --ui
  std::string address = "127.0.0.1"; ///< --ui-address (another than loopback needs a token)
  std::uint16_t port = 8080;         ///< --ui-port (0: any free port)
  std::string token;                 ///< --ui-token
  std::string operator_kind = "auto";  ///< --operator: auto (the plan if any, else a person), human, scripted
  std::string input = "browser";     ///< --input: browser (keys, gamepad, gizmo) or spacemouse
  std::string assets_dir;            ///< the built display ("": default_assets_dir())
};

/// The operator for a scenario: a person unless the scenario has a plan and `operator_kind` is
/// not "human". @throws std::invalid_argument for an unknown kind, or "scripted" without a plan.
OperatorKind operator_for(const scenario::Scenario& scenario, const std::string& operator_kind);

/// The flags that mean something only with --ui (--operator human, --input spacemouse) given
/// without it. @throws std::invalid_argument naming the flag; a no-op when `ui.enabled`.
void check_flags_without_ui(const UiOptions& ui);

/// The built display next to the executables (<executable dir>/../share/teleprog/web).
std::string default_assets_dir();

struct UiRun {
  std::unique_ptr<master::SpaceMouseSource> device;
  std::unique_ptr<UiStation> station;
  std::unique_ptr<UiServer> server;
};

/// The live session with its operator and the browser server on it.
/// @throws std::invalid_argument naming the flag (operator, input, address/token), and with the
/// reason when --input spacemouse finds no libspnav or no spacenavd; std::runtime_error when the
/// display was not built (no index.html in the assets) or the port cannot be bound.
UiRun start_ui(const scenario::Scenario& scenario, const station::StationOptions& options,
               const link::LinkProfile& link, const UiOptions& ui);

}  // namespace teleprog::ui

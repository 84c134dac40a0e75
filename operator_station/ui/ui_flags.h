#pragma once
// The browser display's flags, the same on operator_station and `teleprog run` (CLI11: include
// from main files only, as common/runtime/cli.h).
#include "operator_station/ui/ui_run.h"

#include <CLI/CLI.hpp>

namespace teleprog::ui {

inline void add_ui_flags(CLI::App& app, UiOptions& ui) {
  app.add_flag("--ui", ui.enabled,
               "Serve the browser display on the live session (prints its URL; docs/ui_protocol.md); in-process "
               "runs are then paced at wall-clock time");
  app.add_option("--ui-port", ui.port, "Display: HTTP/WebSocket port")->check(CLI::Range(0, 65535));
  app.add_option("--ui-address", ui.address, "Display: address to bind (not loopback: needs --ui-token)");
  app.add_option("--ui-token", ui.token, "Display: a token every connection must present");
  app.add_option("--operator", ui.operator_kind, "Display: auto (the plan if any, else a person), human, scripted")
      ->check(CLI::IsMember({"auto", "human", "scripted"}));
  app.add_option("--input", ui.input, "Display: browser (keys, gamepad, gizmo) or spacemouse (libspnav + spacenavd)")
      ->check(CLI::IsMember({"browser", "spacemouse"}));
}

}  // namespace teleprog::ui

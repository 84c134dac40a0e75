// Uplinked bytes per second of task for the scripted slide-and-pivot sequence (approach, contact,
// slide 0.1 m, pivot 0.3 rad, leave; 30 Hz samples) when the station sends the generated
// symbolic command streams (seed §8), versus streaming 6-DOF setpoints at 30 Hz (the
// conventional bilateral alternative), and whether the streams fit an 80 bit/s acoustic modem
// (the low end of the 80-5400 bit/s range, configs/links/acoustic_1mile.yaml).
//
// Sizes are transport::estimate_wire_size: CDR with worst-case padding of the header, and the
// commands as the packed body of common/transport/command_codec.h (exact). A setpoint message is
// sized by the same rules: 4 bytes encapsulation, the header (source "station": 4 + 7 + 1 + 3,
// seq 8, sent_s 8, 4 padding) and six doubles. Neither counts the link's per-message framing.
//
// Usage: cmdgen_uplink_bench [--streams]   (--streams also prints every stream's text)

#include "common/lang/printer.h"
#include "common/lang/validator.h"
#include "common/lang/wire.h"
#include "common/transport/messages.h"
#include "operator_station/cmdgen/command_generator.h"
#include "tests/operator_station/cmdgen/scripted_history.h"

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

using namespace teleprog;

constexpr double kSetpointHz = 30.0;
constexpr double kModemBitsPerS = 80.0;

std::size_t setpoint_message_bytes() {
  const std::string source = "station";
  const std::size_t header = (4 + source.size() + 1 + 3) + 8 + 8 + 4;
  return 4 + header + 6 * 8;
}

struct Result {
  std::size_t streams = 0, commands = 0, wire_bytes = 0, text_bytes = 0;
  bool valid = false;
  std::string text;
  std::vector<std::string> per_stream;
};

Result generate(const cmdgen::testing::ScriptedTask& task, const cmdgen::GeneratorConfig& config) {
  cmdgen::CommandGenerator gen(config);
  std::vector<cmdgen::GeneratedStream> streams;
  for (const auto& s : task.samples)
    for (auto& g : gen.step(s)) streams.push_back(std::move(g));
  if (auto g = gen.flush()) streams.push_back(std::move(*g));
  const lang::Program program = cmdgen::to_program(streams);
  Result r;
  r.streams = streams.size();
  r.valid = lang::validate(program).empty();
  r.text = lang::print(program);
  r.text_bytes = r.text.size();
  for (std::size_t i = 0; i < program.streams.size(); ++i) {
    transport::CommandStream msg = lang::to_wire(program.streams[i]);
    msg.header.source = "station";
    msg.header.seq = i + 1;
    msg.header.sent_s = streams[i].t_end_s;
    const std::size_t bytes = transport::estimate_wire_size(transport::Message{msg});
    r.wire_bytes += bytes;
    r.commands += msg.commands.size();
    char line[160];
    std::snprintf(line, sizeof line, "  stream %2zu  %5.2f-%5.2f s  %-15s %2zu commands %5zu bytes",
                  i + 1, streams[i].t_begin_s, streams[i].t_end_s, cmdgen::to_string(streams[i].end),
                  msg.commands.size(), bytes);
    r.per_stream.push_back(line);
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const bool show_streams = argc > 1 && std::strcmp(argv[1], "--streams") == 0;
  const auto task = cmdgen::testing::slide_and_pivot_history(7, 30.0);
  const double T = task.duration_s;
  const double setpoint_Bps = static_cast<double>(setpoint_message_bytes()) * kSetpointHz;
  std::printf("Scripted slide-and-pivot task: %zu samples at 30 Hz, %.2f s of task\n",
              task.samples.size(), T);
  std::printf("6-DOF setpoints at 30 Hz: %zu bytes/message -> %.0f bytes/s (%.0f bit/s)\n\n",
              setpoint_message_bytes(), setpoint_Bps, 8 * setpoint_Bps);
  std::printf("%-22s %7s %8s %10s %9s %9s %10s %8s %7s\n", "max stream time", "streams",
              "commands", "wire bytes", "bytes/s", "bit/s", "ratio", "80 bit/s", "valid");
  bool all_valid = true;
  Result shown;
  for (double max_s : {1.1, 2.0, 5.0, 1e9}) {
    cmdgen::GeneratorConfig config;
    config.max_stream_s = max_s;
    const Result r = generate(task, config);
    all_valid = all_valid && r.valid;
    const double Bps = static_cast<double>(r.wire_bytes) / T;
    char name[32];
    if (max_s > 1e6) std::snprintf(name, sizeof name, "none (contacts only)");
    else std::snprintf(name, sizeof name, "%.1f s%s", max_s, max_s == 2.0 ? " (default)" : "");
    std::printf("%-22s %7zu %8zu %10zu %9.1f %9.0f   1/%-6.1f %8s %7s\n", name, r.streams,
                r.commands, r.wire_bytes, Bps, 8 * Bps, setpoint_Bps / Bps,
                8 * Bps <= kModemBitsPerS ? "fits" : "no", r.valid ? "yes" : "NO");
    if (max_s == 2.0) shown = r;
  }
  std::printf("\nDefault configuration, per stream:\n");
  for (const auto& l : shown.per_stream) std::printf("%s\n", l.c_str());
  const double text_Bps = static_cast<double>(shown.text_bytes) / T;
  std::printf("Text form (--commands-out): %zu bytes, %.1f bytes/s = %.0f bit/s\n",
              shown.text_bytes, text_Bps, 8 * text_Bps);
  const double Bps = static_cast<double>(shown.wire_bytes) / T;
  std::printf("Time to send the default streams over 80 bit/s: %.0f s for %.1f s of task\n",
              8.0 * static_cast<double>(shown.wire_bytes) / kModemBitsPerS, T);
  std::printf("Ratio commands/setpoints (default): %.4f = 1/%.1f (goal <= 1/50: %s)\n",
              Bps / setpoint_Bps, setpoint_Bps / Bps, Bps * 50 <= setpoint_Bps ? "met" : "not met");
  if (show_streams) std::printf("\n%s", shown.text.c_str());
  return all_valid ? 0 : 1;
}

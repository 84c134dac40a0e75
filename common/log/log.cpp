#include "common/log/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <stdexcept>

namespace teleprog::log {
namespace {
std::shared_ptr<spdlog::logger> make_logger(const std::string& component) {
  auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto result = std::make_shared<spdlog::logger>(component, sink);
  result->set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
  result->set_level(spdlog::level::info);
  return result;
}
std::shared_ptr<spdlog::logger>& instance() {
  static std::shared_ptr<spdlog::logger> logger_ptr = make_logger("teleprog");
  return logger_ptr;
}
}  // namespace

spdlog::logger& logger() { return *instance(); }

void set_level(const std::string& level_name) {
  const auto level = spdlog::level::from_str(level_name);
  if (level == spdlog::level::off && level_name != "off") {
    throw std::invalid_argument("unknown log level '" + level_name +
                                "' (expected trace, debug, info, warn, error, critical or off)");
  }
  instance()->set_level(level);
}

void set_component(const std::string& component) {
  const auto level = instance()->level();
  instance() = make_logger(component);
  instance()->set_level(level);
}

}  // namespace teleprog::log

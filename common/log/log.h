#pragma once
// The one logger of the project. Libraries log through here and never print.

#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace teleprog::log {

/// The process-wide logger (stderr, "[time] [level] [component] message").
spdlog::logger& logger();

/// Sets the level by name: trace, debug, info, warn, error, critical, off.
/// @throws std::invalid_argument naming the level when it is not one of those.
void set_level(const std::string& level_name);

/// Names this process in every line (e.g. "station", "workcell", "link").
void set_component(const std::string& component);

/// True when debug lines are written: callers that build a message with work of their own (a
/// trace in a real-time loop) check this first.
inline bool debug_enabled() { return logger().should_log(spdlog::level::debug); }

template <typename... Args>
void trace(spdlog::format_string_t<Args...> fmt, Args&&... args) {
  logger().trace(fmt, std::forward<Args>(args)...);
}
template <typename... Args>
void debug(spdlog::format_string_t<Args...> fmt, Args&&... args) {
  logger().debug(fmt, std::forward<Args>(args)...);
}
template <typename... Args>
void info(spdlog::format_string_t<Args...> fmt, Args&&... args) {
  logger().info(fmt, std::forward<Args>(args)...);
}
template <typename... Args>
void warn(spdlog::format_string_t<Args...> fmt, Args&&... args) {
  logger().warn(fmt, std::forward<Args>(args)...);
}
template <typename... Args>
void error(spdlog::format_string_t<Args...> fmt, Args&&... args) {
  logger().error(fmt, std::forward<Args>(args)...);
}

}  // namespace teleprog::log

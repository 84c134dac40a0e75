#include "common/runtime/process.h"

#include "common/log/log.h"
#include "common/runtime/runtime.h"

namespace teleprog::runtime {

void start_process(const std::string& component, const ProcessOptions& o) {
  log::set_component(component);
  log::set_level(o.log_level);
  install_stop_handlers();
  if (o.rt_priority > 0 && !try_realtime_priority(o.rt_priority)) {
    log::warn("cannot run under SCHED_FIFO priority {}; timing may suffer under load", o.rt_priority);
  }
}

bool should_stop(const ProcessOptions& o, double start_s, double now_s) {
  return stop_requested() || (o.duration_s > 0 && now_s - start_s >= o.duration_s);
}

}  // namespace teleprog::runtime

#include "operator_station/master/source.h"

#include <dlfcn.h>

namespace teleprog::master {

bool ScriptedSource::poll(HandleSample& out) {
  while (segment_ < segments_.size() && done_in_segment_ >= segments_[segment_].cycles) {
    ++segment_;
    done_in_segment_ = 0;
  }
  if (segment_ >= segments_.size()) return false;
  out = segments_[segment_].sample;
  ++done_in_segment_;
  return true;
}

void EventSource::push(const HandleSample& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_ = s;
  has_ = true;
}

bool EventSource::poll(HandleSample& out) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!has_) return false;
  out = last_;
  return true;
}

// Layout of libspnav's public event union (spnav.h, stable since 0.2).
namespace {
enum { kSpnavEventMotion = 1, kSpnavEventButton = 2 };
struct SpnavMotion {
  int type;
  int x, y, z;
  int rx, ry, rz;
  unsigned int period;
  int* data;
};
struct SpnavButton {
  int type;
  int press;
  int bnum;
};
union SpnavEvent {
  int type;
  SpnavMotion motion;
  SpnavButton button;
  char reserve[64];  // later versions add event kinds; keep room
};
}  // namespace

struct SpaceMouseSource::Api {
  void* handle = nullptr;
  int (*open)() = nullptr;
  int (*close)() = nullptr;
  int (*poll_event)(SpnavEvent*) = nullptr;
};

std::unique_ptr<SpaceMouseSource> SpaceMouseSource::open(const Options& options, std::string* why) {
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return std::unique_ptr<SpaceMouseSource>();
  };
  void* h = dlopen(options.library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) h = dlopen("libspnav.so", RTLD_NOW | RTLD_LOCAL);
  if (!h) return fail("libspnav not found (" + options.library + ")");
  auto api = std::make_unique<Api>();
  api->handle = h;
  api->open = reinterpret_cast<int (*)()>(dlsym(h, "spnav_open"));
  api->close = reinterpret_cast<int (*)()>(dlsym(h, "spnav_close"));
  api->poll_event = reinterpret_cast<int (*)(SpnavEvent*)>(dlsym(h, "spnav_poll_event"));
  if (!api->open || !api->close || !api->poll_event) {
    dlclose(h);
    return fail("libspnav lacks spnav_open/spnav_close/spnav_poll_event");
  }
  if (api->open() == -1) {
    dlclose(h);
    return fail("spnav_open failed: spacenavd not running or no device");
  }
  std::unique_ptr<SpaceMouseSource> s(new SpaceMouseSource());
  s->api_ = std::move(api);
  s->options_ = options;
  return s;
}

SpaceMouseSource::~SpaceMouseSource() {
  if (api_ && api_->handle) {
    api_->close();
    dlclose(api_->handle);
  }
}

Wrench SpaceMouseSource::to_wrench(const int counts[6], const Options& o) {
  const double fs = o.force_full_scale_N / o.counts_full_scale;
  const double ts = o.torque_full_scale_Nm / o.counts_full_scale;
  Wrench w;
  w.f = o.R_HS * (fs * Vector3(counts[0], counts[1], counts[2]));
  w.tau = o.R_HS * (ts * Vector3(counts[3], counts[4], counts[5]));
  return w;
}

bool SpaceMouseSource::poll(HandleSample& out) {
  SpnavEvent ev{};
  while (api_->poll_event(&ev) > 0) {
    if (ev.type == kSpnavEventMotion) {
      const int c[6] = {ev.motion.x, ev.motion.y, ev.motion.z, ev.motion.rx, ev.motion.ry, ev.motion.rz};
      last_.wrench_H = to_wrench(c, options_);
    } else if (ev.type == kSpnavEventButton && ev.button.bnum >= 0 && ev.button.bnum < 32) {
      const std::uint32_t bit = 1u << static_cast<unsigned>(ev.button.bnum);
      last_.buttons = ev.button.press ? (last_.buttons | bit) : (last_.buttons & ~bit);
    }
  }
  out = last_;
  return true;
}

}  // namespace teleprog::master

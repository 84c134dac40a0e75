#pragma once
// Input sources behind one interface (§4.3): scripted wrenches (scenario plans), events pushed by
// a UI (browser, later issue), and a 3Dconnexion SpaceMouse through libspnav/spacenavd, loaded
// with dlopen at run time (no build dependency; absent library or daemon = not available).

#include "operator_station/master/input.h"

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace teleprog::master {

/// One reading of the handle.
struct HandleSample {
  Wrench wrench_H;             ///< in the handle frame H
  std::uint32_t buttons = 0;   ///< bit i: button i pressed (mode selection, clutch)
};

class InputSource {
 public:
  virtual ~InputSource() = default;
  /// The latest reading; false when the source has nothing (the loop then uses a zero wrench).
  virtual bool poll(HandleSample& out) = 0;
  virtual std::string name() const = 0;
};

/// A list of (count, sample) segments played one sample per poll, then zero wrenches.
class ScriptedSource : public InputSource {
 public:
  struct Segment {
    int cycles = 1;
    HandleSample sample;
  };
  explicit ScriptedSource(std::vector<Segment> segments) : segments_(std::move(segments)) {}
  bool poll(HandleSample& out) override;
  std::string name() const override { return "scripted"; }
  bool finished() const { return segment_ >= segments_.size(); }

 private:
  std::vector<Segment> segments_;
  std::size_t segment_ = 0;
  int done_in_segment_ = 0;
};

/// Holds the last sample pushed by another thread (a UI); poll() returns it until replaced.
/// Thread-safe.
class EventSource : public InputSource {
 public:
  void push(const HandleSample& s);
  bool poll(HandleSample& out) override;
  std::string name() const override { return "events"; }

 private:
  std::mutex mutex_;
  HandleSample last_;
  bool has_ = false;
};

/// SpaceMouse via libspnav (spnav_open / spnav_poll_event / spnav_close) resolved with dlopen.
class SpaceMouseSource : public InputSource {
 public:
  /// Full scale: a raw axis count of `counts_full_scale` maps to `force_full_scale_N` (and
  /// `torque_full_scale_Nm`). The SpaceMouse axes (x right, y up, z towards the user) are
  /// remapped to a right-handed handle frame H by R_HS.
  struct Options {
    double counts_full_scale = 350.0;
    double force_full_scale_N = 10.0;
    double torque_full_scale_Nm = 0.5;
    Matrix3 R_HS = Matrix3::Identity();
    std::string library = "libspnav.so.0";
  };
  /// nullptr when the library or the daemon is not available; `why` receives the reason.
  static std::unique_ptr<SpaceMouseSource> open(const Options& options, std::string* why);
  ~SpaceMouseSource() override;
  bool poll(HandleSample& out) override;
  std::string name() const override { return "spacemouse"; }

  /// Converts one raw motion event (counts) to a wrench in H (exposed for tests).
  static Wrench to_wrench(const int counts[6], const Options& options);

 private:
  SpaceMouseSource() = default;
  struct Api;
  std::unique_ptr<Api> api_;
  Options options_;
  HandleSample last_;
};

}  // namespace teleprog::master

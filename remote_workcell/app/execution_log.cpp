#include "remote_workcell/app/execution_log.h"

#include <Eigen/Geometry>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace teleprog::workcell {

ExecutionLog::ExecutionLog(const std::string& path) : path_(path) {
  if (path.empty()) return;
  file_ = std::fopen(path.c_str(), "a");
  if (file_ == nullptr) throw std::runtime_error("cannot open the execution log '" + path + "'");
  append(Event::kBoot, 0);
}

ExecutionLog::~ExecutionLog() {
  if (file_ != nullptr) std::fclose(file_);
}

void ExecutionLog::write(const std::string& line) {
  if (file_ == nullptr) return;
  std::fputs(line.c_str(), file_);
  std::fflush(file_);  // written before the message it precedes leaves
}

void ExecutionLog::append(Event event, std::uint64_t seq, std::uint64_t stream_id, std::uint32_t index) {
  if (file_ == nullptr) return;
  std::string line(1, static_cast<char>(event));
  if (event != Event::kBoot) line += " " + std::to_string(seq);
  if (event == Event::kReceived) line += " " + std::to_string(stream_id) + " " + std::to_string(index);
  write(line + "\n");
}

void ExecutionLog::physical(const robot::Joints& q, double opening_m,
                            const std::map<std::string, geometry::Pose>& objects) {
  if (file_ == nullptr) return;
  std::ostringstream out;
  out.precision(17);
  out << "P";
  for (int i = 0; i < 6; ++i) out << " " << q[i];
  out << " " << opening_m;
  for (const auto& [name, X] : objects) {
    const Eigen::Quaterniond r(X.linear());
    out << " " << name << " " << X.translation().x() << " " << X.translation().y() << " " << X.translation().z()
        << " " << r.w() << " " << r.x() << " " << r.y() << " " << r.z();
  }
  write(out.str() + "\n");
}

std::vector<std::uint64_t> ExecutionReplay::open() const {
  std::vector<std::uint64_t> out;
  for (const auto& [seq, c] : commands) {
    if (c.final_event == 0) out.push_back(seq);
  }
  return out;
}

namespace {

void read_physical(std::istringstream& in, ExecutionReplay& r, const std::string& where) {
  robot::Joints q;
  for (int i = 0; i < 6; ++i) {
    if (!(in >> q[i])) throw std::runtime_error(where + ": P: expected 6 joint angles and an opening");
  }
  if (!(in >> r.opening_m)) throw std::runtime_error(where + ": P: expected the gripper opening");
  r.q = q;
  r.objects.clear();
  std::string name;
  while (in >> name) {
    double x, y, z, w, qx, qy, qz;
    if (!(in >> x >> y >> z >> w >> qx >> qy >> qz)) {
      throw std::runtime_error(where + ": P: object '" + name + "' needs a position and a quaternion");
    }
    geometry::Pose X = geometry::Pose::Identity();
    X.translation() = geometry::Vector3(x, y, z);
    X.linear() = Eigen::Quaterniond(w, qx, qy, qz).normalized().toRotationMatrix();
    r.objects[name] = X;
  }
}

}  // namespace

ExecutionReplay replay_execution_log(const std::string& path) {
  ExecutionReplay r;
  std::ifstream in(path);
  if (!in) return r;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = path + ":" + std::to_string(number);
    std::istringstream fields(line);
    char event = 0;
    if (!(fields >> event)) continue;  // an empty line (a torn last write)
    if (event == 'B') {
      ++r.boots;
      continue;
    }
    if (event == 'P') {
      read_physical(fields, r, where);
      continue;
    }
    std::uint64_t seq = 0;
    if (!(fields >> seq)) throw std::runtime_error(where + ": " + event + ": expected a seq");
    if (event == 'A') {
      if (seq > 0) r.delivered_through = seq - 1;
      continue;
    }
    ExecutionReplay::Command& c = r.commands[seq];
    switch (event) {
      case 'R':
        if (!(fields >> c.stream_id >> c.index)) throw std::runtime_error(where + ": R: expected stream and index");
        r.delivered_through = std::max(r.delivered_through, seq);
        break;
      case 'S':
        c.started = true;
        ++r.executions[seq];
        break;
      case 'D':
        if (!c.started) ++r.executions[seq];
        c.final_event = 'D';
        break;
      case 'F':
      case 'X':
      case 'J': c.final_event = event; break;
      default: throw std::runtime_error(where + ": unknown event '" + std::string(1, event) + "'");
    }
  }
  return r;
}

}  // namespace teleprog::workcell

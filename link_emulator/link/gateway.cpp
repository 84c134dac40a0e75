#include "link_emulator/link/gateway.h"

#include <stdexcept>

namespace teleprog::link {

transport::FrameFormat link_frame_format(const LinkProfile& profile, transport::Direction direction) {
  switch (direction) {
    case transport::Direction::kUplink: return transport::frame_format_for(profile.uplink.bandwidth_bps);
    case transport::Direction::kDownlink: return transport::frame_format_for(profile.downlink.bandwidth_bps);
    case transport::Direction::kLocal: break;
  }
  throw std::invalid_argument("link_frame_format: the local direction crosses no link");
}

std::size_t frame_bytes(const transport::LinkFrame& frame, const transport::Message& message,
                        const FullFrameSize& full_size) {
  if (const auto* c = std::get_if<transport::CompactFrame>(&frame)) return c->bytes.size();
  return full_size(message);
}

}  // namespace teleprog::link

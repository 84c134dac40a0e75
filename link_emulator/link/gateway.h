#pragma once
// What the two gateways of the modelled link (the DDS link emulator and the in-memory link) share:
// how a direction frames its messages and what a frame is charged. A direction of at most
// transport::kCompactFramingMaxBps sends compact frames (common/transport/compact_frame.h), any
// other the full ones (common/transport/link_frame.h); both gateways and both sites (which
// estimate what they queue) decide it from the profile the same way.

#include "common/link_profile/link_profile.h"
#include "common/transport/link_frame.h"

#include <cstddef>
#include <functional>

namespace teleprog::link {

/// Bytes of a message's full frame (dds::link_frame_size, transport::estimate_wire_size).
using FullFrameSize = std::function<std::size_t(const transport::Message&)>;

/// The frame format of one direction of `profile`. @throws std::invalid_argument for kLocal.
transport::FrameFormat link_frame_format(const LinkProfile& profile, transport::Direction direction);

/// The payload bytes the link charges for `frame` (the frame of `message`): a compact frame its
/// bytes, a full frame `full_size(message)`.
std::size_t frame_bytes(const transport::LinkFrame& frame, const transport::Message& message,
                        const FullFrameSize& full_size);

}  // namespace teleprog::link

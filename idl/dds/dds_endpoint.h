#pragma once
// Fast DDS adapter of transport::Endpoint. Fast DDS headers stay in the .cpp (pimpl).

#include "common/transport/link_frame.h"
#include "common/transport/transport.h"
#include "idl/dds/security.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::dds {

struct EndpointOptions {
  int domain_id = 0;
  std::string participant_name = "teleprog";
  /// Fast DDS XML profiles file (configs/dds/*.xml) holding the participant profile
  /// `participant_profile` and the data writer/reader profiles `teleprog_writer`/`teleprog_reader`.
  std::string profiles_file;
  std::string participant_profile = "teleprog_participant";
  std::vector<transport::Topic> publish;
  std::vector<transport::Topic> subscribe;
  /// When set, every received message is handed here on the DDS listener thread instead of being
  /// queued for take(); used by the link emulator to stamp arrivals without delay.
  std::function<void(transport::Message&&)> on_message;
  /// DDS Security credentials (idl/dds/security.h): when set, the participant authenticates,
  /// is access-controlled and encrypts as the signed governance says; none: plain DDS.
  std::optional<SecurityFiles> security;
};

/// Topics each role publishes and subscribes (docs/architecture.md §1).
std::vector<transport::Topic> topics_of(transport::Direction direction);

/// One DDS participant on one domain with a writer per published topic and a reader per
/// subscribed topic (reliable, transient-local, as the XML profile says).
class DdsEndpoint final : public transport::Endpoint {
 public:
  /// @throws std::runtime_error naming the domain, profile file and what failed.
  explicit DdsEndpoint(EndpointOptions options);
  ~DdsEndpoint() override;
  DdsEndpoint(const DdsEndpoint&) = delete;
  DdsEndpoint& operator=(const DdsEndpoint&) = delete;

  /// Publishes on the message's topic; false (and a log line) if this endpoint does not publish
  /// that topic or the write failed.
  bool publish(const transport::Message& message) override;
  std::vector<transport::Message> take() override;

  /// Waits until every writer has a matched reader and every reader a matched writer (link
  /// statistics excepted: only the emulator publishes them), or timeout.
  bool wait_for_peers(double timeout_s) const;
  /// Count of messages received that failed validation (bounds, enums) and were dropped.
  std::uint64_t rejected_messages() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Exact CDR-serialised size in bytes (including the 4-byte encapsulation) of a message as its
/// IDL type on a DDS domain (a command stream typed down to every argument).
std::size_t serialized_size(const transport::Message& message);

/// Bytes a message occupies on the modelled link: the exact CDR size (encapsulation included) of
/// its link frame (common/transport/link_frame.h): a command stream as idl/teleprog.idl's
/// CommandStreamFrame (header + packed body), any other message as its IDL type. What the link
/// emulator and the in-memory link charge against the bandwidth, and what the station counts
/// as uplink bytes (SupervisorConfig::wire_size).
/// @throws std::invalid_argument when a stream does not fit a frame (transport::pack_for_link).
std::size_t link_frame_size(const transport::Message& message);
/// The bytes of the message's frame in `format`: link_frame_size for kFull, the compact frame's
/// bytes (transport::compact_frame_size) for kCompact.
std::size_t link_frame_bytes(const transport::Message& message, transport::FrameFormat format);

}  // namespace teleprog::dds

#include "idl/dds/dds_endpoint.h"

#include "common/log/log.h"
#include "idl/dds/convert.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastrtps/rtps/common/SerializedPayload.h>

#include <array>
#include <chrono>
#include <deque>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace teleprog::dds {
namespace fdds = eprosima::fastdds::dds;
using transport::Message;
using transport::Topic;

namespace {

std::mutex g_profiles_mutex;
std::set<std::string> g_loaded_profiles;

void load_profiles_once(const std::string& file) {
  std::lock_guard<std::mutex> lock(g_profiles_mutex);
  if (g_loaded_profiles.count(file) != 0) return;
  if (file.empty()) throw std::runtime_error("no DDS profiles file given (--dds-profile)");
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) !=
      ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot load DDS profiles file '" + file + "'");
  }
  g_loaded_profiles.insert(file);
}

// The participant of the profile, with the security plugins' properties when credentials are
// given. Fast DDS only says "initialization error" when they are refused: name what to check.
fdds::DomainParticipant* create_participant(const EndpointOptions& o, const std::string& where) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  const auto domain = static_cast<fdds::DomainId_t>(o.domain_id);
  if (!o.security) return factory->create_participant_with_profile(domain, o.participant_profile);
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(o.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("no participant profile on " + where);
  }
  for (const auto& [name, value] : security_properties(*o.security)) {
    qos.properties().properties().emplace_back(name, value);
  }
  fdds::DomainParticipant* participant = factory->create_participant(domain, qos);
  if (participant == nullptr) {
    throw std::runtime_error("DDS Security refused the credentials of '" + o.participant_name + "' on " + where +
                             " (certificate " + o.security->certificate +
                             "): check that certificate, governance and permissions come from the same CA "
                             "(scripts/make-certs DIR) and that the permissions name this certificate's subject");
  }
  return participant;
}

// Per-topic machinery, typed once per message alternative.
struct Channel {
  virtual ~Channel() = default;
  virtual bool write(const Message& message) = 0;
  fdds::Topic* topic = nullptr;
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* reader = nullptr;
};

template <typename T>
struct TypedChannel final : Channel, fdds::DataReaderListener {
  using Idl = typename IdlOf<T>::Type;
  std::function<void(Message&&)> deliver;
  std::function<void()> rejected;

  bool write(const Message& message) override {
    if (writer == nullptr) return false;
    try {
      Idl sample = to_idl(std::get<T>(message));
      return writer->write(&sample);
    } catch (const std::invalid_argument& e) {
      log::error("not sent: {}", e.what());
      return false;
    }
  }

  void on_data_available(fdds::DataReader* r) override {
    Idl sample;
    fdds::SampleInfo info;
    while (r->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      try {
        deliver(Message{from_idl(sample)});
      } catch (const std::invalid_argument& e) {
        log::warn("dropped an invalid {} sample: {}", transport::topic_name(transport::topic_of(Message{T{}})),
                  e.what());
        rejected();
      }
    }
  }
};

template <typename T>
std::size_t typed_serialized_size(const T& value) {
  // A type support computes its maximum size on construction: build it once per type.
  static thread_local typename IdlOf<T>::Support support;
  auto sample = to_idl(value);
  const uint32_t bound = support.getSerializedSizeProvider(&sample)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(bound);
  if (!support.serialize(&sample, &payload)) return bound;
  return payload.length;
}

std::unique_ptr<Channel> make_channel(Topic topic) {
  switch (topic) {
    case Topic::kCommandStream: return std::make_unique<TypedChannel<transport::CommandStream>>();
    case Topic::kCommandStatus: return std::make_unique<TypedChannel<transport::CommandStatus>>();
    case Topic::kWorkcellState: return std::make_unique<TypedChannel<transport::WorkcellState>>();
    case Topic::kEnvironmentUpdate:
      return std::make_unique<TypedChannel<transport::EnvironmentUpdate>>();
    case Topic::kAlert: return std::make_unique<TypedChannel<transport::Alert>>();
    case Topic::kOperatorControl: return std::make_unique<TypedChannel<transport::OperatorControl>>();
    case Topic::kLinkStatistics: return std::make_unique<TypedChannel<transport::LinkStatistics>>();
  }
  throw std::logic_error("unknown topic");
}

template <typename T>
fdds::TypeSupport type_support() {
  return fdds::TypeSupport(new typename IdlOf<T>::Support());
}

fdds::TypeSupport make_type_support(Topic topic) {
  switch (topic) {
    case Topic::kCommandStream: return type_support<transport::CommandStream>();
    case Topic::kCommandStatus: return type_support<transport::CommandStatus>();
    case Topic::kWorkcellState: return type_support<transport::WorkcellState>();
    case Topic::kEnvironmentUpdate: return type_support<transport::EnvironmentUpdate>();
    case Topic::kAlert: return type_support<transport::Alert>();
    case Topic::kOperatorControl: return type_support<transport::OperatorControl>();
    case Topic::kLinkStatistics: return type_support<transport::LinkStatistics>();
  }
  throw std::logic_error("unknown topic");
}

fdds::DataReaderListener* listener_of(Channel* channel, Topic topic) {
  switch (topic) {
    case Topic::kCommandStream: return static_cast<TypedChannel<transport::CommandStream>*>(channel);
    case Topic::kCommandStatus: return static_cast<TypedChannel<transport::CommandStatus>*>(channel);
    case Topic::kWorkcellState: return static_cast<TypedChannel<transport::WorkcellState>*>(channel);
    case Topic::kEnvironmentUpdate:
      return static_cast<TypedChannel<transport::EnvironmentUpdate>*>(channel);
    case Topic::kAlert: return static_cast<TypedChannel<transport::Alert>*>(channel);
    case Topic::kOperatorControl: return static_cast<TypedChannel<transport::OperatorControl>*>(channel);
    case Topic::kLinkStatistics: return static_cast<TypedChannel<transport::LinkStatistics>*>(channel);
  }
  return nullptr;
}

template <typename T>
void set_hooks(Channel* channel, std::function<void(Message&&)> deliver, std::function<void()> rejected) {
  auto* typed = static_cast<TypedChannel<T>*>(channel);
  typed->deliver = std::move(deliver);
  typed->rejected = std::move(rejected);
}

void set_hooks_for(Topic topic, Channel* channel, std::function<void(Message&&)> deliver,
                   std::function<void()> rejected) {
  switch (topic) {
    case Topic::kCommandStream: set_hooks<transport::CommandStream>(channel, deliver, rejected); break;
    case Topic::kCommandStatus: set_hooks<transport::CommandStatus>(channel, deliver, rejected); break;
    case Topic::kWorkcellState: set_hooks<transport::WorkcellState>(channel, deliver, rejected); break;
    case Topic::kEnvironmentUpdate: set_hooks<transport::EnvironmentUpdate>(channel, deliver, rejected); break;
    case Topic::kAlert: set_hooks<transport::Alert>(channel, deliver, rejected); break;
    case Topic::kOperatorControl: set_hooks<transport::OperatorControl>(channel, deliver, rejected); break;
    case Topic::kLinkStatistics: set_hooks<transport::LinkStatistics>(channel, deliver, rejected); break;
  }
}

}  // namespace

std::vector<Topic> topics_of(transport::Direction direction) {
  std::vector<Topic> result;
  for (std::size_t i = 0; i < transport::kTopicCount; ++i) {
    const auto topic = static_cast<Topic>(i);
    if (transport::direction_of(topic) == direction) result.push_back(topic);
  }
  return result;
}

struct DdsEndpoint::Impl {
  EndpointOptions options;
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  std::array<std::unique_ptr<Channel>, transport::kTopicCount> channels;
  mutable std::mutex mutex;
  std::deque<Message> inbox;
  std::uint64_t rejected = 0;

  Channel& channel(Topic topic) {
    auto& slot = channels[static_cast<std::size_t>(topic)];
    if (!slot) {
      slot = make_channel(topic);
      fdds::TypeSupport type = make_type_support(topic);
      type.register_type(participant);
      slot->topic = participant->create_topic(transport::topic_name(topic), type.get_type_name(),
                                              fdds::TOPIC_QOS_DEFAULT);
      if (slot->topic == nullptr) {
        throw std::runtime_error(std::string("cannot create DDS topic ") + transport::topic_name(topic));
      }
      set_hooks_for(topic, slot.get(), [this](Message&& m) { on_receive(std::move(m)); },
                    [this] {
                      std::lock_guard<std::mutex> lock(mutex);
                      ++rejected;
                    });
    }
    return *slot;
  }

  void on_receive(Message&& message) {
    if (options.on_message) {
      options.on_message(std::move(message));
      return;
    }
    std::lock_guard<std::mutex> lock(mutex);
    inbox.push_back(std::move(message));
  }

  void destroy() {
    if (participant == nullptr) return;
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    participant = nullptr;
  }
};

DdsEndpoint::DdsEndpoint(EndpointOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  auto& o = impl_->options;
  const std::string where = "DDS domain " + std::to_string(o.domain_id) + " (profiles '" +
                            o.profiles_file + "', participant profile '" + o.participant_profile + "')";
  load_profiles_once(o.profiles_file);
  impl_->participant = create_participant(o, where);
  if (impl_->participant == nullptr) throw std::runtime_error("cannot create participant on " + where);
  try {
    impl_->publisher = impl_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    impl_->subscriber = impl_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (impl_->publisher == nullptr || impl_->subscriber == nullptr) {
      throw std::runtime_error("cannot create publisher/subscriber on " + where);
    }
    for (Topic topic : o.publish) {
      Channel& ch = impl_->channel(topic);
      ch.writer = impl_->publisher->create_datawriter_with_profile(ch.topic, "teleprog_writer");
      if (ch.writer == nullptr) {
        throw std::runtime_error(std::string("cannot create writer for ") + transport::topic_name(topic) +
                                 " on " + where + " (data_writer profile 'teleprog_writer')");
      }
    }
    for (Topic topic : o.subscribe) {
      Channel& ch = impl_->channel(topic);
      ch.reader = impl_->subscriber->create_datareader_with_profile(
          ch.topic, "teleprog_reader", listener_of(&ch, topic));
      if (ch.reader == nullptr) {
        throw std::runtime_error(std::string("cannot create reader for ") + transport::topic_name(topic) +
                                 " on " + where + " (data_reader profile 'teleprog_reader')");
      }
    }
  } catch (...) {
    impl_->destroy();
    throw;
  }
}

DdsEndpoint::~DdsEndpoint() { impl_->destroy(); }

bool DdsEndpoint::publish(const Message& message) {
  const Topic topic = transport::topic_of(message);
  auto& slot = impl_->channels[static_cast<std::size_t>(topic)];
  if (!slot || slot->writer == nullptr) {
    log::error("this endpoint does not publish {}", transport::topic_name(topic));
    return false;
  }
  return slot->write(message);
}

std::vector<Message> DdsEndpoint::take() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<Message> result(std::make_move_iterator(impl_->inbox.begin()),
                              std::make_move_iterator(impl_->inbox.end()));
  impl_->inbox.clear();
  return result;
}

bool DdsEndpoint::wait_for_peers(double timeout_s) const {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    bool all = true;
    for (std::size_t i = 0; i < impl_->channels.size(); ++i) {
      const auto& ch = impl_->channels[i];
      // Link statistics are optional (only the emulator publishes them): not a peer requirement.
      if (!ch || static_cast<Topic>(i) == Topic::kLinkStatistics) continue;
      if (ch->writer != nullptr) {
        fdds::PublicationMatchedStatus status;
        ch->writer->get_publication_matched_status(status);
        all = all && status.current_count > 0;
      }
      if (ch->reader != nullptr) {
        fdds::SubscriptionMatchedStatus status;
        ch->reader->get_subscription_matched_status(status);
        all = all && status.current_count > 0;
      }
    }
    if (all) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::uint64_t DdsEndpoint::rejected_messages() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->rejected;
}

std::size_t serialized_size(const Message& message) {
  return std::visit([](const auto& m) { return typed_serialized_size(m); }, message);
}

std::size_t link_frame_size(const Message& message) {
  if (const auto* stream = std::get_if<transport::CommandStream>(&message)) {
    return typed_serialized_size(transport::pack_for_link(*stream));
  }
  return serialized_size(message);
}

std::size_t link_frame_bytes(const Message& message, transport::FrameFormat format) {
  return format == transport::FrameFormat::kCompact ? transport::compact_frame_size(message) : link_frame_size(message);
}

}  // namespace teleprog::dds

#pragma once
// Domain struct <-> generated IDL type conversions. Internal to the dds adapter and its tests:
// nothing else includes generated types. to_idl throws std::invalid_argument naming the field
// and the offending value for what the IDL cannot carry; from_idl validates the bounds and enum
// ranges fastddsgen 2.3 does not enforce and throws std::invalid_argument naming the field.
//
//   msg::CommandStream typed = dds::to_idl(stream);  // commands as IDL structs (Move{p, o}, ...)
//   transport::CommandStream back = dds::from_idl(typed);

#include "common/transport/link_frame.h"
#include "common/transport/messages.h"
#include "idl/teleprog.h"
#include "idl/teleprogPubSubTypes.h"

#include <fastcdr/exceptions/Exception.h>

namespace teleprog::dds {

/// A generated type support whose deserialize never throws. fastddsgen 2.3's catches only Fast
/// CDR's NotEnoughMemoryException, so a sample with a bad encapsulation (BadParamException) would
/// escape the DataReader's take into the listener thread and terminate the process: any peer
/// allowed to write could crash the station or the workcell with one sample (found by
/// tests/fuzz/fuzz_idl). Returns false instead, and the reader drops the sample.
template <typename Generated>
class Guarded final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

msg::CommandStream to_idl(const transport::CommandStream& m);
msg::CommandStatus to_idl(const transport::CommandStatus& m);
msg::WorkcellState to_idl(const transport::WorkcellState& m);
msg::EnvironmentUpdate to_idl(const transport::EnvironmentUpdate& m);
msg::Alert to_idl(const transport::Alert& m);
msg::OperatorControl to_idl(const transport::OperatorControl& m);
msg::LinkStatistics to_idl(const transport::LinkStatistics& m);

transport::CommandStream from_idl(const msg::CommandStream& m);

/// One command as its construct's IDL struct (convert_command.cpp). Throws for an unknown op
/// and for a count, group or form of arguments the construct's struct cannot carry, naming the
/// field relative to the command ("args.move.o: expected ..., got the word 'edge'"; the stream
/// conversions prefix "CommandStream.commands[i]."); values travel as they are (the workcell's
/// lang::from_wire judges them).
msg::Command to_idl(const transport::WireCommand& command);
/// Throws for an unknown construct or enumerator, naming the field relative to the command.
transport::WireCommand from_idl(const msg::Command& command);

/// A command stream's link frame (the link gateway's form, link_frame.h), for its exact size.
msg::CommandStreamFrame to_idl(const transport::PackedCommandStream& m);
transport::PackedCommandStream from_idl(const msg::CommandStreamFrame& m);
transport::CommandStatus from_idl(const msg::CommandStatus& m);
transport::WorkcellState from_idl(const msg::WorkcellState& m);
transport::EnvironmentUpdate from_idl(const msg::EnvironmentUpdate& m);
transport::Alert from_idl(const msg::Alert& m);
transport::OperatorControl from_idl(const msg::OperatorControl& m);
transport::LinkStatistics from_idl(const msg::LinkStatistics& m);

/// Maps each domain struct to its IDL type and (guarded) type support.
template <typename T> struct IdlOf;
template <> struct IdlOf<transport::CommandStream> { using Type = msg::CommandStream; using Support = Guarded<msg::CommandStreamPubSubType>; };
template <> struct IdlOf<transport::CommandStatus> { using Type = msg::CommandStatus; using Support = Guarded<msg::CommandStatusPubSubType>; };
template <> struct IdlOf<transport::WorkcellState> { using Type = msg::WorkcellState; using Support = Guarded<msg::WorkcellStatePubSubType>; };
template <> struct IdlOf<transport::EnvironmentUpdate> { using Type = msg::EnvironmentUpdate; using Support = Guarded<msg::EnvironmentUpdatePubSubType>; };
template <> struct IdlOf<transport::Alert> { using Type = msg::Alert; using Support = Guarded<msg::AlertPubSubType>; };
template <> struct IdlOf<transport::OperatorControl> { using Type = msg::OperatorControl; using Support = Guarded<msg::OperatorControlPubSubType>; };
template <> struct IdlOf<transport::PackedCommandStream> { using Type = msg::CommandStreamFrame; using Support = Guarded<msg::CommandStreamFramePubSubType>; };
template <> struct IdlOf<transport::LinkStatistics> { using Type = msg::LinkStatistics; using Support = Guarded<msg::LinkStatisticsPubSubType>; };

}  // namespace teleprog::dds

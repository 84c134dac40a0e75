#pragma once
// Domain struct <-> generated IDL type conversions. Internal to the dds adapter and the link
// emulator: nothing else includes generated types. from_idl validates the bounds fastddsgen 2.3
// does not enforce and throws std::invalid_argument naming the field.

#include "common/transport/messages.h"
#include "idl/teleprog.h"
#include "idl/teleprogPubSubTypes.h"

namespace teleprog::dds {

msg::CommandStream to_idl(const transport::CommandStream& m);
msg::CommandStatus to_idl(const transport::CommandStatus& m);
msg::WorkcellState to_idl(const transport::WorkcellState& m);
msg::EnvironmentUpdate to_idl(const transport::EnvironmentUpdate& m);
msg::Alert to_idl(const transport::Alert& m);
msg::OperatorControl to_idl(const transport::OperatorControl& m);
msg::LinkStatistics to_idl(const transport::LinkStatistics& m);

transport::CommandStream from_idl(const msg::CommandStream& m);
transport::CommandStatus from_idl(const msg::CommandStatus& m);
transport::WorkcellState from_idl(const msg::WorkcellState& m);
transport::EnvironmentUpdate from_idl(const msg::EnvironmentUpdate& m);
transport::Alert from_idl(const msg::Alert& m);
transport::OperatorControl from_idl(const msg::OperatorControl& m);
transport::LinkStatistics from_idl(const msg::LinkStatistics& m);

/// Maps each domain struct to its IDL type and type support.
template <typename T> struct IdlOf;
template <> struct IdlOf<transport::CommandStream> { using Type = msg::CommandStream; using Support = msg::CommandStreamPubSubType; };
template <> struct IdlOf<transport::CommandStatus> { using Type = msg::CommandStatus; using Support = msg::CommandStatusPubSubType; };
template <> struct IdlOf<transport::WorkcellState> { using Type = msg::WorkcellState; using Support = msg::WorkcellStatePubSubType; };
template <> struct IdlOf<transport::EnvironmentUpdate> { using Type = msg::EnvironmentUpdate; using Support = msg::EnvironmentUpdatePubSubType; };
template <> struct IdlOf<transport::Alert> { using Type = msg::Alert; using Support = msg::AlertPubSubType; };
template <> struct IdlOf<transport::OperatorControl> { using Type = msg::OperatorControl; using Support = msg::OperatorControlPubSubType; };
template <> struct IdlOf<transport::LinkStatistics> { using Type = msg::LinkStatistics; using Support = msg::LinkStatisticsPubSubType; };

}  // namespace teleprog::dds

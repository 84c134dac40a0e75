#pragma once
// The inter-site messages as plain domain structs. The IDL types (idl/teleprog.idl) mirror these
// (a CommandStream's WireCommands as one IDL struct per construct); the dds library converts at
// the edge, so no algorithm ever sees a generated type.
// Times are mission-clock seconds; poses are position [m] + unit quaternion (w, x, y, z).

#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace teleprog::transport {

// Bounds of the wire form. Commands, objects and the frame body are the bounded sequences of
// idl/teleprog.idl (fastddsgen 2.3 does not enforce them; the dds adapter checks them; keep in
// step with the IDL); the per-command bounds are those of the generic WireCommand, checked by the
// codec (command_codec.h) and the language's wire decoder (the IDL's structs fix their shapes).
inline constexpr std::size_t kMaxScalarsPerArg = 6;
inline constexpr std::size_t kMaxArgsPerCommand = 12;
inline constexpr std::size_t kMaxGroupsPerCommand = 6;
inline constexpr std::size_t kMaxCommandsPerMessage = 128;
inline constexpr std::size_t kMaxObjectsPerUpdate = 64;
/// Bound of CommandStreamFrame.body, a stream's packed commands on the modelled link
/// (command_codec.h, link_frame.h).
inline constexpr std::size_t kMaxStreamBodyBytes = 32768;

/// Every message starts with this. `seq` counts messages per (source, topic) from 1.
struct Header {
  std::string source;     ///< "station", "workcell" or "link"
  std::uint64_t seq = 0;  ///< per-source, per-topic message sequence number
  double sent_s = 0.0;    ///< mission time of publication at the source
};

struct PoseValue {
  std::array<double, 3> p_m{0, 0, 0};
  std::array<double, 4> q_wxyz{1, 0, 0, 0};
};

/// A scalar that may stay symbolic on the wire: value = coef * symbol (App. B.5), or coef when
/// symbol is empty. E.g. "-F_slide" is {-1, "F_slide"}, "0.04*F_stick" is {0.04, "F_stick"}.
struct Scalar {
  double coef = 0.0;
  std::string symbol;
};

/// One argument of a command in wire form. The command language (common/lang) decides which
/// kind each argument position takes; this shape only has to carry every one losslessly.
struct CommandArg {
  enum class Kind : std::uint8_t {
    kScalar = 0,  ///< scalars[0]
    kVector = 1,  ///< scalars[0..n) between < >
    kLabel = 2,   ///< text = label, frame = reference frame label ("" when none), e.g. tf1:KB
    kWord = 3,    ///< text = a keyword or enumerator (P, F, edge, face, ...)
    kList = 4,    ///< words in text separated by ',' (e.g. a selection vector "P,P,F,F,P,P")
  };
  Kind kind = Kind::kScalar;
  std::vector<Scalar> scalars;
  std::string text;
  std::string frame;
};

/// One command of a stream in wire form: its global sequence number and its operation.
struct WireCommand {
  std::uint64_t seq = 0;            ///< global command sequence number, from 1, never reused
  std::string op;                   ///< construct name, e.g. "Slide", "AssignMode"
  std::vector<CommandArg> args;     ///< arguments in order
  std::vector<std::uint32_t> groups;  ///< argument counts per ';'-separated group (empty: one)
};

/// A command stream (seed §8): the commands generated for one contact state / time slice.
struct CommandStream {
  Header header;
  std::uint64_t stream_id = 0;  ///< from 1, increasing
  std::uint64_t first_seq = 0;  ///< seq of commands[0]
  bool closes_stream = true;    ///< false if more commands of this stream follow in a later message
  bool retransmission = false;  ///< set when resent after an acknowledgement timeout
  std::vector<WireCommand> commands;
};

/// Per-command status, also the acknowledgement of the reliable command protocol.
struct CommandStatus {
  enum class State : std::uint8_t {
    kAccepted = 0,   ///< received and queued
    kRejected = 1,   ///< invalid; reason says why; robot did not move
    kStarted = 2,
    kDone = 3,       ///< termination says how (e.g. "guard_force", "distance_reached")
    kFailed = 4,     ///< error detected while executing; reason says why
    kDiscarded = 5,  ///< dropped after an earlier failure, never executed
  };
  Header header;
  std::uint64_t stream_id = 0;
  std::uint64_t seq = 0;
  std::uint32_t index_in_stream = 0;
  State state = State::kAccepted;
  std::uint64_t ack_seq = 0;  ///< cumulative: every command with seq <= ack_seq was received
  std::string termination;
  std::string reason;
  PoseValue achieved_pose;               ///< X_WE at the event
  std::array<double, 6> wrench_E{};      ///< measured wrench (f, tau) on E in E [N, N m]
  double echo_sent_s = 0.0;              ///< header.sent_s of the stream message acknowledged
};

/// Sparse state of the remote site (seed §4.8), at a low configurable rate.
struct WorkcellState {
  enum class Controller : std::uint8_t { kIdle = 0, kExecuting = 1, kHolding = 2, kComplying = 3,
                                         kError = 4, kStopped = 5 };
  Header header;
  std::array<double, 6> q_rad{};
  std::array<double, 6> wrench_E{};
  PoseValue X_WE;
  Controller controller = Controller::kIdle;
  std::uint64_t last_done_seq = 0;
  std::uint64_t executing_seq = 0;
  std::uint32_t queued_commands = 0;
  bool gripper_closed = false;
  double gripper_width_m = 0.0;
  /// Every command with seq <= ack_seq was received and delivered in order (the receiver's
  /// cumulative acknowledgement): where the workcell stands in the station's numbering, for a
  /// restarted station that joins the mission (OperatorControl::Kind::kResync).
  std::uint64_t ack_seq = 0;
  std::string grasped;  ///< the object the gripper holds ("" none)
};

struct ObjectPose {
  std::string name;
  PoseValue X_WO;
  bool sensed = false;  ///< true when confirmed by contact/sensing, false when only predicted
};

/// Sensed object poses (seed §4.9) after contacts or on request.
struct EnvironmentUpdate {
  Header header;
  std::string reason;  ///< e.g. "contact", "request", "error"
  std::uint64_t related_seq = 0;
  std::vector<ObjectPose> objects;
};

/// What the workcell's sensors say about the tool's contact with the environment at an event: the
/// strongest contact of the tool or the held object with a non-robot body.
struct SensedContact {
  bool in_contact = false;
  std::array<double, 3> p_W{0, 0, 0};  ///< contact point in W [m]
  std::array<double, 3> n_W{0, 0, 1};  ///< contact normal in W, environment towards the robot
};

/// An alert for the operator (remote error, link trouble, station-side warnings).
///
/// A remote failure's alert is the workcell's error report (seed §4.8-4.9): besides the failed
/// command (stream_id, seq), the achieved pose and the wrench it carries the sensed contact and,
/// with `environment` set, every object of the remote site as sensed at the failure, so that the
/// station corrects its model and releases the operator as soon as the report arrives (one round
/// trip per error, seed Eq. 3) instead of asking for the environment first.
struct Alert {
  enum class Severity : std::uint8_t { kInfo = 0, kWarning = 1, kError = 2 };
  Header header;
  Severity severity = Severity::kError;
  std::string code;     ///< machine-readable, e.g. "guard_not_met", "safety_force"
  std::string message;  ///< for the operator
  std::uint64_t stream_id = 0;
  std::uint64_t seq = 0;
  PoseValue X_WE;
  std::array<double, 6> wrench_E{};
  SensedContact contact;          ///< at the failure (remote error reports)
  bool environment = false;       ///< `objects` is the whole remote site at the failure
  std::vector<ObjectPose> objects;  ///< at most kMaxObjectsPerUpdate
};

/// Operator decisions sent to the workcell.
///
/// kResync: a (re)started station joins a mission in progress (it found the workcell's ack_seq
/// above 0). stream_id is the station's incarnation, increasing across restarts (the station
/// process takes its start time in ms); the workcell acts on a kResync only from an incarnation
/// above every one it joined before, so a late copy can never halt a later station. It stops
/// the arm where it is, discards what it had queued (the old station's operator is gone), holds
/// what arrives, and answers with an EnvironmentUpdate "resync" (every object; related_seq = its
/// ack_seq) and a WorkcellState. The station takes its model from them and resumes at
/// join_seq(ack_seq) (common/transport/reliable.h), above anything the old station can still
/// have in the link.
struct OperatorControl {
  enum class Kind : std::uint8_t { kResume = 0, kAbort = 1, kResync = 2, kRequestEnvironment = 3,
                                   kPing = 4 };
  Header header;
  Kind kind = Kind::kResume;
  std::uint64_t stream_id = 0;  ///< the stream the decision refers to (0: none); kResync: incarnation
  std::uint64_t seq = 0;        ///< resume: the next command seq the workcell should expect
};

/// Link statistics published by the emulator to both sites.
struct LinkStatistics {
  Header header;
  std::string profile;
  std::string direction;  ///< "uplink" or "downlink"
  std::uint64_t offered = 0;
  std::uint64_t delivered = 0;
  std::uint64_t dropped_loss = 0;
  std::uint64_t dropped_queue = 0;
  std::uint64_t dropped_outage = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t bytes_offered = 0;
  std::uint64_t bytes_delivered = 0;
  double mean_latency_s = 0.0;
};

using Message = std::variant<CommandStream, CommandStatus, WorkcellState, EnvironmentUpdate, Alert,
                             OperatorControl, LinkStatistics>;

enum class Topic : std::uint8_t {
  kCommandStream = 0,
  kCommandStatus = 1,
  kWorkcellState = 2,
  kEnvironmentUpdate = 3,
  kAlert = 4,
  kOperatorControl = 5,
  kLinkStatistics = 6,
};
inline constexpr std::size_t kTopicCount = 7;

/// Which way a topic crosses the link. Link statistics go to both sites and never cross.
enum class Direction : std::uint8_t { kUplink = 0, kDownlink = 1, kLocal = 2 };

Topic topic_of(const Message& message);
/// DDS topic name, e.g. "teleprog/CommandStream".
const char* topic_name(Topic topic);
Direction direction_of(Topic topic);
const char* direction_name(Direction direction);
const Header& header_of(const Message& message);
Header& header_of(Message& message);

/// A conservative estimate of the bytes a message occupies on the modelled link: the CDR size of
/// its link frame (link_frame.h: a command stream as header + packed body), with worst-case
/// padding. Used by the in-memory link when no exact size is injected; the dds library provides
/// the exact one (dds::link_frame_size).
std::size_t estimate_wire_size(const Message& message);

const char* state_name(CommandStatus::State state);

}  // namespace teleprog::transport

// Interoperability of the typed command stream: a reader built from idl/teleprog.idl by another
// DDS implementation (Eclipse Cyclone DDS 0.10, its idlc's C types; tests/idl/dds/interop) decodes
// the arguments of a Move, a symbolic Force and the rest of a stream the project publishes
// through its Fast DDS adapter. Runs inside scripts/netns-run like every DDS test.
#include "idl/dds/dds_endpoint.h"

#include "common/lang/parser.h"
#include "common/lang/wire.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace teleprog::dds {
namespace {

using ::testing::HasSubstr;

// Domain 56 is reserved for this test (distinct DDS domain ids per test).
constexpr int kDomain = 56;

transport::CommandStream published_stream() {
  const auto r = lang::parse(R"(Stream 5 seq 40 {
  AssignMode (P, P, F, P, P, P)
  Force (<0, 0, -F_slide>, 0)
  Move (<0.03988, 0.00293, -0.12421>, <-3e-05, 0.00059, -0.00251>)
  Release ()
})");
  EXPECT_TRUE(r.ok());
  transport::CommandStream s = lang::to_wire(r.program.streams.at(0));
  s.header = {"station", 1, 0.5};
  s.closes_stream = false;
  return s;
}

TEST(CycloneInterop, ACycloneReaderBuiltFromTheIdlDecodesAMovesArguments) {
  const std::string command = std::string(TELEPROG_CYCLONE_READER) + " " + std::to_string(kDomain) + " 30";
  FILE* reader = popen(command.c_str(), "r");
  ASSERT_NE(reader, nullptr) << command;
  std::string output;
  {
    EndpointOptions options;
    options.domain_id = kDomain;
    options.participant_name = "interop_station";
    options.profiles_file = TELEPROG_SOURCE_DIR "/configs/dds/loopback.xml";
    options.publish = {transport::Topic::kCommandStream};
    DdsEndpoint station(options);
    const bool matched = station.wait_for_peers(30);
    EXPECT_TRUE(matched) << "the Cyclone DDS reader was not matched";
    if (matched) {
      EXPECT_TRUE(station.publish(published_stream()));
    }
    // Keep the writer alive until the reader has its sample and has exited.
    char line[512];
    while (fgets(line, sizeof line, reader) != nullptr) output += line;
  }
  const int status = pclose(reader);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "reader status " << status << ":\n" << output;

  EXPECT_THAT(output, HasSubstr("stream 5 first_seq 40 closes 0 retransmission 0 commands 4 source station\n"));
  EXPECT_THAT(output, HasSubstr("command 42 op 13\n"));  // Move is OP_MOVE = 13
  EXPECT_THAT(output, HasSubstr("move p 0 0.039879999999999999 0.0029299999999999999 -0.12421 "
                                "o 0 -3.0000000000000001e-05 0.00059000000000000003 -0.0025100000000000001\n"));
  EXPECT_THAT(output, HasSubstr("force f 0 0* 0* -1*F_slide tau 1 0* 0* 0*\n"));  // tau: the shorthand 0
  EXPECT_THAT(output, HasSubstr("command 43 op 17\n"));  // Release (no member) decoded too
}

}  // namespace
}  // namespace teleprog::dds

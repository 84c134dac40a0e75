#include "idl/dds/dds_endpoint.h"

#include "common/runtime/runtime.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace teleprog::dds {
namespace {

// Domain 50 is reserved for this test (distinct DDS domain ids per test).
constexpr int kDomain = 50;

TEST(DdsEndpoint, StationAndWorkcellRolesExchangeMessagesOnOneDomain) {
  const std::string profiles = TELEPROG_SOURCE_DIR "/configs/dds/loopback.xml";
  EndpointOptions station;
  station.domain_id = kDomain;
  station.profiles_file = profiles;
  station.publish = topics_of(transport::Direction::kUplink);
  station.subscribe = topics_of(transport::Direction::kDownlink);
  EndpointOptions workcell = station;
  workcell.publish = station.subscribe;
  workcell.subscribe = station.publish;
  DdsEndpoint a(station);
  DdsEndpoint b(workcell);
  ASSERT_TRUE(a.wait_for_peers(20));
  ASSERT_TRUE(b.wait_for_peers(20));
  transport::CommandStream s;
  s.header = {"station", 1, 0.5};
  s.stream_id = 9;
  ASSERT_TRUE(a.publish(s));
  EXPECT_FALSE(a.publish(transport::WorkcellState{})) << "the station does not publish state";
  std::vector<transport::Message> got;
  for (int i = 0; i < 200 && got.empty(); ++i) {
    got = b.take();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(std::get<transport::CommandStream>(got[0]).stream_id, 9u);
}

TEST(DdsEndpoint, AMissingProfilesFileIsAClearError) {
  EndpointOptions o;
  o.domain_id = kDomain;
  o.profiles_file = "/nonexistent/profiles.xml";
  try {
    DdsEndpoint e(o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profiles.xml"), std::string::npos);
  }
}

}  // namespace
}  // namespace teleprog::dds

// The credentials of --security DIR: every file found by its role, a missing one named, and the
// properties that switch Fast DDS's three built-in plugins on.
#include "idl/dds/security.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <unistd.h>

namespace teleprog::dds {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class SecurityFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("teleprog_security_files_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    for (const char* name : {"ca.cert.pem", "governance.p7s", "operator_station.cert.pem", "operator_station.key.pem",
                             "operator_station.permissions.p7s"}) {
      std::ofstream(dir_ / name) << "x";
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SecurityFilesTest, FindsEveryFileOfTheParticipantByItsRole) {
  const SecurityFiles f = security_files(dir_.string(), "operator_station");
  EXPECT_EQ(f.identity_ca, (dir_ / "ca.cert.pem").string());
  EXPECT_EQ(f.permissions_ca, f.identity_ca);
  EXPECT_EQ(f.governance, (dir_ / "governance.p7s").string());
  EXPECT_EQ(f.certificate, (dir_ / "operator_station.cert.pem").string());
  EXPECT_EQ(f.private_key, (dir_ / "operator_station.key.pem").string());
  EXPECT_EQ(f.permissions, (dir_ / "operator_station.permissions.p7s").string());
}

TEST_F(SecurityFilesTest, NamesTheMissingFileOfAnotherParticipant) {
  try {
    security_files(dir_.string(), "remote_workcell");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("remote_workcell.cert.pem: cannot read the certificate of remote_workcell"));
    EXPECT_THAT(e.what(), HasSubstr("scripts/make-certs"));
  }
}

TEST_F(SecurityFilesTest, RejectsADirectoryThatIsNotThere) {
  EXPECT_THROW(security_files((dir_ / "nowhere").string(), "operator_station"), std::runtime_error);
}

TEST_F(SecurityFilesTest, PropertiesSwitchOnAuthenticationAccessControlAndEncryption) {
  std::map<std::string, std::string> p;
  for (const auto& [name, value] : security_properties(security_files(dir_.string(), "operator_station"))) p[name] = value;
  EXPECT_EQ(p["dds.sec.auth.plugin"], "builtin.PKI-DH");
  EXPECT_EQ(p["dds.sec.access.plugin"], "builtin.Access-Permissions");
  EXPECT_EQ(p["dds.sec.crypto.plugin"], "builtin.AES-GCM-GMAC");
  EXPECT_EQ(p["dds.sec.auth.builtin.PKI-DH.private_key"], "file://" + (dir_ / "operator_station.key.pem").string());
  EXPECT_EQ(p["dds.sec.access.builtin.Access-Permissions.permissions"],
            "file://" + (dir_ / "operator_station.permissions.p7s").string());
  EXPECT_EQ(p.size(), 9u);
}

}  // namespace
}  // namespace teleprog::dds

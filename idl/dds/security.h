#pragma once
// DDS Security for the inter-site topics (Fast DDS 2.9 built-in plugins): PKI-DH authentication,
// access control with signed governance and permissions, AES-GCM-GMAC encryption. Every
// executable's `--security DIR` names a directory laid out as configs/security/README.md says
// (scripts/make-certs makes a test one):
//
//   DIR/ca.cert.pem                      identity CA and permissions CA
//   DIR/governance.p7s                   signed governance (configs/security/governance.xml)
//   DIR/<identity>.cert.pem, .key.pem    the participant's certificate and private key
//   DIR/<identity>.permissions.p7s       its signed permissions
//
//   dds::EndpointOptions o = ...;
//   o.security = dds::security_files("/etc/teleprog/security", "operator_station");

#include <string>
#include <utility>
#include <vector>

namespace teleprog::dds {

/// The credentials of one participant, as file paths.
struct SecurityFiles {
  std::string identity_ca;     ///< the CA that issued every participant's certificate (PEM)
  std::string certificate;     ///< this participant's certificate (PEM)
  std::string private_key;     ///< its private key (PEM)
  std::string permissions_ca;  ///< the CA that signed governance and permissions (PEM)
  std::string governance;      ///< signed governance (S/MIME)
  std::string permissions;     ///< this participant's signed permissions (S/MIME)
};

/// The files of participant `identity` ("operator_station", "remote_workcell", "link_emulator")
/// in `dir`, as absolute paths. @throws std::runtime_error naming the first file that is missing
/// or unreadable, and how to make them (scripts/make-certs).
SecurityFiles security_files(const std::string& dir, const std::string& identity);

/// The participant properties that switch the three built-in plugins on with these files
/// (name, value; file:// URIs).
std::vector<std::pair<std::string, std::string>> security_properties(const SecurityFiles& files);

}  // namespace teleprog::dds

#include "idl/dds/security.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace teleprog::dds {
namespace {

std::string existing_file(const std::filesystem::path& dir, const std::string& name, const std::string& what) {
  const std::filesystem::path path = std::filesystem::absolute(dir / name);
  if (!std::ifstream(path)) {
    throw std::runtime_error(path.string() + ": cannot read " + what + " (--security " + dir.string() +
                             "; scripts/make-certs DIR makes a test set)");
  }
  return path.string();
}

}  // namespace

SecurityFiles security_files(const std::string& dir, const std::string& identity) {
  if (!std::filesystem::is_directory(dir)) {
    throw std::runtime_error(dir + ": not a directory of DDS Security credentials (--security; "
                             "scripts/make-certs DIR makes a test set)");
  }
  SecurityFiles f;
  f.identity_ca = existing_file(dir, "ca.cert.pem", "the CA certificate");
  f.permissions_ca = f.identity_ca;
  f.governance = existing_file(dir, "governance.p7s", "the signed governance");
  f.certificate = existing_file(dir, identity + ".cert.pem", "the certificate of " + identity);
  f.private_key = existing_file(dir, identity + ".key.pem", "the private key of " + identity);
  f.permissions = existing_file(dir, identity + ".permissions.p7s", "the signed permissions of " + identity);
  return f;
}

std::vector<std::pair<std::string, std::string>> security_properties(const SecurityFiles& f) {
  const auto uri = [](const std::string& path) { return "file://" + path; };
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace teleprog::dds

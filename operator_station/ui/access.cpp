#include "operator_station/ui/access.h"

#include <arpa/inet.h>

#include <stdexcept>

namespace teleprog::ui {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

/// The value of `key` in "a=1&b=2" (or "a=1; b=2" with separator ';'), "" when absent.
std::string value_in(std::string_view list, std::string_view key, char separator) {
  while (!list.empty()) {
    const std::size_t end = list.find(separator);
    const std::string_view item = trim(list.substr(0, end));
    const std::size_t eq = item.find('=');
    if (eq != std::string_view::npos && item.substr(0, eq) == key) return std::string(item.substr(eq + 1));
    if (end == std::string_view::npos) break;
    list.remove_prefix(end + 1);
  }
  return "";
}

}  // namespace

bool is_loopback_address(const std::string& address) {
  if (address == "localhost") return true;
  in_addr v4{};
  if (inet_pton(AF_INET, address.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, address.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return false;
}

void check_access_options(const std::string& address, const std::string& token) {
  in_addr v4{};
  in6_addr v6{};
  if (address != "localhost" && inet_pton(AF_INET, address.c_str(), &v4) != 1 &&
      inet_pton(AF_INET6, address.c_str(), &v6) != 1) {
    throw std::invalid_argument("--ui-address: '" + address + "' is not an IPv4 or IPv6 address");
  }
  if (!is_loopback_address(address) && token.empty()) {
    throw std::invalid_argument("--ui-address " + address +
                                " is not a loopback address: give --ui-token T, which every connection must then present");
  }
}

std::string presented_token(std::string_view target, std::string_view cookie_header) {
  const std::size_t q = target.find('?');
  if (q != std::string_view::npos) {
    std::string t = value_in(target.substr(q + 1), "token", '&');
    if (!t.empty()) return t;
  }
  return value_in(cookie_header, kTokenCookie, ';');
}

bool authorized(const std::string& token, std::string_view target, std::string_view cookie_header) {
  if (token.empty()) return true;
  const std::string given = presented_token(target, cookie_header);
  if (given.size() != token.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < token.size(); ++i) diff |= static_cast<unsigned char>(given[i] ^ token[i]);
  return diff == 0;
}

std::string_view path_of(std::string_view target) { return target.substr(0, target.find('?')); }

}  // namespace teleprog::ui

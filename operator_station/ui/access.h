#pragma once
// Who may connect to the station's browser server. It binds a loopback address by default;
// another address needs a token, and then every request (the page, its assets, the WebSocket)
// must present it: as the query parameter `token=` (the printed URL carries it) or the cookie
// `teleprog_token` the server sets on the page it serves. Pure functions (tests/operator_station/ui).

#include <string>
#include <string_view>

namespace teleprog::ui {

inline constexpr const char* kTokenCookie = "teleprog_token";

/// True for 127.0.0.0/8, ::1 and "localhost".
bool is_loopback_address(const std::string& address);
/// @throws std::invalid_argument naming the flag when `address` is not an IPv4/IPv6 address (or
/// localhost), or is not loopback and `token` is empty (--ui-address needs --ui-token).
void check_access_options(const std::string& address, const std::string& token);
/// The token a request presents: its target's `token=` query parameter, else the cookie
/// kTokenCookie in its Cookie header ("" none).
std::string presented_token(std::string_view target, std::string_view cookie_header);
/// The request may connect: no token is configured, or it presents that token (compared in
/// constant time).
bool authorized(const std::string& token, std::string_view target, std::string_view cookie_header);
/// The target without its query ("/app.js?token=x" -> "/app.js").
std::string_view path_of(std::string_view target);

}  // namespace teleprog::ui

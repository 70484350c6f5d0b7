#pragma once
#include <string>

namespace hopnav::api {

// Who may read what: with a bearer token configured, every route but the
// liveness and readiness probes needs it, either as "Authorization: Bearer
// <token>" (scripts, curl) or as the cookie that /?token=<token> sets (a
// browser: event streams and map tiles cannot carry headers). Pure: the
// server feeds it the request's path and headers.
struct AccessRequest {
  std::string path;
  std::string authorization;  // the Authorization header, or empty
  std::string cookie;         // the Cookie header, or empty
};

enum class Access { open, allowed, missing_token, wrong_token };

constexpr const char* kTokenCookie = "hopnav_token";

// Whether `path` is served without a token (probes must work for any script).
bool is_open_path(const std::string& path);

Access check_access(const AccessRequest& request, const std::string& token);

// The value of cookie `name` in a Cookie header, or empty.
std::string cookie_value(const std::string& cookie_header, const std::string& name);

// Compares in time independent of where the strings differ.
bool same_secret(const std::string& a, const std::string& b);

}  // namespace hopnav::api

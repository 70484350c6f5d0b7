#include "http/access.hpp"

#include <cctype>

namespace hopnav::api {
namespace {

std::string trimmed(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// The credentials of "Bearer <token>" (the scheme is case-insensitive, RFC 7235).
std::string bearer_token(const std::string& authorization) {
  const std::string a = trimmed(authorization);
  constexpr size_t kScheme = 6;  // "Bearer"
  if (a.size() <= kScheme || !std::isspace(static_cast<unsigned char>(a[kScheme]))) return "";
  std::string scheme = a.substr(0, kScheme);
  for (char& c : scheme) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return scheme == "bearer" ? trimmed(a.substr(kScheme)) : "";
}

}  // namespace

bool is_open_path(const std::string& path) { return path == "/livez" || path == "/readyz"; }

bool same_secret(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i % (b.empty() ? 1 : b.size())]);
  return diff == 0 && !b.empty();
}

std::string cookie_value(const std::string& cookie_header, const std::string& name) {
  size_t at = 0;
  while (at < cookie_header.size()) {
    const size_t end = std::min(cookie_header.find(';', at), cookie_header.size());
    const std::string pair = trimmed(cookie_header.substr(at, end - at));
    const size_t eq = pair.find('=');
    if (eq != std::string::npos && trimmed(pair.substr(0, eq)) == name) return trimmed(pair.substr(eq + 1));
    at = end + 1;
  }
  return "";
}

Access check_access(const AccessRequest& r, const std::string& token) {
  if (token.empty() || is_open_path(r.path)) return Access::open;
  const std::string bearer = bearer_token(r.authorization);
  const std::string cookie = cookie_value(r.cookie, kTokenCookie);
  if (bearer.empty() && cookie.empty()) return Access::missing_token;
  return same_secret(bearer.empty() ? cookie : bearer, token) ? Access::allowed : Access::wrong_token;
}

}  // namespace hopnav::api

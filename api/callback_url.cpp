#include "api/callback_url.h"

#include <algorithm>
#include <cctype>

#include <arpa/inet.h>

namespace jp::api {
namespace {

bool IsHex(char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; }

// RFC 3986 unreserved, sub-delims, ':' and '@' (pchar without '%'), '/' and '?'.
bool IsTargetChar(char c) {
  if (std::isalnum(static_cast<unsigned char>(c))) return true;
  return std::string_view("-._~!$&'()*+,;=:@/?").find(c) != std::string_view::npos;
}

std::optional<CallbackUrl> Fail(std::string* why, std::string message) {
  if (why) *why = std::move(message);
  return std::nullopt;
}

bool ValidHostName(std::string_view host) {
  if (host.empty() || host.size() > 253) return false;
  std::size_t label = 0;
  for (char c : host) {
    if (c == '.') {
      if (label == 0) return false;
      label = 0;
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '-') {
      if (++label > 63) return false;
    } else {
      return false;
    }
  }
  return true;  // a trailing dot (a fully qualified name) is allowed
}

}  // namespace

std::optional<CallbackUrl> ParseCallbackUrl(std::string_view text, std::string* why) {
  if (text.size() > kMaxCallbackUrlBytes) {
    return Fail(why, "must be at most " + std::to_string(kMaxCallbackUrlBytes) + " bytes");
  }
  CallbackUrl url;
  const std::size_t colon = text.find("://");
  std::string scheme(text.substr(0, colon == std::string_view::npos ? 0 : colon));
  std::transform(scheme.begin(), scheme.end(), scheme.begin(), [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  });
  if (scheme != "http" && scheme != "https") {
    return Fail(why, "must be an absolute http:// or https:// URL");
  }
  url.https = scheme == "https";
  url.port = url.https ? 443 : 80;
  std::string_view rest = text.substr(colon + 3);
  const std::size_t end = rest.find_first_of("/?#");
  std::string_view authority = rest.substr(0, end);
  std::string_view target = end == std::string_view::npos ? std::string_view() : rest.substr(end);
  if (authority.find('@') != std::string_view::npos) {
    return Fail(why, "must not carry user information (credentials) before the host");
  }

  std::string_view host = authority, port;
  bool port_given = false;
  if (!authority.empty() && authority.front() == '[') {
    const std::size_t close = authority.find(']');
    if (close == std::string_view::npos) return Fail(why, "has an unclosed '[' in its host");
    host = authority.substr(1, close - 1);
    std::string_view after = authority.substr(close + 1);
    if (!after.empty() && after.front() != ':') return Fail(why, "has text after its IPv6 host");
    port_given = !after.empty();
    if (port_given) port = after.substr(1);
    unsigned char bytes[16];
    if (inet_pton(AF_INET6, std::string(host).c_str(), bytes) != 1) {
      return Fail(why, "has a malformed IPv6 address (zone ids are not accepted)");
    }
    url.ip_literal = true;
  } else {
    const std::size_t port_colon = authority.rfind(':');
    port_given = port_colon != std::string_view::npos;
    if (port_given) {
      host = authority.substr(0, port_colon);
      port = authority.substr(port_colon + 1);
    }
    if (!ValidHostName(host)) {
      return Fail(why, "must name a host: letters, digits, '-' and '.' (or an IP address)");
    }
    unsigned char bytes[4];
    url.ip_literal = inet_pton(AF_INET, std::string(host).c_str(), bytes) == 1;
  }
  url.host = std::string(host);
  std::transform(url.host.begin(), url.host.end(), url.host.begin(), [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  });
  if (port_given) {
    const bool digits =
        !port.empty() && port.size() <= 5 &&
        std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; });
    const int number = digits ? std::stoi(std::string(port)) : 0;
    if (number < 1 || number > 65535)
      return Fail(why, "has a bad port: it must be from 1 to 65535");
    url.port = static_cast<std::uint16_t>(number);
  }

  if (target.find('#') != std::string_view::npos) return Fail(why, "must not have a fragment");
  for (std::size_t i = 0; i < target.size(); ++i) {
    if (target[i] == '%') {
      if (i + 2 >= target.size() || !IsHex(target[i + 1]) || !IsHex(target[i + 2])) {
        return Fail(why, "has a '%' not followed by two hex digits");
      }
      i += 2;
    } else if (!IsTargetChar(target[i])) {
      return Fail(why, "has a character that must be %-escaped in its path or query");
    }
  }
  url.target =
      target.empty() || target.front() == '?' ? "/" + std::string(target) : std::string(target);
  return url;
}

}  // namespace jp::api

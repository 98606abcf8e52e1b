#include "service/http/http_message.h"

#include <boost/beast/core/string.hpp>

namespace jp::service {
namespace {

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool Decode(std::string_view in, bool plus_is_space, std::string* out) {
  out->clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    char c = in[i];
    if (c == '+' && plus_is_space) {
      *out += ' ';
    } else if (c == '%') {
      int hi = i + 1 < in.size() ? HexValue(in[i + 1]) : -1;
      int lo = i + 2 < in.size() ? HexValue(in[i + 2]) : -1;
      if (hi < 0 || lo < 0) return false;
      *out += static_cast<char>(hi * 16 + lo);
      i += 2;
    } else {
      *out += c;
    }
  }
  return true;
}

}  // namespace

const std::string* FindHeader(const HeaderList& headers, std::string_view name) {
  for (const auto& [key, value] : headers) {
    if (boost::beast::iequals(key, name)) return &value;
  }
  return nullptr;
}

bool PercentDecode(std::string_view in, std::string* out) { return Decode(in, true, out); }

bool PercentDecodeSegment(std::string_view in, std::string* out) { return Decode(in, false, out); }

void SplitTarget(std::string_view target, std::string_view* path, std::string_view* query) {
  std::size_t q = target.find('?');
  *query = q == std::string_view::npos ? std::string_view{} : target.substr(q + 1);
  std::string_view before = target.substr(0, q);
  for (std::string_view scheme : {"http://", "https://"}) {
    if (before.size() >= scheme.size() &&
        boost::beast::iequals(before.substr(0, scheme.size()), scheme)) {
      // The authority (host:port) ends at the first '/'; the Host header is not consulted.
      std::size_t slash = before.find('/', scheme.size());
      *path = slash == std::string_view::npos ? std::string_view("/") : before.substr(slash);
      return;
    }
  }
  *path = before;
}

bool ParseQuery(std::string_view query, std::vector<std::pair<std::string, std::string>>* out) {
  out->clear();
  while (!query.empty()) {
    std::size_t amp = query.find('&');
    std::string_view part = query.substr(0, amp);
    query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
    if (part.empty()) continue;
    std::size_t eq = part.find('=');
    std::string key, value;
    if (!PercentDecode(part.substr(0, eq), &key)) return false;
    if (eq != std::string_view::npos && !PercentDecode(part.substr(eq + 1), &value)) return false;
    out->emplace_back(std::move(key), std::move(value));
  }
  return true;
}

}  // namespace jp::service

// Plain request/response types shared by the router, the handlers and the Beast session, so that
// only the session and listener need Beast/Asio headers.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace jp::service {

using HeaderList = std::vector<std::pair<std::string, std::string>>;

// Case-insensitive lookup of the first header called `name`; nullptr when absent.
const std::string* FindHeader(const HeaderList& headers, std::string_view name);

// Who sent a request, as the auth hook (auth.h) found before the handler ran: what the request
// creates is owned by `owner` (the API key's id), and it sees only what `owner` owns unless
// `sees_all` (an admin key). Without keys (no --require-keys): owner "" and sees_all, as before.
struct RequestCaller {
  std::string owner;
  bool sees_all = true;
  bool Sees(const std::string& resource_owner) const { return sees_all || resource_owner == owner; }
  // A listing's owner filter: nullopt (everyone's) when it sees all.
  std::optional<std::string> ListFilter() const {
    return sees_all ? std::nullopt : std::optional<std::string>(owner);
  }
};

struct HttpRequest {
  std::string method;  // "GET", ...
  std::string path;    // target before '?'
  std::string query;   // target after '?', without it
  HeaderList headers;
  std::string body;
  std::string request_id;
  RequestCaller caller;  // set by Authorize (auth.h)

  // The header's value; empty when absent.
  std::string_view Header(std::string_view name) const {
    const std::string* v = FindHeader(headers, name);
    return v ? std::string_view(*v) : std::string_view();
  }
  bool HasHeader(std::string_view name) const { return FindHeader(headers, name) != nullptr; }
};

// An open text/event-stream response body. Write() and End() may be called from any thread;
// `done(ok)` runs once the bytes are on the wire (ok=false: the client is gone, stop writing).
class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void Write(std::string chunk, std::function<void(bool ok)> done) = 0;
  virtual void End() = 0;  // closes the stream; no Write() afterwards
};

struct HttpResponse {
  int status = 200;
  std::string content_type;  // empty: no body
  std::string body;
  HeaderList headers;
  // Set for streaming responses: the session sends the status line and headers, then hands the
  // open stream to this function.
  std::function<void(std::shared_ptr<EventSink>)> stream;

  void SetHeader(std::string name, std::string value) {
    headers.emplace_back(std::move(name), std::move(value));
  }
};

// Handlers answer through this; it may be called from any thread, exactly once.
using Reply = std::function<void(HttpResponse)>;

// Decodes %XX and '+' (as space) in a query component; false on a malformed escape.
bool PercentDecode(std::string_view in, std::string* out);

// Decodes %XX in a path segment ('+' stays '+'); false on a malformed escape.
bool PercentDecodeSegment(std::string_view in, std::string* out);

// Splits a request target into its raw path and query (without '?'). Accepts origin-form
// ("/v1/jobs?limit=5") and absolute-form ("http://host:8080/v1/jobs?limit=5", RFC 9112 3.2.2,
// whose path may be empty: "/"); anything else is returned as the path, for the router to refuse.
void SplitTarget(std::string_view target, std::string_view* path, std::string_view* query);

// Splits "a=1&b=2" into decoded pairs; false on a malformed escape.
bool ParseQuery(std::string_view query, std::vector<std::pair<std::string, std::string>>* out);

}  // namespace jp::service

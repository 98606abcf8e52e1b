// RFC 9457 problem+json responses: the one error shape of the HTTP API.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "api/order_json.h"
#include "service/http/http_message.h"

namespace jp::service {

// `slug` becomes "urn:jampacker:problem:<slug>"; the title is derived from the status.
HttpResponse Problem(int status, const std::string& slug, const std::string& detail,
                     const std::vector<api::FieldError>& errors = {});

const char* ReasonPhrase(int status);  // "Not Found", ...

// Client input quoted in a problem detail: at most kMaxEcho bytes (cut at a UTF-8 character
// boundary) followed by "…" when longer, so a 10 kB id cannot make a 10 kB error. Every echo of
// request data goes through this.
inline constexpr std::size_t kMaxEcho = 64;
std::string Echo(std::string_view input);

}  // namespace jp::service

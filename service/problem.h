// RFC 9457 problem+json responses: the one error shape of the HTTP API.
#pragma once

#include <string>
#include <vector>

#include "api/order_json.h"
#include "service/http_message.h"

namespace jp::service {

// `slug` becomes "urn:jampacker:problem:<slug>"; the title is derived from the status.
HttpResponse Problem(int status, const std::string& slug, const std::string& detail,
                     const std::vector<api::FieldError>& errors = {});

const char* ReasonPhrase(int status);  // "Not Found", ...

}  // namespace jp::service

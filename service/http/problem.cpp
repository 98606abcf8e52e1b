#include "service/http/problem.h"

#include <nlohmann/json.hpp>

namespace jp::service {

const char* ReasonPhrase(int status) {
  switch (status) {
    case 200: return "OK";
    case 202: return "Accepted";
    case 204: return "No Content";
    case 304: return "Not Modified";
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 403: return "Forbidden";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 409: return "Conflict";
    case 413: return "Content Too Large";
    case 415: return "Unsupported Media Type";
    case 422: return "Unprocessable Content";
    case 429: return "Too Many Requests";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 501: return "Not Implemented";
    case 503: return "Service Unavailable";
    default: return "Error";
  }
}

std::string Echo(std::string_view input) {
  if (input.size() <= kMaxEcho) return std::string(input);
  std::size_t cut = kMaxEcho;
  // Do not split a multi-byte character: back up over continuation bytes (10xxxxxx).
  while (cut > 0 && (static_cast<unsigned char>(input[cut]) & 0xC0) == 0x80) --cut;
  return std::string(input.substr(0, cut)) + "\u2026";
}

HttpResponse Problem(int status, const std::string& slug, const std::string& detail,
                     const std::vector<api::FieldError>& errors) {
  nlohmann::json doc = {{"type", "urn:jampacker:problem:" + slug},
                        {"title", ReasonPhrase(status)},
                        {"status", status},
                        {"detail", detail}};
  if (!errors.empty()) {
    nlohmann::json list = nlohmann::json::array();
    for (const api::FieldError& e : errors) {
      list.push_back({{"pointer", e.pointer}, {"message", e.message}});
    }
    doc["errors"] = std::move(list);
  }
  HttpResponse res;
  res.status = status;
  res.content_type = "application/problem+json";
  // Replace, not throw, on invalid UTF-8 echoed from client input.
  res.body = doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return res;
}

}  // namespace jp::service

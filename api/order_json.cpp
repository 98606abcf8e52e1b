#include "api/order_json.h"

namespace jp::api {

std::string ValidationErrors::Summary() const {
  std::string out;
  for (const FieldError& e : errors) {
    if (!out.empty()) out += "; ";
    out += e.pointer.empty() ? e.message : e.pointer + ": " + e.message;
  }
  return out;
}

}  // namespace jp::api

#include "service/http/http_job_json.h"

#include <nlohmann/json.hpp>

#include "service/common/log.h"

namespace jp::service {
namespace {

nlohmann::json TimeOrNull(std::int64_t unix_ms) {
  if (unix_ms <= 0) return nullptr;
  return FormatTimestampMs(unix_ms);
}

// SAX consumer that stops as soon as it has seen the top-level "order_id" value.
class OrderIdFinder : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::string found;

  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(number_integer_t) override { return Value(); }
  bool number_unsigned(number_unsigned_t) override { return Value(); }
  bool number_float(number_float_t, const string_t&) override { return Value(); }
  bool string(string_t& s) override {
    if (want_) {
      found = s;
      return false;  // done: abort the parse
    }
    return Value();
  }
  bool binary(binary_t&) override { return Value(); }
  bool start_object(std::size_t) override { return Open(); }
  bool end_object() override { return Close(); }
  bool start_array(std::size_t) override { return Open(); }
  bool end_array() override { return Close(); }
  bool key(string_t& k) override {
    want_ = depth_ == 1 && k == "order_id";
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }

 private:
  bool Value() {
    if (want_) return false;  // order_id is not a string
    return true;
  }
  bool Open() {
    if (want_) return false;
    ++depth_;
    return true;
  }
  bool Close() {
    --depth_;
    return depth_ > 0;  // the top-level object ended without order_id
  }

  int depth_ = 0;
  bool want_ = false;
};

}  // namespace

nlohmann::json JobObject(const Job& job) {
  nlohmann::json o = {
      {"id", job.id},
      {"status", JobStatusName(job.status)},
      {"order_id", nullptr},
      {"progress", {{"placed", job.placed}, {"total", job.total}}},
      {"attempts", job.attempts},
      {"created_at", TimeOrNull(job.created_at_ms)},
      {"started_at", TimeOrNull(job.started_at_ms)},
      {"finished_at", TimeOrNull(job.finished_at_ms)},
  };
  std::string order_id = OrderIdOf(job.order_json);
  if (!order_id.empty()) o["order_id"] = std::move(order_id);
  if ((job.status == JobStatus::kFailed || job.status == JobStatus::kCanceled) &&
      !job.error.empty()) {
    o["error"] = job.error;
  }
  return o;
}

std::string JobJsonText(const Job& job, bool with_result) {
  std::string text =
      JobObject(job).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (with_result && job.status == JobStatus::kSucceeded && !job.result_json.empty()) {
    text.pop_back();  // the closing '}'
    text += ",\"result\":";
    text += job.result_json;
    text += '}';
  }
  return text;
}

std::string OrderIdOf(std::string_view order_json) {
  OrderIdFinder finder;
  nlohmann::json::sax_parse(order_json.begin(), order_json.end(), &finder,
                            nlohmann::json::input_format_t::json, false);
  return finder.found;
}

std::string JobEtag(const Job& job) {
  return "\"" + job.id + "." + std::to_string(job.version) + "\"";
}

}  // namespace jp::service

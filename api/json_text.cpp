#include "api/json_text.h"

#include <string>

namespace jp::api {

namespace {

using nlohmann::json;

// nlohmann's messages start with "[json.exception.parse_error.101] "; users need only the rest.
std::string WithoutExceptionTag(const std::string& what) {
  if (what.rfind("[json.exception.", 0) == 0) {
    std::size_t end = what.find("] ");
    if (end != std::string::npos) return what.substr(end + 2);
  }
  return what;
}

// First pass: syntax and depth only, building nothing. (A parser callback could discard deep
// values in one pass, but nlohmann's callback parser rescans each parent array on every closing
// brace: quadratic in the number of items.)
class DepthProbe final : public nlohmann::json_sax<json> {
 public:
  explicit DepthProbe(int max_depth) : max_depth_(max_depth) {}

  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return Open(); }
  bool key(string_t&) override { return true; }
  bool end_object() override { return Close(); }
  bool start_array(std::size_t) override { return Open(); }
  bool end_array() override { return Close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    syntax_error_ = WithoutExceptionTag(e.what());
    return false;
  }

  bool too_deep() const { return too_deep_; }
  const std::string& syntax_error() const { return syntax_error_; }

 private:
  bool Open() {
    too_deep_ = ++depth_ > max_depth_;
    return !too_deep_;  // false stops the parse at once
  }
  bool Close() {
    --depth_;
    return true;
  }

  int max_depth_;
  int depth_ = 0;
  bool too_deep_ = false;
  std::string syntax_error_;
};

}  // namespace

std::optional<json> ParseJsonText(std::string_view text, int max_depth, ValidationErrors* errors) {
  DepthProbe probe(max_depth);
  if (!json::sax_parse(text.begin(), text.end(), &probe)) {
    if (probe.too_deep()) {
      errors->errors.push_back(
          {"", "must not nest arrays and objects deeper than " + std::to_string(max_depth) + " levels"});
    } else {
      errors->syntax = true;
      errors->errors.push_back({"", probe.syntax_error()});
    }
    return std::nullopt;
  }
  // Second pass: the text is known to be valid and shallow, so this neither throws nor recurses deeply.
  return json::parse(text.begin(), text.end());
}

}  // namespace jp::api

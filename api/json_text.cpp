#include "api/json_text.h"

#include <string>
#include <unordered_set>
#include <vector>

#include "api/json_fields.h"

namespace jp::api {

namespace {

using nlohmann::json;

// Reported duplicate members; the rest are counted in one last entry.
constexpr int kMaxDuplicateErrors = 100;

// nlohmann's messages start with "[json.exception.parse_error.101] "; users need only the rest.
// They quote the offending token ("last read: '...'"), which can be megabytes: keep the start.
std::string WithoutExceptionTag(const std::string& what) {
  std::string message = what;
  if (what.rfind("[json.exception.", 0) == 0) {
    std::size_t end = what.find("] ");
    if (end != std::string::npos) message = what.substr(end + 2);
  }
  return Excerpt(message, 256);
}

// First pass: syntax, depth and duplicate member names, building nothing. (A parser callback
// could discard deep values in one pass, but nlohmann's callback parser rescans each parent
// array on every closing brace: quadratic in the number of items.) The names of the open
// objects' members are kept to find duplicates: memory linear in the input, freed as objects
// close.
class Probe final : public nlohmann::json_sax<json> {
 public:
  explicit Probe(int max_depth) : max_depth_(max_depth) {}

  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(number_integer_t) override { return Value(); }
  bool number_unsigned(number_unsigned_t) override { return Value(); }
  bool number_float(number_float_t, const string_t&) override { return Value(); }
  bool string(string_t&) override { return Value(); }
  bool binary(binary_t&) override { return Value(); }
  bool start_object(std::size_t) override { return Open(false); }
  bool key(string_t& k) override {
    Frame& f = open_.back();
    auto [it, inserted] = f.keys.insert(std::move(k));
    f.key = &*it;  // node-based set: the element stays put
    if (!inserted && duplicates_++ < kMaxDuplicateErrors) {
      errors_.push_back({Pointer(), "duplicates an earlier member of the same object"});
    }
    return true;
  }
  bool end_object() override { return Close(); }
  bool start_array(std::size_t) override { return Open(true); }
  bool end_array() override { return Close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    syntax_error_ = WithoutExceptionTag(e.what());
    return false;
  }

  bool too_deep() const { return too_deep_; }
  const std::string& syntax_error() const { return syntax_error_; }
  // The duplicate members found, with a "N more" entry beyond kMaxDuplicateErrors.
  std::vector<FieldError> TakeDuplicates() {
    if (duplicates_ > kMaxDuplicateErrors) {
      errors_.push_back({"", std::to_string(duplicates_ - kMaxDuplicateErrors) +
                                 " more duplicate members not shown"});
    }
    return std::move(errors_);
  }

 private:
  struct Frame {
    bool array = false;
    std::size_t elements = 0;              // arrays: values seen so far
    std::unordered_set<std::string> keys;  // objects: member names seen so far
    const std::string* key = nullptr;      // objects: the current member's name
  };

  // A value starts: in an array it is the next element.
  bool Value() {
    if (!open_.empty() && open_.back().array) ++open_.back().elements;
    return true;
  }
  bool Open(bool array) {
    Value();
    too_deep_ = static_cast<int>(open_.size()) + 1 > max_depth_;
    if (too_deep_) return false;  // stops the parse at once
    open_.push_back({});
    open_.back().array = array;
    return true;
  }
  bool Close() {
    open_.pop_back();
    return true;
  }
  // The pointer of the current value (built only for errors).
  std::string Pointer() const {
    std::string out;
    for (const Frame& f : open_) {
      out += '/';
      out += f.array ? std::to_string(f.elements - 1) : PointerToken(f.key ? *f.key : "");
    }
    return out;
  }

  int max_depth_;
  std::vector<Frame> open_;
  bool too_deep_ = false;
  std::string syntax_error_;
  int duplicates_ = 0;
  std::vector<FieldError> errors_;
};

}  // namespace

std::optional<json> ParseJsonText(std::string_view text, int max_depth, ValidationErrors* errors) {
  Probe probe(max_depth);
  if (!json::sax_parse(text.begin(), text.end(), &probe)) {
    if (probe.too_deep()) {
      errors->errors.push_back({"", "must not nest arrays and objects deeper than " +
                                        std::to_string(max_depth) + " levels"});
    } else {
      errors->syntax = true;
      errors->errors.push_back({"", probe.syntax_error()});
    }
    return std::nullopt;
  }
  std::vector<FieldError> duplicates = probe.TakeDuplicates();
  if (!duplicates.empty()) {
    errors->errors = std::move(duplicates);
    return std::nullopt;
  }
  // Second pass: the text is known to be valid and shallow, so this neither throws nor recurses
  // deeply.
  return json::parse(text.begin(), text.end());
}

}  // namespace jp::api

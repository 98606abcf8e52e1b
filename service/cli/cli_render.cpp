#include "service/cli/cli_render.h"

#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "api/json_text.h"
#include "service/cli/cli_common.h"
#include "service/render/plan_scene.h"

namespace jp::cli {
namespace {

constexpr const char* kUsage =
    "usage: jampacker render PLAN.json -o OUT.png|OUT.svg [--bin K] [--step N] [--width PX]\n"
    "                        [--format png|svg]\n"
    "\n"
    "Draws bin K of PLAN.json (a plan as `jampacker pack` writes it, or - for standard input):\n"
    "an isometric view from the front right, boxes coloured by SKU with outlines, the bin's\n"
    "outline, a title line and a legend. The order is not needed.\n"
    "\n"
    "  -o, --output OUT  where to write the picture (- for standard output, with --format)\n"
    "  --format F        png or svg; default: from OUT's extension (.png, .svg)\n"
    "  --bin K           the bin's index, from 0 (default 0)\n"
    "  --step N          only the first N placements in sequence order (default: all)\n"
    "  --width PX        the picture's width, 64 to 4096 (default 800); the height follows\n"
    "\n"
    "Exit codes: 0 written, 1 internal failure, 2 bad arguments, an unreadable plan, no bin K,\n"
    "or a step beyond the bin's placements.\n";

// A value of an integer option in [lo, hi], or an error message naming it.
std::optional<std::int64_t> IntegerOption(const Arguments& args, const std::string& name,
                                          std::int64_t lo, std::int64_t hi, std::int64_t fallback,
                                          std::string* error) {
  auto it = args.values.find(name);
  if (it == args.values.end()) return fallback;
  std::int64_t v = 0;
  std::size_t used = 0;
  try {
    v = std::stoll(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != it->second.size() || v < lo || v > hi) {
    *error = name + ": must be an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
    return std::nullopt;
  }
  return v;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  if (s.size() <= suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    const char c = s[s.size() - suffix.size() + i];
    if ((c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c) != suffix[i]) return false;
  }
  return true;
}

}  // namespace

int RunRender(const std::vector<std::string>& args) {
  Result<Arguments> parsed =
      ParseArguments(args, {"-o", "--output", "--format", "--bin", "--step", "--width"});
  if (!parsed.ok()) return UsageError("render: " + parsed.status().message(), kUsage);
  if (parsed->help) {
    std::cout << kUsage;
    return kExitOk;
  }
  if (parsed->positional.size() != 1) return UsageError("render: expected one PLAN.json", kUsage);
  std::string output;
  for (const char* name : {"-o", "--output"}) {
    if (auto it = parsed->values.find(name); it != parsed->values.end()) output = it->second;
  }
  if (output.empty()) return UsageError("render: -o OUT.png or OUT.svg is required", kUsage);
  std::optional<render::Format> format;
  if (EndsWith(output, ".png")) format = render::Format::kPng;
  if (EndsWith(output, ".svg")) format = render::Format::kSvg;
  if (auto it = parsed->values.find("--format"); it != parsed->values.end()) {
    if (it->second != "png" && it->second != "svg") {
      return UsageError("--format: must be png or svg", kUsage);
    }
    format = it->second == "png" ? render::Format::kPng : render::Format::kSvg;
  }
  if (!format) {
    return UsageError("render: cannot tell the format of '" + output +
                          "': name it .png or .svg, or give --format",
                      kUsage);
  }
  std::string error;
  const std::optional<std::int64_t> bin = IntegerOption(*parsed, "--bin", 0, INT64_MAX, 0, &error);
  const std::optional<std::int64_t> step =
      bin ? IntegerOption(*parsed, "--step", 0, INT64_MAX, -1, &error) : std::nullopt;
  const std::optional<std::int64_t> width =
      step ? IntegerOption(*parsed, "--width", render::kMinWidth, render::kMaxWidth,
                           render::kDefaultWidth, &error)
           : std::nullopt;
  if (!width) return UsageError(error, kUsage);

  const std::string& path = parsed->positional[0];
  Result<std::string> text = ReadInput(path);
  if (!text.ok()) {
    std::cerr << "error: " << text.status().message() << "\n";
    return kExitBadInput;
  }
  api::ValidationErrors errors;
  std::optional<nlohmann::json> plan =
      api::ParseJsonText(*text, api::OrderLimits{}.max_depth, &errors);
  if (!plan) {
    PrintErrors(DisplayName(path), errors);
    return kExitBadInput;
  }
  render::PlanScene scene = render::ReadPlanScene(*plan, *bin);
  if (scene.no_such_bin) {
    std::cerr << "error: " << DisplayName(path) << ": --bin " << *bin << ": the plan has "
              << scene.bins << (scene.bins == 1 ? " bin" : " bins") << "\n";
    return kExitBadInput;
  }
  if (!scene.scene) {
    PrintErrors(DisplayName(path), scene.errors);
    if (plan->is_object() && plan->contains("result") && !plan->contains("bins")) {
      std::cerr << "note: this looks like a job document; its plan is its \"result\"\n";
    }
    return kExitBadInput;
  }
  Result<std::string> picture =
      render::RenderPicture(*scene.scene, {static_cast<int>(*width), *step}, *format);
  if (!picture.ok()) {
    std::cerr << "error: " << DisplayName(path) << ": bin " << *bin << ": "
              << picture.status().message() << "\n";
    return picture.status().code() == StatusCode::kInvalidArgument ? kExitBadInput : kExitFailure;
  }
  Status written = WriteOutput(output, *picture);
  if (!written.ok()) {
    std::cerr << "error: " << written.message() << "\n";
    return kExitBadInput;
  }
  std::cerr << "render: bin " << *bin << ", "
            << (*step < 0 ? scene.scene->boxes.size() : static_cast<std::size_t>(*step)) << " of "
            << scene.scene->boxes.size() << " placements -> " << DisplayName(output) << "\n";
  return kExitOk;
}

}  // namespace jp::cli

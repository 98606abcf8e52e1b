#include "service/cli/cli_execute.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "api/cell_json.h"
#include "api/execute_plan.h"
#include "api/execution_json.h"
#include "api/json_text.h"
#include "executor/cell/reference_cells.h"
#include "service/cli/cli_common.h"

namespace jp::cli {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr const char* kUsage =
    "usage: jampacker execute PLAN.json --cell CELL [--order ORDER.json] [--no-frm] [--seed N]\n"
    "                         [-o OUT.ndjson]\n"
    "\n"
    "Runs the plan on a simulated robot cell (the executor of `POST /v1/jobs/{id}/executions`\n"
    "in simulate mode): per box the arm's joint trajectory, the simulated placement and its\n"
    "sensing, the fault recovery module's scores, retries and learned offsets. Writes one JSON\n"
    "event a line (NDJSON, each with its \"seq\"), the last one \"done\" with the summary.\n"
    "\n"
    "  PLAN.json          a plan, or a job document (GET /v1/jobs/{id}) whose \"result\" is the "
    "plan\n"
    "  --cell CELL        a cell document (CELL.json) or a reference cell: kr120r2500pro,\n"
    "                     kr150r3100-2\n"
    "  --order ORDER      the plan's order (required unless the job document carries \"order\")\n"
    "  --no-frm           run without the fault recovery module (the paper's comparison)\n"
    "  --seed N           the simulated cell's error and sensor noise seed (default 1)\n"
    "  -o, --output OUT   where to write the events (default: standard output)\n"
    "\n"
    "Exit codes: 0 executed, 2 bad arguments or unreadable plan, order or cell, 1 the execution\n"
    "failed (e.g. a placement the arm cannot reach).\n";

// Writes each event as a line as it comes (the run may be long: a reader sees progress).
class LineSink final : public exec::ExecutionSink {
 public:
  explicit LineSink(std::ostream& out) : out_(out) {}
  void SetInstance(const Instance& instance) { instance_ = instance; }
  Status Emit(const exec::ExecutionEvent& event) override {
    ordered_json line = api::ExecutionEventToJson(event, instance_ ? &*instance_ : nullptr);
    if (event.type == exec::EventType::kDone) {
      done_ = std::move(line);  // written with the summary
      return Status::Ok();
    }
    Write(std::move(line));
    return out_ ? Status::Ok() : Status::Internal("cannot write the events");
  }
  void Finish(const ordered_json& summary) {
    ordered_json done = done_.value_or(ordered_json{{"type", "done"}});
    done["summary"] = summary;
    Write(std::move(done));
    out_.flush();
  }

 private:
  void Write(ordered_json line) {
    ordered_json out = {{"seq", ++seq_}};
    for (auto& [key, value] : line.items()) out[key] = value;
    out_ << out.dump(-1, ' ', false, json::error_handler_t::replace) << "\n";
  }
  std::ostream& out_;
  std::optional<Instance> instance_;
  std::optional<ordered_json> done_;
  std::int64_t seq_ = 0;
};

// The cell named by --cell: a reference name or a cell document file.
std::optional<exec::Cell> LoadCell(const std::string& arg) {
  if (std::optional<exec::Cell> ref = exec::ReferenceCell(arg)) return ref;
  Result<std::string> text = ReadInput(arg);
  if (!text.ok()) {
    std::cerr << "error: --cell: " << text.status().message()
              << " (nor is it a reference cell: kr120r2500pro, kr150r3100-2)\n";
    return std::nullopt;
  }
  api::ValidationErrors errors;
  std::optional<exec::Cell> cell = api::ParseCell(*text, &errors);
  if (!cell) PrintErrors(DisplayName(arg), errors);
  return cell;
}

}  // namespace

int RunExecute(const std::vector<std::string>& args) {
  Result<Arguments> parsed =
      ParseArguments(args, {"--cell", "--order", "--seed", "-o", "--output"}, {"--no-frm"});
  if (!parsed.ok()) return UsageError("execute: " + parsed.status().message(), kUsage);
  if (parsed->help) {
    std::cout << kUsage;
    return kExitOk;
  }
  if (parsed->positional.size() != 1) return UsageError("execute: expected one PLAN.json", kUsage);
  auto value = [&](const char* name) -> std::optional<std::string> {
    auto it = parsed->values.find(name);
    if (it == parsed->values.end()) return std::nullopt;
    return it->second;
  };
  std::optional<std::string> cell_arg = value("--cell");
  if (!cell_arg) return UsageError("execute: --cell CELL is required", kUsage);

  api::ExecutionSettings settings;
  settings.frm.enabled = parsed->flags.count("--no-frm") == 0;
  if (std::optional<std::string> seed = value("--seed")) {
    json doc = {{"options", {{"seed", json::parse(*seed, nullptr, false)}}}};
    api::ValidationErrors errors;
    std::optional<api::ExecutionSettings> s = api::ParseExecutionSettings(doc, &errors);
    if (!s) return UsageError("--seed: must be an integer in [0, 9007199254740992]", kUsage);
    settings.seed = s->seed;
  }
  std::string output = value("-o").value_or(value("--output").value_or("-"));

  const std::string& plan_path = parsed->positional[0];
  Result<std::string> plan_text = ReadInput(plan_path);
  if (!plan_text.ok()) {
    std::cerr << "error: " << plan_text.status().message() << "\n";
    return kExitBadInput;
  }
  api::ValidationErrors errors;
  std::optional<json> doc = api::ParseJsonText(*plan_text, 32, &errors);
  if (!doc) {
    PrintErrors(DisplayName(plan_path), errors);
    return kExitBadInput;
  }
  // A job document (as `jampacker check` tells one): its result is the plan.
  std::string plan_json = *plan_text;
  std::optional<std::string> order_text;
  const bool job = doc->is_object() && !doc->contains("bins") && doc->contains("id") &&
                   doc->contains("status") && (*doc)["status"].is_string();
  if (job) {
    if ((*doc)["status"] != "succeeded" || !doc->contains("result") ||
        !(*doc)["result"].is_object()) {
      std::cerr << "error: " << DisplayName(plan_path)
                << ": a job document without a plan (status \""
                << (*doc)["status"].get<std::string>() << "\"; GET /v1/jobs/{id} has it)\n";
      return kExitBadInput;
    }
    plan_json = (*doc)["result"].dump();
    if (doc->contains("order") && (*doc)["order"].is_object()) order_text = (*doc)["order"].dump();
    std::cerr << "execute: read the plan from the job document's /result\n";
  }
  if (std::optional<std::string> order_path = value("--order")) {
    Result<std::string> text = ReadInput(*order_path);
    if (!text.ok()) {
      std::cerr << "error: " << text.status().message() << "\n";
      return kExitBadInput;
    }
    order_text = OrderJsonText(*text, DisplayName(*order_path));
    if (!order_text) return kExitBadInput;
  }
  if (!order_text) return UsageError("execute: --order ORDER.json is required", kUsage);
  std::optional<exec::Cell> cell = LoadCell(*cell_arg);
  if (!cell) return kExitBadInput;

  std::ofstream file;
  if (output != "-") {
    file.open(output, std::ios::binary | std::ios::trunc);
    if (!file) {
      std::cerr << "error: cannot write " << output << "\n";
      return kExitBadInput;
    }
  }
  std::ostream& out = output == "-" ? std::cout : file;
  LineSink sink(out);
  api::ExecutePlanInput input;
  input.order_text = *order_text;
  input.plan_text = plan_json;
  input.cell = *cell;
  input.settings = settings;
  errors = {};
  Result<api::ExecutePlanResult> result =
      api::ExecutePlan(input, nullptr, nullptr, sink, &errors,
                       [&](const Instance& instance) { sink.SetInstance(instance); });
  if (!result.ok()) {
    if (!errors.errors.empty()) {
      const bool plan_fault = result.status().message().rfind("invalid plan", 0) == 0;
      PrintErrors(plan_fault ? DisplayName(plan_path) : "order", errors);
      return kExitBadInput;
    }
    std::cerr << "error: execute: " << result.status().ToString() << "\n";
    return result.status().code() == StatusCode::kInvalidArgument ? kExitBadInput : kExitFailure;
  }
  sink.Finish(result->summary_json);
  const exec::ExecutionSummary& s = result->summary;
  std::fprintf(stderr,
               "execute: %d placements, %d attempts, %d rectifications, %d manual interventions, "
               "%.1f s of motion (%.0f picks/h)\n",
               s.placements, s.attempts, s.rectifications, s.manual_interventions, s.duration,
               s.picks_per_hour);
  return out ? kExitOk : kExitFailure;
}

}  // namespace jp::cli

// Runs the real `jampacker` binary: exit codes, messages naming the bad field, and the
// pack -> check round trip on the examples.
// These cover service/main.cpp, service/cli/cli_pack.cpp and cli_check.cpp (and the `serve`
// entry of service/serve/serve_command.cpp with tests/e2e), which have no unit tests of their own.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../api/exact_plan_check.h"
#include "core/planners/registry.h"

namespace {

using nlohmann::json;

const std::string kExamples = JP_SOURCE_DIR "/examples/";

struct Outcome {
  int code = -1;
  std::string out, err;
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

class Cli : public testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = testing::TempDir() + "jampacker-cli-XXXXXX";
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern + "/";
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }

  std::string Path(const std::string& name) const { return dir_ + name; }
  std::string Write(const std::string& name, const std::string& text) const {
    WriteFile(Path(name), text);
    return Path(name);
  }

  // `jampacker ARGS` (ARGS as shell words) with `stdin_text` on standard input.
  Outcome Jampacker(const std::string& args, const std::string& stdin_text = "") const {
    WriteFile(Path("stdin"), stdin_text);
    std::string command = std::string("'") + JAMPACKER_BIN + "' " + args + " < '" + Path("stdin") +
                          "' > '" + Path("stdout") + "' 2> '" + Path("stderr") + "'";
    int status = std::system(command.c_str());
    Outcome run;
    run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run.out = ReadFile(Path("stdout"));
    run.err = ReadFile(Path("stderr"));
    return run;
  }

  std::string dir_;
};

std::string Quote(const std::string& s) { return "'" + s + "'"; }

// ---- malformed orders: exit 2 and the field named by JSON pointer ----

struct BadOrder {
  const char* name;
  std::string body;
  const char* expected;  // must appear in stderr
};

std::string Order(const std::string& bin, const std::string& items, const std::string& extra = "") {
  return "{" + extra + "\"bin\": " + bin + ", \"items\": " + items + "}";
}
const std::string kBin = R"({"size": [100, 100, 100]})";
std::string Item(const std::string& fields) {
  return R"([{"sku": "A", "size": [10, 10, 10])" + (fields.empty() ? "" : ", " + fields) + "}]";
}
const std::string kItems = Item("");

std::vector<BadOrder> BadOrders() {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  return {
      {"NotJson", "this is not json", "not valid JSON: "},
      {"EmptyBody", "", "not valid JSON: "},
      {"TruncatedJson", R"({"bin": {"size": [1, 2)", "not valid JSON: "},
      {"NaNLiteral", Order(R"({"size": [NaN, 1, 1]})", kItems), "not valid JSON: "},
      {"NumberOverflow", Order(R"({"size": [1e400, 1, 1]})", kItems),
       "not valid JSON: number overflow"},
      {"TopLevelArray", "[1, 2, 3]", ": must be a JSON object"},
      {"MissingBin", R"({"items": )" + kItems + "}", "/bin: is required"},
      {"BinNotObject", Order("[100, 100, 100]", kItems), "/bin: must be an object"},
      {"MissingItems", R"({"bin": )" + kBin + "}", "/items: is required"},
      {"EmptyItems", Order(kBin, "[]"), "/items: must not be empty"},
      {"ItemsNotArray", Order(kBin, "{}"), "/items: must be an array"},
      {"ItemNotObject", Order(kBin, "[7]"), "/items/0: must be an object"},
      {"MissingSku", Order(kBin, R"([{"size": [1, 1, 1]}])"), "/items/0/sku: is required"},
      {"BinSizeTwoNumbers", Order(R"({"size": [100, 100]})", kItems),
       "/bin/size: must be an array of 3 numbers"},
      {"ItemSizeFourNumbers", Order(kBin, R"([{"sku": "A", "size": [1, 2, 3, 4]}])"),
       "/items/0/size: must be an array of 3 numbers"},
      {"NegativeSize", Order(kBin, R"([{"sku": "A", "size": [1, -2, 3]}])"),
       "/items/0/size/1: must be > 0"},
      {"ZeroSize", Order(R"({"size": [100, 100, 0]})", kItems), "/bin/size/2: must be > 0"},
      {"NaNString", Order(kBin, R"([{"sku": "A", "size": ["NaN", 1, 1]}])"),
       "/items/0/size/0: must be a number"},
      {"HugeSize", Order(kBin, R"([{"sku": "A", "size": [1e308, 1, 1]}])"),
       "/items/0/size/0: must be <= 1000000"},
      {"UnknownPlanner", Order(kBin, kItems, R"("planner": "greedy", )"),
       "/planner: must be one of jampack, ep-ffd, layered, heightmap, quasi-online, auto"},
      {"UnknownRotation", Order(kBin, Item(R"("rotation": "sideways")")),
       "/items/0/rotation: must be one of any, upright, none"},
      {"QuantityZero", Order(kBin, Item(R"("quantity": 0)")),
       "/items/0/quantity: must be an integer in [1, 200000]"},
      {"QuantityHuge", Order(kBin, Item(R"("quantity": 1e9)")),
       "/items/0/quantity: must be an integer in [1, 200000]"},
      {"QuantityFractional", Order(kBin, Item(R"("quantity": 2.5)")),
       "/items/0/quantity: must be an integer in [1, 200000]"},
      {"QuantityString", Order(kBin, Item(R"("quantity": "3")")),
       "/items/0/quantity: must be an integer in [1, 200000]"},
      {"NegativeWeight", Order(kBin, Item(R"("weight": -1)")),
       "/items/0/weight: must be a number >= 0"},
      {"MaxWeightString", Order(R"({"size": [100, 100, 100], "max_weight": "500"})", kItems),
       "/bin/max_weight: must be a number >= 0"},
      {"MinSupportTooLarge", Order(kBin, kItems, R"("options": {"min_support": 1.5}, )"),
       "/options/min_support: must be a number in [0, 1]"},
      {"KeepOrderString", Order(kBin, kItems, R"("options": {"keep_order": "yes"}, )"),
       "/options/keep_order: must be true or false"},
      {"UnitsParsec", Order(kBin, kItems, R"("units": "parsec", )"),
       "/units: must be one of mm, cm, m, in"},
      {"OrderIdNumber", Order(kBin, kItems, R"("order_id": 42, )"), "/order_id: must be a string"},
      {"TooManyUnits", Order(kBin, R"([{"sku": "A", "size": [1, 1, 1], "quantity": 150000},
                                        {"sku": "B", "size": [1, 1, 1], "quantity": 150000}])"),
       "/items: must have at most 200000 units in all"},
      {"DuplicateLine",
       Order(kBin, R"([{"sku": "A", "size": [1, 2, 3]}, {"sku": "A", "size": [3, 2, 1]}])"),
       "/items/1: has the same sku and size as /items/0"},
      {"DeepNesting100000", Order(kBin, kItems, "\"x\": " + deep + ", "),
       "must not nest arrays and objects deeper than 32 levels"},
  };
}

class MalformedOrder : public Cli, public testing::WithParamInterface<BadOrder> {};

TEST_P(MalformedOrder, ExitsTwoNamingTheField) {
  const std::string path = Write("order.json", GetParam().body);
  Outcome run = Jampacker("pack " + Quote(path));
  EXPECT_EQ(run.code, 2) << run.err;
  EXPECT_NE(run.err.find("error: " + path + ": "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(GetParam().expected), std::string::npos) << run.err;
  EXPECT_EQ(run.out, "");
}

INSTANTIATE_TEST_SUITE_P(Table, MalformedOrder, testing::ValuesIn(BadOrders()),
                         [](const testing::TestParamInfo<BadOrder>& info) {
                           return info.param.name;
                         });

TEST_F(Cli, InvalidExampleReportsEveryError) {
  Outcome run = Jampacker("pack " + Quote(kExamples + "invalid-order.json"));
  EXPECT_EQ(run.code, 2);
  for (const char* pointer :
       {"/units:", "/planner:", "/bin/size:", "/items/0/quantity:", "/items/1/size/1:",
        "/items/1/weight:", "/items/2/rotation:", "/options/min_support:"}) {
    EXPECT_NE(run.err.find(pointer), std::string::npos) << pointer << "\n" << run.err;
  }
}

TEST_F(Cli, CheckAlsoValidatesTheOrder) {
  const std::string order = Write("order.json", Order(kBin, Item(R"("quantity": 0)")));
  const std::string plan = Write("plan.json", "{}");
  Outcome run = Jampacker("check " + Quote(order) + " " + Quote(plan));
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find(order + ": /items/0/quantity: "), std::string::npos) << run.err;
}

// ---- pack and check ----

class PackExample : public Cli, public testing::WithParamInterface<const char*> {};

TEST_P(PackExample, PlanPassesCheck) {
  const std::string order = kExamples + GetParam();
  const std::string plan = Path("plan.json");
  Outcome pack = Jampacker("pack " + Quote(order) + " -o " + Quote(plan));
  ASSERT_EQ(pack.code, 0) << pack.err;
  EXPECT_EQ(pack.out, "");
  json doc = json::parse(ReadFile(plan));
  EXPECT_EQ(doc["stats"]["placed"], doc["stats"]["units"]);
  Outcome check = Jampacker("check " + Quote(order) + " " + Quote(plan));
  EXPECT_EQ(check.code, 0) << check.out << check.err;
  EXPECT_EQ(check.out.rfind("plan is valid: ", 0), 0u) << check.out;
}

INSTANTIATE_TEST_SUITE_P(Examples, PackExample,
                         testing::Values("carton-mixed.json", "pallet-upright.json",
                                         "paper-table2.json", "stability.json"),
                         [](const testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           name = name.substr(0, name.find('.'));
                           name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
                           return name;
                         });

TEST_F(Cli, PackReadsStandardInputAndWritesStandardOutput) {
  Outcome run = Jampacker("pack -", ReadFile(kExamples + "paper-table2.json"));
  ASSERT_EQ(run.code, 0) << run.err;
  json plan = json::parse(run.out);
  EXPECT_EQ(plan["planner"], "jampack");
  EXPECT_EQ(plan["order_id"], "jampacker-paper-table-ii");
  EXPECT_EQ(plan["stats"]["bins"], 1);  // the paper's Table II: Jampack fits all three in one bin
  EXPECT_EQ(plan["bins"][0]["placements"][2]["position"], json({4, 0, 4}));
}

TEST_F(Cli, PlannerFlagOverridesTheOrder) {
  Outcome run = Jampacker("pack --planner ep-ffd " + Quote(kExamples + "paper-table2.json"));
  ASSERT_EQ(run.code, 0) << run.err;
  json plan = json::parse(run.out);
  EXPECT_EQ(plan["planner"], "ep-ffd");
  EXPECT_EQ(plan["stats"]["bins"], 2);  // Table II: EP-FFD finds no corner for the third box
  const std::string path = Write("plan.json", run.out);
  EXPECT_EQ(Jampacker("check " + Quote(kExamples + "paper-table2.json") + " " + Quote(path)).code,
            0);
}

TEST_F(Cli, EveryRegisteredPlannerIsReachableByFlag) {
  for (const jp::PlannerEntry& e : jp::PlannerRegistry()) {
    const std::string name(e.name);
    Outcome run =
        Jampacker("pack --planner " + name + " " + Quote(kExamples + "paper-table2.json"));
    ASSERT_EQ(run.code, 0) << name << ": " << run.err;
    json plan = json::parse(run.out);
    EXPECT_EQ(plan["planner"], name);
    // Table II: Jampack needs one bin, EP-FFD two; `auto` keeps the better.
    EXPECT_EQ(plan["stats"]["bins"], e.planner == jp::Planner::kEpFfd ? 2 : 1) << name;
  }
}

TEST_F(Cli, UnknownPlannerFlagIsBadInput) {
  Outcome run = Jampacker("pack --planner=greedy " + Quote(kExamples + "paper-table2.json"));
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(
      run.err.find(
          "--planner: must be one of jampack, ep-ffd, layered, heightmap, quasi-online, auto"),
      std::string::npos)
      << run.err;
}

TEST_F(Cli, CheckReadsTheOrderFromStandardInput) {
  const std::string plan = Path("plan.json");
  ASSERT_EQ(Jampacker("pack " + Quote(kExamples + "carton-mixed.json") + " -o " + Quote(plan)).code,
            0);
  Outcome run = Jampacker("check - " + Quote(plan), ReadFile(kExamples + "carton-mixed.json"));
  EXPECT_EQ(run.code, 0) << run.err;
}

// A copy of the carton example's plan, edited by `edit`, checked against the order.
class TamperedPlan : public Cli {
 protected:
  Outcome CheckEdited(const std::function<void(json&)>& edit) {
    const std::string order = kExamples + "carton-mixed.json";
    Outcome pack = Jampacker("pack " + Quote(order));
    EXPECT_EQ(pack.code, 0) << pack.err;
    json plan = json::parse(pack.out);
    edit(plan);
    return Jampacker("check " + Quote(order) + " " + Quote(Write("plan.json", plan.dump())));
  }
};

TEST_F(TamperedPlan, OverlapExitsThree) {
  Outcome run = CheckEdited([](json& plan) {
    json& placements = plan["bins"][0]["placements"];
    ASSERT_GE(placements.size(), 2u);
    placements[1]["position"] = placements[0]["position"];
  });
  EXPECT_EQ(run.code, 3) << run.out << run.err;
  EXPECT_NE(run.out.find("overlap"), std::string::npos) << run.out;
  EXPECT_NE(run.err.find("plan is invalid"), std::string::npos) << run.err;
}

TEST_F(TamperedPlan, MissingUnitExitsThree) {
  Outcome run = CheckEdited([](json& plan) { plan["bins"][0]["placements"].erase(0); });
  EXPECT_EQ(run.code, 3) << run.out << run.err;
  EXPECT_NE(run.out, "");
}

TEST_F(TamperedPlan, MissingFieldIsBadInput) {
  Outcome run = CheckEdited([](json& plan) {
    plan.erase("stats");
    plan["bins"][0]["placements"][0].erase("position");
  });
  EXPECT_EQ(run.code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("/bins/0/placements/0/position: is required"), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("/stats: is required"), std::string::npos) << run.err;
}

TEST_F(TamperedPlan, OffGridPositionIsBadInput) {
  Outcome run =
      CheckEdited([](json& plan) { plan["bins"][0]["placements"][0]["position"][0] = 0.25; });
  EXPECT_EQ(run.code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("/bins/0/placements/0/position/0: must be a multiple of the order's tick"),
            std::string::npos)
      << run.err;
}

TEST_F(TamperedPlan, UnknownSkuIsBadInput) {
  Outcome run = CheckEdited([](json& plan) { plan["bins"][0]["placements"][0]["sku"] = "NOPE"; });
  EXPECT_EQ(run.code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("/bins/0/placements/0/sku: "), std::string::npos) << run.err;
}

// Violations name the offending part of the plan by JSON pointer (array positions, never
// sequence numbers): the array is reversed first, so sequence and position differ.
TEST_F(TamperedPlan, ViolationsAreNamedByJsonPointer) {
  Outcome run = CheckEdited([](json& plan) {
    json& placements = plan["bins"][0]["placements"];
    ASSERT_GE(placements.size(), 3u);
    std::reverse(placements.begin(), placements.end());
    placements[1]["position"] = placements[0]["position"];
  });
  EXPECT_EQ(run.code, 3) << run.out << run.err;
  EXPECT_NE(run.out.find("/bins/0/placements/1: overlaps /bins/0/placements/0\n"),
            std::string::npos)
      << run.out;
  std::istringstream lines(run.out);
  for (std::string line; std::getline(lines, line);) {
    EXPECT_TRUE(line.rfind("/bins/", 0) == 0 || line.rfind("/stats/", 0) == 0 ||
                line.rfind("/unpacked/", 0) == 0 || line.rfind("order /items/", 0) == 0)
        << "not led by a pointer: " << line;
  }
}

TEST_F(TamperedPlan, OneViolationIsSingular) {
  Outcome run = CheckEdited([](json& plan) { plan["stats"]["volume_lower_bound"] = 7; });
  EXPECT_EQ(run.code, 3) << run.out << run.err;
  EXPECT_EQ(run.out.rfind("/stats/volume_lower_bound: is 7, expected ", 0), 0u) << run.out;
  EXPECT_EQ(std::count(run.out.begin(), run.out.end(), '\n'), 1) << run.out;
  EXPECT_NE(run.err.find("plan is invalid (1 violation reported)"), std::string::npos) << run.err;
}

TEST_F(Cli, ValidPlanCountsAreSingularOrPlural) {
  const std::string order = kExamples + "paper-table2.json";
  const std::string plan = Path("plan.json");
  ASSERT_EQ(Jampacker("pack " + Quote(order) + " -o " + Quote(plan)).code, 0);
  Outcome run = Jampacker("check " + Quote(order) + " " + Quote(plan));
  EXPECT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(run.out, "plan is valid: 1 bin, 3 placements\n");
  EXPECT_NE(run.err.find("check: read " + plan + " as a plan"), std::string::npos) << run.err;
}

// ---- check reads the body of GET /v1/jobs/{id} ----

class JobDocument : public Cli {
 protected:
  const std::string order_ = kExamples + "carton-mixed.json";
  json Plan() {
    Outcome pack = Jampacker("pack " + Quote(order_));
    EXPECT_EQ(pack.code, 0) << pack.err;
    return json::parse(pack.out);
  }
  static json Job(const std::string& status) {
    return {{"id", "j0123"},
            {"status", status},
            {"order_id", "PO-carton-mixed"},
            {"progress", {{"placed", 0}, {"total", 0}}},
            {"attempts", 1},
            {"created_at", "2026-12-14T04:10:27.123Z"},
            {"started_at", nullptr},
            {"finished_at", nullptr}};
  }
  Outcome Check(const json& doc) {
    return Jampacker("check " + Quote(order_) + " " + Quote(Write("job.json", doc.dump())));
  }
};

TEST_F(JobDocument, SucceededJobIsCheckedByItsResult) {
  json job = Job("succeeded");
  job["result"] = Plan();
  Outcome run = Check(job);
  EXPECT_EQ(run.code, 0) << run.out << run.err;
  EXPECT_EQ(run.out.rfind("plan is valid: ", 0), 0u) << run.out;
  EXPECT_NE(run.err.find("check: read the plan from the job document's /result (job j0123)"),
            std::string::npos)
      << run.err;
}

TEST_F(JobDocument, PointersLeadIntoTheResult) {
  json job = Job("succeeded");
  job["result"] = Plan();
  json& placements = job["result"]["bins"][0]["placements"];
  placements[1]["position"] = placements[0]["position"];
  Outcome run = Check(job);
  EXPECT_EQ(run.code, 3) << run.out << run.err;
  EXPECT_NE(run.out.find("/result/bins/0/placements/1: overlaps /result/bins/0/placements/0\n"),
            std::string::npos)
      << run.out;
  placements[1] = placements[0];
  placements[0].erase("position");
  run = Check(job);
  EXPECT_EQ(run.code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("/result/bins/0/placements/0/position: is required"), std::string::npos)
      << run.err;
}

TEST_F(JobDocument, JobWithoutAPlanIsBadInput) {
  json failed = Job("failed");
  failed["error"] = "time budget exceeded";
  Outcome run = Check(failed);
  EXPECT_EQ(run.code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("job j0123) with status \"failed\", which has no plan to check "
                         "(error: time budget exceeded)"),
            std::string::npos)
      << run.err;
  run = Check(Job("running"));
  EXPECT_EQ(run.code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("with status \"running\""), std::string::npos) << run.err;
  run = Check(Job("succeeded"));  // as listed by GET /v1/jobs, without its result
  EXPECT_EQ(run.code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find(": /result: a succeeded job document (job j0123) without its plan"),
            std::string::npos)
      << run.err;
}

TEST_F(Cli, ServeWorkersOutOfRangeNamesTheRange) {
  for (const char* value : {"0", "1025", "auto"}) {
    Outcome run = Jampacker(std::string("serve --workers ") + value);
    EXPECT_EQ(run.code, 2) << value;
    EXPECT_NE(run.err.find(std::string("bad value '") + value +
                           "' for --workers: expected an integer from 1 to 1024"),
              std::string::npos)
        << run.err;
  }
}

TEST_F(Cli, PlanThatIsNotJsonIsBadInput) {
  const std::string plan = Write("plan.json", "{\"bins\": [");
  Outcome run = Jampacker("check " + Quote(kExamples + "paper-table2.json") + " " + Quote(plan));
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find(plan + ": not valid JSON: "), std::string::npos) << run.err;
}

TEST_F(Cli, MissingFilesAreBadInput) {
  Outcome pack = Jampacker("pack " + Quote(Path("nope.json")));
  EXPECT_EQ(pack.code, 2);
  EXPECT_NE(pack.err.find("nope.json: cannot open"), std::string::npos) << pack.err;
  Outcome check =
      Jampacker("check " + Quote(kExamples + "paper-table2.json") + " " + Quote(Path("nope.json")));
  EXPECT_EQ(check.code, 2);
  Outcome out = Jampacker("pack " + Quote(kExamples + "paper-table2.json") + " -o " +
                          Quote(Path("no/such/dir.json")));
  EXPECT_EQ(out.code, 2);
  EXPECT_NE(out.err.find("cannot open for writing"), std::string::npos) << out.err;
}

// ---- usage ----

TEST_F(Cli, HelpAndVersion) {
  Outcome help = Jampacker("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("pack"), std::string::npos);
  EXPECT_NE(help.out.find("check"), std::string::npos);
  for (const char* command : {"pack", "check"}) {
    Outcome sub = Jampacker(std::string(command) + " --help");
    EXPECT_EQ(sub.code, 0) << command;
    EXPECT_EQ(sub.out.rfind(std::string("usage: jampacker ") + command, 0), 0u) << sub.out;
  }
  Outcome version = Jampacker("--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_EQ(version.out.rfind("jampacker ", 0), 0u) << version.out;
}

TEST_F(Cli, UsageErrorsExitTwo) {
  for (const char* args :
       {"", "frobnicate", "pack", "pack a.json b.json", "pack --bogus x.json", "pack -o",
        "check only-one.json", "check - -", "check --planner x a b"}) {
    Outcome run = Jampacker(args);
    EXPECT_EQ(run.code, 2) << args;
    EXPECT_NE(run.err.find("usage: jampacker"), std::string::npos) << args << "\n" << run.err;
  }
}

// ---- issue 6: plan text, string limits, duplicate members, self-consistent geometry ----

TEST_F(Cli, PackPrintsReadmeKeyOrderAndCompactArrays) {
  Outcome run = Jampacker("pack " + Quote(kExamples + "carton-mixed.json"));
  ASSERT_EQ(run.code, 0) << run.err;
  const std::string& text = run.out;
  // Top-level keys in the README's order, one per line.
  std::size_t at = 0;
  for (const char* key :
       {"\n  \"planner\": ", "\n  \"order_id\": ", "\n  \"units\": ", "\n  \"bins\": [",
        "\n  \"unpacked\": ", "\n  \"stats\": {\"bins\": ", "\n  \"stability\": {\"level\": "}) {
    std::size_t found = text.find(key, at);
    ASSERT_NE(found, std::string::npos) << key << " after offset " << at << ":\n" << text;
    at = found;
  }
  EXPECT_NE(text.find("\n      \"size\": ["), std::string::npos) << text;  // the bin's, one line
  // Each placement on one line, keys in the README's order.
  const std::regex placement(
      R"( {8}\{"sku": "[^"]+", "unit": \d+, "position": \[[-0-9.e]+, [-0-9.e]+, [-0-9.e]+\], )"
      R"("size": \[[-0-9.e]+, [-0-9.e]+, [-0-9.e]+\], "sequence": \d+, "support": [-0-9.e]+, )"
      R"("com_margin": ([-0-9.e]+|null), "load": ([-0-9.e]+|null)\},?)");
  std::istringstream lines(text);
  int placements = 0;
  const std::regex number_alone(R"(\s*[-0-9.e]+,?)");
  for (std::string line; std::getline(lines, line);) {
    EXPECT_FALSE(std::regex_match(line, number_alone)) << "a number on its own line:\n" << text;
    if (line.rfind("        {", 0) == 0) {
      EXPECT_TRUE(std::regex_match(line, placement)) << line;
      ++placements;
    }
  }
  json plan = json::parse(text);
  EXPECT_EQ(placements, plan["stats"]["placed"].get<int>());
  EXPECT_GT(placements, 0);
}

TEST_F(Cli, OversizedSkuIsBadInputWithAShortMessage) {
  const std::string sku(100 * 1024, 'S');
  const std::string items = R"([{"sku": ")" + sku + R"(", "size": [1, 1, 1], "quantity": 1000}])";
  const std::string order = Write("order.json", Order(kBin, items));
  Outcome run = Jampacker("pack " + Quote(order));
  EXPECT_EQ(run.code, 2) << run.err.substr(0, 500);
  EXPECT_NE(run.err.find("/items/0/sku: must be a non-empty string of at most 128 bytes"),
            std::string::npos)
      << run.err.substr(0, 500);
  EXPECT_LT(run.err.size(), 1000u) << run.err.substr(0, 500);
  EXPECT_EQ(run.out, "");
}

TEST_F(Cli, DuplicateMembersAreBadInput) {
  const std::string items = R"([{"sku": "A", "size": [10, 10, 10], "quantity": 1, "quantity": 5}])";
  const std::string order = Write("order.json", Order(kBin, items));
  Outcome pack = Jampacker("pack " + Quote(order));
  EXPECT_EQ(pack.code, 2) << pack.err;
  EXPECT_NE(pack.err.find("/items/0/quantity: duplicates an earlier member of the same object"),
            std::string::npos)
      << pack.err;

  // A plan read by check: the repeated member of a placement, by its pointer.
  const std::string good = Write("good.json", Order(kBin, Item(R"("quantity": 2)")));
  Outcome packed = Jampacker("pack " + Quote(good));
  ASSERT_EQ(packed.code, 0) << packed.err;
  std::string text = packed.out;
  const json placements = json::parse(text)["bins"][0]["placements"];
  ASSERT_EQ(placements.size(), 2u) << text;
  const int second = placements[0]["unit"] == 1 ? 0 : 1;  // the placement of unit 1
  const std::size_t where = text.find("\"unit\": 1, ");
  ASSERT_NE(where, std::string::npos) << text;
  text.insert(where, "\"unit\": 0, ");
  Outcome check = Jampacker("check " + Quote(good) + " " + Quote(Write("plan.json", text)));
  EXPECT_EQ(check.code, 2) << check.out << check.err;
  EXPECT_NE(check.err.find("/bins/0/placements/" + std::to_string(second) +
                           "/unit: duplicates an earlier member"),
            std::string::npos)
      << check.err;
}

TEST_F(Cli, RandomFiveDecimalPlansAreSelfConsistentAndPassCheck) {
  // Issue 6a through the real binary; the in-process test covers more orders (tests/api).
  for (std::uint64_t seed = 1001; seed <= 1030; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const json order_doc = jp::testing_exact::RandomFiveDecimalOrder(seed);
    const std::string order = Write("order.json", order_doc.dump());
    Outcome pack = Jampacker("pack " + Quote(order) + " -o " + Quote(Path("plan.json")));
    ASSERT_EQ(pack.code, 0) << pack.err;
    const json plan = json::parse(ReadFile(Path("plan.json")));
    std::vector<std::string> problems = jp::testing_exact::ExactPlanCheck::Run(order_doc, plan);
    EXPECT_TRUE(problems.empty()) << testing::PrintToString(problems);
    Outcome check = Jampacker("check " + Quote(order) + " " + Quote(Path("plan.json")));
    EXPECT_EQ(check.code, 0) << check.out << check.err;
  }
}

// ---- check --simulate: the physics verdict ----

// Two 400x400x200 mm boxes of 10 kg on a 1200x800 pallet; the second on the first, shifted by
// `shift` mm along x (min_support 0.4 lets a 240 mm shift, centre 40 mm past the edge, pass).
class Simulated : public Cli {
 protected:
  std::string Order() const {
    return Write("order.json", R"({"bin":{"size":[1200,800,1000]},"items":[{"sku":"A",
      "size":[400,400,200],"quantity":2,"weight":10}],"options":{"min_support":0.4}})");
  }
  // The packed plan (both boxes on the floor) with the second box moved onto the first.
  std::string Plan(int shift) const {
    Outcome pack = Jampacker("pack " + Quote(Order()));
    EXPECT_EQ(pack.code, 0) << pack.err;
    json plan = json::parse(pack.out);
    json& moved = plan["bins"][0]["placements"][1];
    moved["position"] = {shift, 0, 200};
    moved["support"] = (400 - shift) / 400.0;
    // The load path figures no longer hold for the moved box: declare none (a plan may omit them).
    for (json& p : plan["bins"][0]["placements"]) {
      p.erase("load");
      p.erase("com_margin");
    }
    plan["bins"][0].erase("cog");
    return Write("plan.json", plan.dump());
  }
};

TEST_F(Simulated, StablePlanExitsZero) {
  const std::string plan = Plan(100);
  Outcome run = Jampacker("check " + Quote(Order()) + " " + Quote(plan) + " --simulate");
  EXPECT_EQ(run.code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("plan is valid"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("simulation: bin 0: 2 units; settle: 0 moved"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("shake 0.2 g: 0 moved"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("moved: "), std::string::npos) << run.out;
}

TEST_F(Simulated, UnitBeyondTheEdgeMovesAndExitsOne) {
  // Valid for the checker (support 0.4 >= min_support 0.4), yet its centre overhangs.
  const std::string plan = Plan(240);
  Outcome check = Jampacker("check " + Quote(Order()) + " " + Quote(plan));
  EXPECT_EQ(check.code, 0) << check.out << check.err;
  Outcome run =
      Jampacker("check " + Quote(Order()) + " " + Quote(plan) + " --simulate --shake-g 0");
  EXPECT_EQ(run.code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("settle: 1 moved"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("moved: bin 0 sequence 1 sku A: settle "), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("shake"), std::string::npos) << run.out;  // shake-g 0: settle only
  EXPECT_NE(run.err.find("1 unit moved"), std::string::npos) << run.err;
}

TEST_F(Simulated, BadShakeGIsBadInput) {
  const std::string plan = Plan(0);
  for (const char* bad : {"1.5", "-0.1", "abc", "nan", "0.2x"}) {
    Outcome run = Jampacker("check " + Quote(Order()) + " " + Quote(plan) +
                            " --simulate --shake-g " + Quote(bad));
    EXPECT_EQ(run.code, 2) << bad;
    EXPECT_NE(run.err.find("--shake-g: must be a number in [0, 1]"), std::string::npos) << run.err;
  }
  Outcome alone = Jampacker("check " + Quote(Order()) + " " + Quote(plan) + " --shake-g 0.1");
  EXPECT_EQ(alone.code, 2);
  EXPECT_NE(alone.err.find("--shake-g needs --simulate"), std::string::npos) << alone.err;
  Outcome help = Jampacker("check --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--simulate"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("1 with --simulate"), std::string::npos) << help.out;
}

// ---- VMAC XML: pack order.xml, write packlist.xml, score any pack list ----

const std::string kVmac = JP_SOURCE_DIR "/tests/data/vmac/";

TEST_F(Cli, ScoreReproducesTheCompetitionsReference) {
  Outcome run = Jampacker("score " + Quote(kVmac + "Challenge2.order.xml") + " " +
                          Quote(kVmac + "Challenge2.packlist.xml"));
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("pallet 1: score 90.378330"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("volume_density               0.761528"), std::string::npos);
  EXPECT_NE(run.out.find("connections_below            2.677419 -> 0.892473"), std::string::npos);
  EXPECT_NE(run.out.find("height 369.000000 mm, weight 62.000000 kg"), std::string::npos);
  EXPECT_NE(run.out.find("mean over 1 pallet: 90.378330"), std::string::npos);

  Outcome json_run = Jampacker("score --json " + Quote(kVmac + "Challenge2.order.xml") + " " +
                               Quote(kVmac + "Challenge2.packlist.xml"));
  ASSERT_EQ(json_run.code, 0) << json_run.err;
  const json doc = json::parse(json_run.out);
  EXPECT_DOUBLE_EQ(doc["mean"].get<double>(), 90.37833);
  EXPECT_DOUBLE_EQ(doc["pallets"][0]["cog_inverse_relative_height"].get<double>(), 0.919767);
  EXPECT_EQ(doc["pallets"][0]["errors"], 0);
}

TEST_F(Cli, PackReadsOrderXmlAndWritesAPackListThatScores) {
  const std::string packlist = Path("packlist.xml");
  Outcome run =
      Jampacker("pack " + Quote(kVmac + "Challenge2.order.xml") + " -o " + Quote(packlist));
  ASSERT_EQ(run.code, 0) << run.err;
  const std::string xml = ReadFile(packlist);
  EXPECT_EQ(xml.rfind("<?xml", 0), 0u) << xml.substr(0, 100);
  EXPECT_NE(xml.find("<PackSequence>124</PackSequence>"), std::string::npos);
  Outcome scored =
      Jampacker("score " + Quote(kVmac + "Challenge2.order.xml") + " " + Quote(packlist));
  ASSERT_EQ(scored.code, 0) << scored.err;
  EXPECT_NE(scored.out.find("(124 boxes,"), std::string::npos) << scored.out;

  // The plan itself, as JSON: by default, and with --output-format json even to a .xml path.
  Outcome plan = Jampacker("pack " + Quote(kVmac + "Challenge2.order.xml"));
  ASSERT_EQ(plan.code, 0) << plan.err;
  EXPECT_EQ(json::parse(plan.out)["stats"]["placed"], 124);
  Outcome forced = Jampacker("pack --output-format json " + Quote(kVmac + "Challenge2.order.xml") +
                             " -o " + Quote(packlist));
  ASSERT_EQ(forced.code, 0) << forced.err;
  EXPECT_EQ(json::parse(ReadFile(packlist))["stats"]["placed"], 124);
  // A plan is scored as well as a pack list, and checked against the XML order.
  const std::string plan_path = Write("plan.json", plan.out);
  Outcome plan_score =
      Jampacker("score " + Quote(kVmac + "Challenge2.order.xml") + " " + Quote(plan_path));
  ASSERT_EQ(plan_score.code, 0) << plan_score.err;
  Outcome check =
      Jampacker("check " + Quote(kVmac + "Challenge2.order.xml") + " " + Quote(plan_path));
  EXPECT_EQ(check.code, 0) << check.err << check.out;
}

TEST_F(Cli, VmacFormatIsDetectedOrForced) {
  const std::string order = ReadFile(kVmac + "Challenge2.order.xml");
  Outcome stdin_run = Jampacker("pack - --output-format vmac", "\n  " + order);
  ASSERT_EQ(stdin_run.code, 0) << stdin_run.err;
  EXPECT_NE(stdin_run.out.find("<Response>"), std::string::npos);
  // Forced: a JSON order read as XML is a syntax error naming the file.
  const std::string json_order = Write("order.json", Order(kBin, kItems));
  Outcome forced = Jampacker("pack --format vmac " + Quote(json_order));
  EXPECT_EQ(forced.code, 2);
  EXPECT_NE(forced.err.find("not well-formed XML"), std::string::npos) << forced.err;
  EXPECT_EQ(forced.err.find("not valid JSON"), std::string::npos) << forced.err;
  Outcome bad_format = Jampacker("pack --format yaml " + Quote(json_order));
  EXPECT_EQ(bad_format.code, 2);
  EXPECT_NE(bad_format.err.find("--format: must be json or vmac"), std::string::npos);
}

TEST_F(Cli, BadVmacInputExitsTwoNamingTheElement) {
  const std::string bad_order =
      Write("order.xml",
            "<Message><PalletInit><Pallets><Pallet><Dimensions><Length>x</Length>"
            "</Dimensions></Pallet></Pallets></PalletInit></Message>");
  Outcome run = Jampacker("pack " + Quote(bad_order));
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("/Message/PalletInit/Pallets/Pallet/Dimensions/Length: must be a number"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("/Message/Order: is required"), std::string::npos) << run.err;

  const std::string bad_list = Write("packlist.xml",
                                     "<Response><PackList><PackPallets>"
                                     "</PackPallets></PackList>");
  Outcome score =
      Jampacker("score " + Quote(kVmac + "Challenge2.order.xml") + " " + Quote(bad_list));
  EXPECT_EQ(score.code, 2);
  EXPECT_NE(score.err.find("not well-formed XML"), std::string::npos) << score.err;

  const std::string empty_list =
      Write("empty.xml", "<Response><PackList><PackPallets/></PackList></Response>");
  score = Jampacker("score " + Quote(kVmac + "Challenge2.order.xml") + " " + Quote(empty_list));
  EXPECT_EQ(score.code, 2);
  EXPECT_NE(score.err.find("/Response/PackList/PackPallets/PackPallet: is required"),
            std::string::npos)
      << score.err;

  EXPECT_EQ(Jampacker("score " + Quote(kVmac + "Challenge2.order.xml")).code, 2);
  EXPECT_EQ(Jampacker("score - -").code, 2);
}

}  // namespace

// ---- execute: a plan on a simulated cell, NDJSON out ----

namespace {

const char* kPalletOrder = R"({"order_id": "PAL-CLI", "bin": {"size": [1200, 800, 1000]},
  "items": [{"sku": "CARTON", "size": [400, 300, 200], "quantity": 3}]})";
// The KR 120 reference cell with an exact arm (the plan's cartons touch; see tests/e2e).
const char* kExactCell = R"({"reference": "kr120r2500pro", "error_model": {"sigma_x": 0,
  "sigma_y": 0, "sigma_yaw_deg": 0, "bias_x": 0, "bias_y": 0, "bias_yaw_deg": 0, "drift_x": 0}})";

class Execute : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    order_ = Write("order.json", kPalletOrder);
    cell_ = Write("cell.json", kExactCell);
    Outcome pack = Jampacker("pack " + Quote(order_) + " -o " + Quote(Path("plan.json")));
    ASSERT_EQ(pack.code, 0) << pack.err;
    plan_ = Path("plan.json");
  }
  std::vector<json> Lines(const std::string& text) {
    std::vector<json> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(json::parse(line));
    return out;
  }
  std::string order_, cell_, plan_;
};

TEST_F(Execute, WritesEveryEventAsALineAndTheSummaryLast) {
  Outcome run = Jampacker("execute " + Quote(plan_) + " --order " + Quote(order_) + " --cell " +
                          Quote(cell_) + " --seed 4 -o " + Quote(Path("out.ndjson")));
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.err.find("execute: 3 placements"), std::string::npos) << run.err;
  std::vector<json> lines = Lines(ReadFile(Path("out.ndjson")));
  ASSERT_FALSE(lines.empty());
  std::set<std::string> types;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i]["seq"], i + 1);
    types.insert(lines[i]["type"].get<std::string>());
  }
  for (const char* t :
       {"warning", "bin", "segment", "attempt", "sensed", "fault_score", "placed", "done"}) {
    EXPECT_TRUE(types.count(t)) << t;
  }
  EXPECT_EQ(lines.back()["type"], "done");
  EXPECT_EQ(lines.back()["summary"]["placements"], 3);
}

TEST_F(Execute, AJobDocumentAndAReferenceCellByName) {
  json job = {{"id", "j0123"}, {"status", "succeeded"}, {"result", json::parse(ReadFile(plan_))}};
  const std::string job_path = Write("job.json", job.dump());
  Outcome run = Jampacker("execute " + Quote(job_path) + " --order " + Quote(order_) +
                          " --cell kr120r2500pro --no-frm");
  // The default error model may make the motion planner refuse a retry (exit 1); the events
  // up to there are written either way, and the job document's plan was read.
  EXPECT_TRUE(run.code == 0 || run.code == 1) << run.err;
  EXPECT_NE(run.err.find("read the plan from the job document's /result"), std::string::npos);
  EXPECT_FALSE(Lines(run.out).empty());
}

TEST_F(Execute, BadInputIsExitTwo) {
  EXPECT_EQ(Jampacker("execute " + Quote(plan_) + " --order " + Quote(order_)).code, 2);  // no cell
  Outcome no_order = Jampacker("execute " + Quote(plan_) + " --cell kr120r2500pro");
  EXPECT_EQ(no_order.code, 2);
  EXPECT_NE(no_order.err.find("--order"), std::string::npos) << no_order.err;
  const std::string bad_cell = Write("bad.json", R"({"reference": "kr120r2500pro", "rate_hz": 1})");
  Outcome cell = Jampacker("execute " + Quote(plan_) + " --order " + Quote(order_) + " --cell " +
                           Quote(bad_cell));
  EXPECT_EQ(cell.code, 2);
  EXPECT_NE(cell.err.find("/rate_hz"), std::string::npos) << cell.err;
  json queued = {{"id", "j1"}, {"status", "queued"}};
  Outcome job = Jampacker("execute " + Quote(Write("q.json", queued.dump())) + " --order " +
                          Quote(order_) + " --cell kr120r2500pro");
  EXPECT_EQ(job.code, 2);
  Outcome seed = Jampacker("execute " + Quote(plan_) + " --order " + Quote(order_) +
                           " --cell kr120r2500pro --seed -3");
  EXPECT_EQ(seed.code, 2);
  const std::string broken = Write("broken.json", R"({"bins": 3})");
  Outcome plan =
      Jampacker("execute " + Quote(broken) + " --order " + Quote(order_) + " --cell kr120r2500pro");
  EXPECT_EQ(plan.code, 2);
  EXPECT_NE(plan.err.find("/bins"), std::string::npos) << plan.err;
}

// ---- render: a bin of a plan as PNG or SVG (service/cli/cli_render.cpp) ----

int Occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The width and height in a PNG's IHDR (big-endian, right after the signature and chunk head).
std::pair<int, int> PngSize(const std::string& png) {
  auto be32 = [&](std::size_t at) {
    int v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(png.at(at + i));
    return v;
  };
  return {be32(16), be32(20)};
}

class Render : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    plan_ = Path("plan.json");
    ASSERT_EQ(
        Jampacker("pack " + Quote(kExamples + "carton-mixed.json") + " -o " + Quote(plan_)).code,
        0);
    placements_ = json::parse(ReadFile(plan_))["bins"][0]["placements"].size();
    ASSERT_GT(placements_, 1u);
  }
  std::string plan_;
  std::size_t placements_ = 0;
};

TEST_F(Render, PngAndSvgByExtension) {
  Outcome png = Jampacker("render " + Quote(plan_) + " --bin 0 -o " + Quote(Path("bin.png")));
  ASSERT_EQ(png.code, 0) << png.err;
  const std::string bytes = ReadFile(Path("bin.png"));
  ASSERT_EQ(bytes.substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_EQ(PngSize(bytes).first, 800);
  EXPECT_NE(png.err.find("of " + std::to_string(placements_) + " placements"), std::string::npos);
  ASSERT_EQ(Jampacker("render " + Quote(plan_) + " --width 300 -o " + Quote(Path("s.png"))).code,
            0);
  EXPECT_EQ(PngSize(ReadFile(Path("s.png"))).first, 300);

  Outcome svg = Jampacker("render " + Quote(plan_) + " -o " + Quote(Path("bin.SVG")));
  ASSERT_EQ(svg.code, 0) << svg.err;
  EXPECT_EQ(Occurrences(ReadFile(Path("bin.SVG")), "<g class=\"box\""), int(placements_));
  Outcome step = Jampacker("render - --step 1 --format svg -o -", ReadFile(plan_));
  ASSERT_EQ(step.code, 0) << step.err;
  EXPECT_EQ(Occurrences(step.out, "<g class=\"box\""), 1);
}

TEST_F(Render, BadInputIsExitTwoWithAReason) {
  struct Case {
    std::string args, stdin_text, in_err;
  };
  const std::string out = " -o " + Quote(Path("x.png"));
  const Case cases[] = {
      {Quote(plan_), "", "-o OUT.png or OUT.svg is required"},
      {Quote(plan_) + " -o " + Quote(Path("x.gif")), "", "name it .png or .svg"},
      {Quote(plan_) + " --bin 99" + out, "", "--bin 99: the plan has"},
      {Quote(plan_) + " --bin x" + out, "", "--bin: must be an integer"},
      {Quote(plan_) + " --step 100000" + out, "", "step must be from 0 to"},
      {Quote(plan_) + " --width 10" + out, "", "--width: must be an integer from 64 to 4096"},
      {"-" + out, R"({"bins": [{"size": [1, 1, 1], "placements": [{"sku": "A"}]}]})",
       "/bins/0/placements/0/position"},
      {"-" + out, "not json", "not valid JSON"},
      {Quote(Path("missing.json")) + out, "", "cannot open"},
  };
  for (const Case& c : cases) {
    Outcome run = Jampacker("render " + c.args, c.stdin_text);
    EXPECT_EQ(run.code, 2) << c.args << ": " << run.err;
    EXPECT_NE(run.err.find(c.in_err), std::string::npos) << c.args << ": " << run.err;
  }
  EXPECT_FALSE(std::ifstream(Path("x.png")).good());  // nothing written on an error
}

}  // namespace

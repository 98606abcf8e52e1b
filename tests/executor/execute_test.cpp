#include "executor/execute.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace jp::exec {
namespace {

constexpr double kMm = 0.001;  // the plans below are in millimetre ticks

// Two straight segments per move (transfer, place), 0.5 s each; a retry's regrasp is counted
// as one sampling-planner call so that the summary's sum can be checked.
class FakeMotion : public MotionPlanner {
 public:
  Result<MovePlan> PlanMove(const Cell&, const Scene& scene, const MoveRequest& r) override {
    requests.push_back(r);
    scene_sizes.push_back(static_cast<int>(scene.placed.size()));
    if (fail_at == static_cast<int>(requests.size()) - 1) {
      return Status::FailedPrecondition("place: no IK");
    }
    MovePlan plan;
    Joints mid = r.start, end = r.start;
    mid[0] += 0.05;
    end[0] += 0.1;
    plan.segments.push_back({r.from ? Stage::kRegrasp : Stage::kTransfer,
                             r.start_time,
                             {r.start, mid},
                             {0.5},
                             {0.1},
                             true});
    plan.segments.push_back({Stage::kPlace, r.start_time + 0.5, {mid, end}, {0.5}, {0.1}, true});
    plan.end = end;
    plan.rrt_calls = r.from ? 1 : 0;
    return plan;
  }
  std::vector<MoveRequest> requests;
  std::vector<int> scene_sizes;
  int fail_at = -1;
};

// The arm's scripted error (sensed - commanded) per attempt; past the script, none.
struct Script {
  double dx = 0, dy = 0;
  StatusCode code = StatusCode::kOk;
};
class ScriptedObserver : public PlacementObserver {
 public:
  explicit ScriptedObserver(std::vector<Script> script) : script_(std::move(script)) {}
  Result<BoxPose> Observe(const AttemptContext& c) override {
    contexts.push_back(c);
    const Script s = calls_ < script_.size() ? script_[calls_] : Script{};
    ++calls_;
    if (s.code != StatusCode::kOk) return Status(s.code, "scripted");
    BoxPose p = c.commanded.pose;
    p.x += s.dx;
    p.y += s.dy;
    return p;
  }
  std::vector<AttemptContext> contexts;

 private:
  std::vector<Script> script_;
  std::size_t calls_ = 0;
};

class RecordingSink : public ExecutionSink {
 public:
  Status Emit(const ExecutionEvent& e) override {
    if (stop_at == static_cast<int>(events.size())) return Status::Cancelled("stop");
    events.push_back(e);
    return Status::Ok();
  }
  std::string Types() const {
    std::string out;
    for (const ExecutionEvent& e : events) out += std::string(EventTypeName(e.type)) + " ";
    return out;
  }
  int Count(EventType t) const {
    int n = 0;
    for (const ExecutionEvent& e : events) n += e.type == t;
    return n;
  }
  std::vector<ExecutionEvent> events;
  int stop_at = -1;
};

Instance MakeInstance() {
  ItemType cube;
  cube.sku = "cube";
  cube.size = {200, 200, 200};
  cube.quantity = 12;
  cube.rotation = Rotation::kNone;
  InstanceBuilder builder;
  builder.SetBin({{1000, 800, 600}});
  builder.AddItem(cube);
  Result<Instance> in = std::move(builder).Build();
  EXPECT_TRUE(in.ok()) << in.status().ToString();
  return std::move(in).value();
}

Placement At(std::int64_t unit, Length x, Length y, int sequence) {
  Placement p;
  p.unit = unit;
  p.position = {x, y, 0};
  p.size = {200, 200, 200};
  p.sequence = sequence;
  return p;
}

// Three cubes 20 mm apart (10 % of 200 mm reserved around each), listed out of sequence.
Solution ThreeCubes() {
  Solution s;
  s.bins.resize(1);
  s.bins[0].placements = {At(2, 450, 10, 2), At(0, 10, 10, 0), At(1, 230, 10, 1)};
  return s;
}

ExecutionOptions Buffered() {
  ExecutionOptions o;
  o.plan_buffer = 0.1;
  o.frm.buffer = 0.1;
  return o;
}

// The arm is 15 mm off along x: the first cube is fault-safe (past the 10 mm tolerance, within
// the 20 mm threshold), rectified with the negated error; the learned offset puts the next two
// right at the first attempt.
TEST(Execute, EventOrderAndCountsWithARetry) {
  const Instance instance = MakeInstance();
  FakeMotion motion;
  ScriptedObserver observer({{0.015}, {0.015}, {0.015}, {0.015}});
  RecordingSink sink;
  ExecutionOptions options = Buffered();  // the paper's FRM: one error is learned whole
  options.frm.offset_estimate = FrmParams::OffsetEstimate::kWindowMean;
  options.frm.retry_negated_error = true;
  const Result<ExecutionSummary> r =
      Execute(instance, ThreeCubes(), kMm, Cell{}, options, motion, observer, sink);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(sink.Types(),
            "bin "
            "attempt segment segment sensed fault_score offset retry "
            "attempt segment segment sensed fault_score placed "
            "attempt segment segment sensed fault_score placed "
            "attempt segment segment sensed fault_score placed "
            "done ");
  EXPECT_EQ(r->placements, 3);
  EXPECT_EQ(r->attempts, 4);
  EXPECT_EQ(r->rectifications, 1);
  EXPECT_EQ(r->manual_interventions, 0);
  EXPECT_DOUBLE_EQ(r->duration, 4.0);
  EXPECT_DOUBLE_EQ(r->picks_per_hour, 3 * 3600 / 4.0);
  EXPECT_EQ(r->rrt_calls, 1);
  EXPECT_NEAR(r->final_offset.x, -0.015, 1e-12);
  EXPECT_NEAR(r->buffer_consumed, 0, 1e-9);  // every cube ends at its target

  // In sequence order: units 0, 1, 2 at x centres 0.11, 0.33, 0.55 m, base z 0, yaw 0.
  std::vector<double> placed_x;
  for (const ExecutionEvent& e : sink.events) {
    if (e.type == EventType::kPlaced) placed_x.push_back(e.sensed.x);
  }
  ASSERT_EQ(placed_x.size(), 3u);
  EXPECT_NEAR(placed_x[0], 0.11, 1e-12);
  EXPECT_NEAR(placed_x[1], 0.33, 1e-12);
  EXPECT_NEAR(placed_x[2], 0.55, 1e-12);
  const ExecutionEvent& fault = sink.events[5];
  EXPECT_EQ(fault.assessment.state, PlacementState::kFaultSafe);
  EXPECT_EQ(sink.events[6].message, "threshold");
  EXPECT_NEAR(sink.events[7].command.x, 0.11 - 0.015, 1e-12);  // the retry's command

  // The motion planner: from the conveyor, then the retry from the sensed pose; the clock runs
  // on; the scene holds the accepted boxes.
  ASSERT_EQ(motion.requests.size(), 4u);
  EXPECT_FALSE(motion.requests[0].from.has_value());
  ASSERT_TRUE(motion.requests[1].from.has_value());
  EXPECT_NEAR(motion.requests[1].from->x, 0.125, 1e-12);
  EXPECT_NEAR(motion.requests[2].to.x, 0.33 - 0.015, 1e-12);  // the learned offset
  EXPECT_DOUBLE_EQ(motion.requests[3].start_time, 3.0);
  EXPECT_DOUBLE_EQ(motion.requests[1].start[0], 0.1);
  EXPECT_EQ(motion.scene_sizes, (std::vector<int>{0, 0, 1, 2}));
  ASSERT_EQ(observer.contexts.size(), 4u);
  EXPECT_EQ(observer.contexts[1].attempt, 1);
  EXPECT_EQ(observer.contexts[3].step, 2);
}

// A planner that also plans the final retreat: one 0.25 s segment up from where the arm is.
class RetreatingMotion : public FakeMotion {
 public:
  Result<MovePlan> PlanRetreat(const Cell&, const Scene& scene, const Joints& start,
                               double start_time) override {
    retreats.push_back({static_cast<int>(scene.placed.size()), start_time});
    MovePlan plan;
    Joints up = start;
    up[1] += 0.05;
    plan.segments.push_back({Stage::kRetreat, start_time, {start, up}, {0.25}, {0.1}, false});
    plan.end = up;
    return plan;
  }
  std::vector<std::pair<int, double>> retreats;  // scene size, start time
};

// Simulate mode leaves the cup on each released box and retreats with the next move; the last
// box's retreat is planned at the end of the bin. Live mode retreats within every move.
TEST(Execute, SimulateModeRetreatsWithTheNextMoveLiveModeWithinEach) {
  const Instance instance = MakeInstance();
  {
    RetreatingMotion motion;
    ScriptedObserver observer({});
    RecordingSink sink;
    const Result<ExecutionSummary> r =
        Execute(instance, ThreeCubes(), kMm, Cell{}, Buffered(), motion, observer, sink);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    ASSERT_EQ(motion.requests.size(), 3u);
    EXPECT_FALSE(motion.requests[0].retreat_first);
    EXPECT_TRUE(motion.requests[1].retreat_first);
    EXPECT_TRUE(motion.requests[2].retreat_first);
    for (const MoveRequest& q : motion.requests) EXPECT_TRUE(q.end_on_release);
    ASSERT_EQ(motion.retreats.size(), 1u);
    EXPECT_EQ(motion.retreats[0].first, 3);  // after the last box, with it in the scene
    EXPECT_DOUBLE_EQ(motion.retreats[0].second, 3.0);
    EXPECT_DOUBLE_EQ(r->duration, 3.25);
    const std::string types = sink.Types();
    EXPECT_EQ(types.substr(types.size() - std::string("placed segment done ").size()),
              "placed segment done ");
    const ExecutionEvent& last = sink.events[sink.events.size() - 2];
    EXPECT_EQ(last.segment->stage, Stage::kRetreat);
    EXPECT_EQ(last.step, 2);  // the retreat from the last box, named by it
  }
  {
    RetreatingMotion motion;
    ScriptedObserver observer({});
    RecordingSink sink;
    ExecutionOptions live = Buffered();
    live.mode = ExecutionMode::kLive;
    const Result<ExecutionSummary> r =
        Execute(instance, ThreeCubes(), kMm, Cell{}, live, motion, observer, sink);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    ASSERT_EQ(motion.requests.size(), 3u);
    for (const MoveRequest& q : motion.requests) {
      EXPECT_FALSE(q.retreat_first);
      EXPECT_FALSE(q.end_on_release);
    }
    EXPECT_TRUE(motion.retreats.empty());
    EXPECT_DOUBLE_EQ(r->duration, 3.0);
  }
}

TEST(Execute, WarnsWhenThePlanReservedNoBuffer) {
  const Instance instance = MakeInstance();
  FakeMotion motion;
  ScriptedObserver observer({});
  RecordingSink sink;
  ExecutionOptions o;  // plan_buffer 0
  ASSERT_TRUE(Execute(instance, ThreeCubes(), kMm, Cell{}, o, motion, observer, sink).ok());
  ASSERT_FALSE(sink.events.empty());
  EXPECT_EQ(sink.events[0].type, EventType::kWarning);
  EXPECT_EQ(sink.Count(EventType::kWarning), 1);
  EXPECT_EQ(sink.Count(EventType::kPlaced), 3);
}

// Without the FRM a 30 mm error (faulty) is retried at the plan's target k = 3 times, then a
// person places the box.
TEST(Execute, ManualInterventionAfterKRetriesWithoutFrm) {
  const Instance instance = MakeInstance();
  Solution one;
  one.bins.resize(1);
  one.bins[0].placements = {At(0, 10, 10, 0)};
  FakeMotion motion;
  ScriptedObserver observer({{0.03}, {0.03}, {0.03}, {0.03}});
  RecordingSink sink;
  ExecutionOptions o = Buffered();
  o.frm.enabled = false;
  const Result<ExecutionSummary> r = Execute(instance, one, kMm, Cell{}, o, motion, observer, sink);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->attempts, 4);
  EXPECT_EQ(r->rectifications, 4);
  EXPECT_EQ(r->manual_interventions, 1);
  EXPECT_EQ(sink.Count(EventType::kRetry), 3);
  EXPECT_EQ(sink.Count(EventType::kOffset), 0);
  for (const MoveRequest& m : motion.requests) EXPECT_NEAR(m.to.x, 0.11, 1e-12);
  EXPECT_EQ(sink.events[sink.events.size() - 3].type, EventType::kManualIntervention);
  EXPECT_NEAR(sink.events[sink.events.size() - 2].sensed.x, 0.11, 1e-12);  // set by hand
  EXPECT_EQ(r->final_offset.x, 0);
}

TEST(Execute, ABoxNotSeenIsAManualIntervention) {
  const Instance instance = MakeInstance();
  FakeMotion motion;
  ScriptedObserver observer({{0, 0, StatusCode::kNotFound}});
  RecordingSink sink;
  const Result<ExecutionSummary> r =
      Execute(instance, ThreeCubes(), kMm, Cell{}, Buffered(), motion, observer, sink);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->manual_interventions, 1);
  EXPECT_EQ(r->placements, 3);
  EXPECT_EQ(sink.events[4].type, EventType::kManualIntervention);
  EXPECT_EQ(sink.events[5].type, EventType::kPlaced);
}

TEST(Execute, TheSinkAndTheObserverStopTheRun) {
  const Instance instance = MakeInstance();
  {
    FakeMotion motion;
    ScriptedObserver observer({});
    RecordingSink sink;
    sink.stop_at = 5;
    const Result<ExecutionSummary> r =
        Execute(instance, ThreeCubes(), kMm, Cell{}, Buffered(), motion, observer, sink);
    EXPECT_EQ(r.status().code(), StatusCode::kCancelled);
    EXPECT_EQ(sink.events.size(), 5u);
  }
  {
    FakeMotion motion;
    ScriptedObserver observer({{}, {0, 0, StatusCode::kDeadlineExceeded}});
    RecordingSink sink;
    const Result<ExecutionSummary> r =
        Execute(instance, ThreeCubes(), kMm, Cell{}, Buffered(), motion, observer, sink);
    EXPECT_EQ(r.status().code(), StatusCode::kDeadlineExceeded);
    EXPECT_EQ(sink.Count(EventType::kDone), 0);
  }
  {
    FakeMotion motion;
    motion.fail_at = 1;
    ScriptedObserver observer({});
    RecordingSink sink;
    const Result<ExecutionSummary> r =
        Execute(instance, ThreeCubes(), kMm, Cell{}, Buffered(), motion, observer, sink);
    // A move the arm cannot make is a manual intervention; the run goes on.
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    EXPECT_EQ(r->manual_interventions, 1);
    EXPECT_EQ(r->placements, 3);
    EXPECT_EQ(sink.Count(EventType::kManualIntervention), 1);
    EXPECT_EQ(sink.Count(EventType::kDone), 1);
  }
}

// Two cubes planned touching; the first lands 5 mm to the right (fault-free): the second's
// target moves 5 mm right, within its own 10 mm buffer. Each used half its buffer.
TEST(Execute, FeedbackShiftsLaterTargetsAndReportsTheBufferConsumed) {
  const Instance instance = MakeInstance();
  Solution touching;
  touching.bins.resize(1);
  touching.bins[0].placements = {At(0, 10, 10, 0), At(1, 210, 10, 1), At(2, 10, 400, 2)};
  FakeMotion motion;
  ScriptedObserver observer({{0.005}, {0}, {0}});
  RecordingSink sink;
  const Result<ExecutionSummary> r =
      Execute(instance, touching, kMm, Cell{}, Buffered(), motion, observer, sink);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->attempts, 3);
  ASSERT_EQ(motion.requests.size(), 3u);
  EXPECT_NEAR(motion.requests[1].to.x, 0.31 + 0.005, 1e-12);
  EXPECT_NEAR(motion.requests[2].to.x, 0.11, 1e-12);  // not in the way: not moved
  int shifted = 0;
  for (const ExecutionEvent& e : sink.events) {
    if (e.type == EventType::kAttempt && !e.message.empty()) {
      ++shifted;
      EXPECT_NE(e.message.find("(5.0, 0.0) mm"), std::string::npos) << e.message;
    }
  }
  EXPECT_EQ(shifted, 1);
  EXPECT_NEAR(r->buffer_consumed, (0.5 + 0.5 + 0) / 3, 1e-9);
}

// The shift stops at the box's own buffer: the first cube accepted 15 mm right (fault-safe, no
// retries allowed), the second moves 10 mm, not 15. (FRM off: no offset in the commands.)
TEST(Execute, FeedbackShiftStaysWithinTheBuffer) {
  const Instance instance = MakeInstance();
  Solution touching;
  touching.bins.resize(1);
  touching.bins[0].placements = {At(0, 10, 10, 0), At(1, 210, 10, 1)};
  FakeMotion motion;
  ScriptedObserver observer({{0.015}, {0}});
  RecordingSink sink;
  ExecutionOptions o = Buffered();
  o.frm.max_retries = 0;
  o.frm.enabled = false;
  const Result<ExecutionSummary> r =
      Execute(instance, touching, kMm, Cell{}, o, motion, observer, sink);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(motion.requests.size(), 2u);
  EXPECT_NEAR(motion.requests[1].to.x, 0.31 + 0.010, 1e-12);
  EXPECT_EQ(r->rectifications, 1);
  EXPECT_EQ(r->manual_interventions, 0);
  // 15 of 10 mm for the first (not clipped), 10 of 10 for the second.
  EXPECT_NEAR(r->buffer_consumed, (1.5 + 1.0) / 2, 1e-9);
}

// The simulated cell: the same seed gives the same run, another seed another.
TEST(Execute, SimulatedObserverIsDeterministicBySeed) {
  const Instance instance = MakeInstance();
  Solution plan;
  plan.bins.resize(1);
  int sequence = 0;
  for (Length x : {10, 230, 450, 670}) {
    for (Length y : {10, 230, 450})
      plan.bins[0].placements.push_back(At(sequence, x, y, sequence++));
  }
  const auto run = [&](std::uint64_t seed) {
    ExecutionOptions o = Buffered();
    o.seed = seed;
    const Cell cell;
    FakeMotion motion;
    RecordingSink sink;
    std::unique_ptr<PlacementObserver> observer = MakeSimulatedObserver(cell, o);
    const Result<ExecutionSummary> r =
        Execute(instance, plan, kMm, cell, o, motion, *observer, sink);
    EXPECT_TRUE(r.ok()) << r.status().ToString();
    std::vector<double> sensed;
    for (const ExecutionEvent& e : sink.events) {
      if (e.type == EventType::kSensed) sensed.push_back(e.sensed.x);
    }
    EXPECT_EQ(r->placements, 12);
    return sensed;
  };
  const std::vector<double> a = run(3), b = run(3), c = run(4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_GE(a.size(), 12u);
}

TEST(Execute, Names) {
  EXPECT_STREQ(EventTypeName(EventType::kFaultScore), "fault_score");
  EXPECT_STREQ(EventTypeName(EventType::kManualIntervention), "manual_intervention");
  EXPECT_STREQ(ExecutionModeName(ExecutionMode::kLive), "live");
}

}  // namespace
}  // namespace jp::exec

// One execute job from start to finish (README "Robot executor"): the plan job read from the
// store (it must be a succeeded pack job), the cell the execution carries with the stored
// cell's learned offset, api::ExecutePlan with the real arm motion planner and, in simulate mode,
// the simulated cell; in live mode an observer that waits for the cell's POSTed observations
// (CellStore::WaitObservation). Events go to the job's log (type = the executor's event name,
// payload = api::ExecutionEventToJson), a page at a time in one transaction; the summary is the
// job's result and the final offset is stored with the cell.
//
// Failures (the job's error): the plan job gone or not a succeeded pack job; the plan or order
// unreadable; no observation within observation_timeout_s in live mode ("no observation for bin
// B step S attempt A within T s: the cell needs a manual intervention"); a live execution whose
// worker stopped (it does not restart: the cell's state is unknown); the event log full.
// Cancellation is honoured between events and while waiting for an observation.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/model/status.h"
#include "executor/motion/motion_planner.h"
#include "service/common/env.h"
#include "service/store/cell_store.h"
#include "service/store/job_store.h"

namespace jp::service {

struct ExecutionRunContext {
  JobStore* jobs = nullptr;
  CellStore* cells = nullptr;
  Env* env = &RealEnv();
  Job job;  // as claimed
  std::string worker;
  // Reports progress (boxes placed) and renews the lease; `force` skips the throttle. False:
  // stop (canceled, or the lease was lost).
  std::function<bool(std::int64_t placed, bool force)> heartbeat;
  bool canceled = false;  // set by the runner when it stopped because heartbeat said so
  // Buffered events reach the store at least this often (and before every observation wait).
  std::chrono::milliseconds flush_interval{200};
  // How often a live wait re-reads the store (another replica's POST) and checks for cancel.
  std::chrono::milliseconds observation_poll{250};
  // Test hook: the motion planner to use (null: exec::MakeArmMotionPlanner).
  std::function<std::unique_ptr<exec::MotionPlanner>(std::uint64_t seed)> motion;
};

// Buffered events are flushed when this many are waiting (one transaction each flush).
inline constexpr std::size_t kExecutionEventBatch = 64;

// The summary JSON (the job's result), or the failure.
Result<std::string> RunExecution(ExecutionRunContext& ctx);

}  // namespace jp::service

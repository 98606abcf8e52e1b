// What the HTTP layer may know of the workers: readiness, load, and a nudge when a job is queued.
// An interface, so service/http links no worker code (WorkerPool implements it).
#pragma once

namespace jp::service {

class WorkerMonitor {
 public:
  virtual ~WorkerMonitor() = default;
  virtual int alive() const = 0;  // threads started and not exited
  virtual int busy() const = 0;   // claiming or running a job
  virtual void Wake() = 0;        // a job was queued: let an idle worker claim it now
};

}  // namespace jp::service

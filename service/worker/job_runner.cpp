#include "service/worker/job_runner.h"

#include "api/pack_order.h"

namespace jp::service {

Result<std::string> RunJob(const std::string& order_json, const RunOptions& options,
                           const ProgressFn& progress) {
  api::PackOptions pack;
  if (options.max_units > 0) pack.limits.max_units = options.max_units;
  pack.time_budget = options.time_budget;
  pack.quality = Quality::kFast;  // what an order that does not say gets: a plan within ~50 ms
  pack.progress = progress;
  pack.new_solution = options.new_solution;
  pack.stored_cell = options.stored_cell;
  return api::PackOrder(order_json, pack);
}

}  // namespace jp::service

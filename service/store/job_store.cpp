#include "service/store/job_store.h"

#include <string>

namespace jp::service {

Status CheckFinishStatus(JobStatus status) {
  if (IsFinished(status)) return Status::Ok();
  return Status::InvalidArgument(std::string("Finish needs a finished status, not ") + JobStatusName(status));
}

}  // namespace jp::service

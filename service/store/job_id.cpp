#include "service/store/job_id.h"

namespace jp::service {

std::string NewJobId(Env& env) { return "j" + RandomHex(env, kJobIdRandomBytes); }

}  // namespace jp::service

// Interim (helper i11-motion implements the profiles).
#include "executor/motion/trajectory.h"

namespace jp::exec {

const char* StageName(Stage s) {
  switch (s) {
    case Stage::kPick: return "pick";
    case Stage::kLift: return "lift";
    case Stage::kTransfer: return "transfer";
    case Stage::kApproach: return "approach";
    case Stage::kPlace: return "place";
    case Stage::kRelease: return "release";
    case Stage::kRetreat: return "retreat";
    case Stage::kRegrasp: return "regrasp";
    case Stage::kHome: return "home";
  }
  return "?";
}

}  // namespace jp::exec

// Timestamps as the log lines and the job documents write them.
#include "service/common/log.h"

#include <gtest/gtest.h>

namespace jp::service {
namespace {

TEST(HttpHelpers, Timestamps) {
  EXPECT_EQ(FormatTimestampMs(0), "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(FormatTimestampMs(1'797'222'627'123), "2026-12-14T04:30:27.123Z");
}

}  // namespace
}  // namespace jp::service

// Conditional GET of a job: If-None-Match against the job's ETag.
#include "service/http/handlers_jobs.h"

#include <gtest/gtest.h>

namespace jp::service {
namespace {

TEST(HttpHelpers, IfNoneMatch) {
  EXPECT_TRUE(IfNoneMatchHits("\"j1.3\"", "\"j1.3\""));
  EXPECT_TRUE(IfNoneMatchHits("W/\"j1.3\"", "\"j1.3\""));
  EXPECT_TRUE(IfNoneMatchHits("\"x\", \"j1.3\"", "\"j1.3\""));
  EXPECT_TRUE(IfNoneMatchHits("*", "\"j1.3\""));
  EXPECT_FALSE(IfNoneMatchHits("\"j1.2\"", "\"j1.3\""));
  EXPECT_FALSE(IfNoneMatchHits("j1.3", "\"j1.3\""));
  EXPECT_FALSE(IfNoneMatchHits("", "\"j1.3\""));
}

}  // namespace
}  // namespace jp::service

// Status and Result: codes by name, messages, and a Result holding either.
#include "core/model/status.h"

#include <string>

#include <gtest/gtest.h>

namespace jp {
namespace {

TEST(Status, DefaultIsOk) {
  Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kOk);
  EXPECT_EQ(s.ToString(), "OK");
}

TEST(Status, ToStringNamesTheCodeAndKeepsTheMessage) {
  Status s = Status::InvalidArgument("bad bin");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.message(), "bad bin");
  EXPECT_EQ(s.ToString(), "INVALID_ARGUMENT: bad bin");
  EXPECT_EQ(Status::DeadlineExceeded("late").ToString(), "DEADLINE_EXCEEDED: late");
}

TEST(Status, EveryCodeHasItsOwnName) {
  EXPECT_STREQ(StatusCodeName(StatusCode::kOk), "OK");
  EXPECT_STREQ(StatusCodeName(StatusCode::kNotFound), "NOT_FOUND");
  EXPECT_STREQ(StatusCodeName(StatusCode::kAlreadyExists), "ALREADY_EXISTS");
  EXPECT_STREQ(StatusCodeName(StatusCode::kFailedPrecondition), "FAILED_PRECONDITION");
  EXPECT_STREQ(StatusCodeName(StatusCode::kResourceExhausted), "RESOURCE_EXHAUSTED");
  EXPECT_STREQ(StatusCodeName(StatusCode::kCancelled), "CANCELLED");
  EXPECT_STREQ(StatusCodeName(StatusCode::kInternal), "INTERNAL");
  EXPECT_STREQ(StatusCodeName(StatusCode::kUnavailable), "UNAVAILABLE");
}

TEST(Result, HoldsAValueOrTheStatusExplainingItsAbsence) {
  Result<std::string> value = std::string("plan");
  ASSERT_TRUE(value.ok());
  EXPECT_EQ(*value, "plan");
  EXPECT_TRUE(value.status().ok());
  Result<std::string> none = Status::NotFound("no job");
  EXPECT_FALSE(none.ok());
  EXPECT_EQ(none.status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace jp

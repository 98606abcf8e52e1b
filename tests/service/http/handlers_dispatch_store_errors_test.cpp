// The store-error problems of handlers_dispatch.cpp: retryable store errors (busy, locked, a
// full disk: kUnavailable) are 503 problem+json with Retry-After, never 500; Create's own
// errors keep their problems.
#include "service/http/handlers_dispatch.h"

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace jp::service {
namespace {

const std::string* Header(const HttpResponse& res, const std::string& name) {
  return FindHeader(res.headers, name);
}

std::string Type(const HttpResponse& res) {
  return nlohmann::json::parse(res.body)["type"].get<std::string>();
}

TEST(StoreErrorProblemTest, RetryableErrorsAre503WithRetryAfter) {
  for (const HttpResponse& res :
       {StoreErrorProblem(Status::Unavailable("sqlite: execute: database or disk is full")),
        CreateJobProblem(Status::Unavailable("sqlite: execute: database is locked"))}) {
    EXPECT_EQ(res.status, 503);
    EXPECT_EQ(res.content_type, "application/problem+json");
    EXPECT_EQ(Type(res), "urn:jampacker:problem:unavailable");
    ASSERT_NE(Header(res, "Retry-After"), nullptr);
    EXPECT_EQ(*Header(res, "Retry-After"), "1");
  }
}

TEST(StoreErrorProblemTest, OtherErrorsKeepTheirProblems) {
  HttpResponse internal = StoreErrorProblem(Status::Internal("sqlite: corrupt"));
  EXPECT_EQ(internal.status, 500);
  EXPECT_EQ(Header(internal, "Retry-After"), nullptr);
  HttpResponse queue = CreateJobProblem(Status::ResourceExhausted("the queue is full"));
  EXPECT_EQ(queue.status, 503);
  EXPECT_EQ(Type(queue), "urn:jampacker:problem:queue-full");
  EXPECT_EQ(CreateJobProblem(Status::AlreadyExists("key")).status, 422);
}

}  // namespace
}  // namespace jp::service

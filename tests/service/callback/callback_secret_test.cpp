#include "service/callback/callback_secret.h"

#include <cstdio>
#include <fstream>

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

namespace jp::service {
namespace {

std::string ScratchPath(const char* name) {
  std::string path = ::testing::TempDir() + "jp_secret_" + std::to_string(::getpid()) + name;
  std::remove(path.c_str());
  return path;
}

TEST(CallbackSecret, IsCreatedOnceThenKept) {
  const std::string path = ScratchPath("created");
  Result<std::string> first = LoadOrCreateCallbackSecret(path, RealEnv());
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_EQ(first->size(), 64u);
  EXPECT_EQ(first->find_first_not_of("0123456789abcdef"), std::string::npos);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  Result<std::string> again = LoadOrCreateCallbackSecret(path, RealEnv());
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, *first);
  std::remove(path.c_str());
}

TEST(CallbackSecret, AGivenFileIsItsTrimmedTextAndMustBeLongEnough) {
  const std::string path = ScratchPath("given");
  std::ofstream(path) << "  " << std::string(40, 'k') << " \n";
  Result<std::string> secret = LoadOrCreateCallbackSecret(path, RealEnv());
  ASSERT_TRUE(secret.ok()) << secret.status().ToString();
  EXPECT_EQ(*secret, std::string(40, 'k'));
  std::ofstream(path) << std::string(kMinCallbackSecretBytes - 1, 'k') << "\n";
  Result<std::string> short_secret = LoadOrCreateCallbackSecret(path, RealEnv());
  EXPECT_EQ(short_secret.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(short_secret.status().message().find("32"), std::string::npos);
  std::remove(path.c_str());
  EXPECT_FALSE(LoadOrCreateCallbackSecret("/nonexistent-dir/secret", RealEnv()).ok());
}

}  // namespace
}  // namespace jp::service

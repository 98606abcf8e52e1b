// Job ids are bearer capabilities: 128 bits from the OS's secure random source, hex-encoded.
#include "service/store/job_id.h"

#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace jp::service {
namespace {

TEST(JobId, TenThousandIdsAreDistinctAndEveryBitIsAFairCoin) {
  constexpr int kIds = 10'000;
  std::set<std::string> ids;
  std::vector<int> ones(128, 0);
  for (int i = 0; i < kIds; ++i) {
    std::string id = NewJobId(RealEnv());
    ASSERT_EQ(id.size(), 33u) << id;
    ASSERT_EQ(id[0], 'j');
    for (int d = 0; d < 32; ++d) {
      char c = id[1 + d];
      ASSERT_TRUE((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')) << id;
      int v = c <= '9' ? c - '0' : c - 'a' + 10;
      for (int b = 0; b < 4; ++b) ones[d * 4 + b] += (v >> b) & 1;
    }
    ids.insert(std::move(id));
  }
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(kIds));
  // Each bit is Binomial(10^4, 1/2): sd 50, so +-300 (6 sd) fails a fair source with p < 1e-8
  // per bit, and catches a stuck or biased bit (a counter, a truncated or 64-bit source).
  for (int b = 0; b < 128; ++b) EXPECT_NEAR(ones[b], kIds / 2, 300) << "bit " << b;
}

TEST(JobId, ComesFromTheEnvsRandomSource) {
  // An Env whose "random" bytes are all 0xab: the id is exactly those bytes, nothing else mixed.
  class Fixed final : public Env {
   public:
    std::int64_t NowMs() override { return 0; }
    void RandomBytes(void* out, std::size_t n) override {
      for (std::size_t i = 0; i < n; ++i) static_cast<unsigned char*>(out)[i] = 0xab;
    }
    void SleepFor(std::chrono::milliseconds) override {}
  } fixed;
  std::string expected = "j";
  for (int i = 0; i < 16; ++i) expected += "ab";
  EXPECT_EQ(NewJobId(fixed), expected);
}

}  // namespace
}  // namespace jp::service

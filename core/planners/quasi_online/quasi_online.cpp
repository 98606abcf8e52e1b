// INTERIM (lead's interface commit): the oracle alone, every decision a fallback, until the
// policy tree lands (branch i10-policy replaces this file).
#include "core/planners/quasi_online/quasi_online.h"

#include <chrono>

namespace jp {

namespace {

class OracleOnly final : public QuasiOnlinePlanner {
 public:
  OracleOnly(const StabilityContext& stability, const Params& params)
      : oracle_(MakeHeightmapOnline(stability, params.heightmap)) {}

  int OpenBin() override { return oracle_->OpenBin(); }
  std::optional<OnlinePlacement> Propose(const ItemType& item, std::span<const ItemType> lookahead,
                                         std::span<const ItemType> still_to_come) const override {
    const auto start = std::chrono::steady_clock::now();
    auto p = oracle_->Propose(item, lookahead, still_to_come);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count();
    ++stats_.decisions;
    ++stats_.fallbacks;
    stats_.total_decision_ms += ms;
    stats_.max_decision_ms = std::max(stats_.max_decision_ms, ms);
    return p;
  }
  void Commit(const ItemType& item, const OnlinePlacement& p) override { oracle_->Commit(item, p); }
  void CloseBin(int bin) override { oracle_->CloseBin(bin); }
  std::vector<int> OpenBins() const override { return oracle_->OpenBins(); }
  const BinContents& Contents(int bin) const override { return oracle_->Contents(bin); }
  const FreeSpace* Space(int bin) const override { return oracle_->Space(bin); }
  QuasiOnlineStats Stats() const override { return stats_; }

 private:
  std::unique_ptr<OnlinePlanner> oracle_;
  mutable QuasiOnlineStats stats_;
};

}  // namespace

std::unique_ptr<QuasiOnlinePlanner> MakeQuasiOnline(const StabilityContext& stability,
                                                    const Params& params) {
  return std::make_unique<OracleOnly>(stability, params);
}

}  // namespace jp

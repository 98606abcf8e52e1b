// An independent reading of a plan, for tests (and random orders to read plans of): overlap,
// containment, support and unit counts recomputed from the plan's own JSON numbers with exact
// integer arithmetic (every number taken as the decimal it prints as, scaled by 10^9), sharing
// no code with api/ or core/. A plan that passes says what it means to any reader, not just to
// our checker with its tick grid.
// Header-only (nlohmann only), so that the CLI tests can use it on the real binary's output.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace jp::testing_exact {

using Fixed = std::int64_t;  // value * 10^9
using Wide = __int128;
constexpr int kDecimals = 9;

// The decimal a JSON number prints as ("30.623", "1e-05", "7"), times 10^9; nullopt if it has
// more than 9 decimals or does not fit.
inline std::optional<Fixed> ToFixed(const nlohmann::json& v) {
  if (!v.is_number()) return std::nullopt;
  const std::string text = v.dump();  // shortest round-trip text: what the plan's text says
  std::size_t i = 0;
  bool negative = false;
  if (text[i] == '-') {
    negative = true;
    ++i;
  }
  Wide digits = 0;
  int exponent = 0;  // value = digits * 10^exponent
  bool fraction = false;
  for (; i < text.size() && text[i] != 'e' && text[i] != 'E'; ++i) {
    if (text[i] == '.') {
      fraction = true;
      continue;
    }
    digits = digits * 10 + (text[i] - '0');
    if (digits > Wide(1) << 100) return std::nullopt;
    if (fraction) --exponent;
  }
  if (i < text.size()) exponent += std::stoi(text.substr(i + 1));
  exponent += kDecimals;
  for (; exponent < 0; ++exponent) {
    if (digits % 10 != 0) return std::nullopt;  // finer than 10^-9
    digits /= 10;
  }
  for (; exponent > 0; --exponent) {
    digits *= 10;
    if (digits > Wide(INT64_MAX)) return std::nullopt;
  }
  if (digits > Wide(INT64_MAX)) return std::nullopt;
  return negative ? -static_cast<Fixed>(digits) : static_cast<Fixed>(digits);
}

struct ExactBox {
  std::array<Fixed, 3> lo{}, hi{};
};

class ExactPlanCheck {
 public:
  // Problems found, as readable lines (empty: consistent).
  static std::vector<std::string> Run(const nlohmann::json& order, const nlohmann::json& plan) {
    ExactPlanCheck c;
    c.Check(order, plan);
    return c.problems_;
  }

 private:
  void Fail(const std::string& what) {
    if (problems_.size() < 20) problems_.push_back(what);
  }

  // The order's numbers are the client's: taken to the nearest 10^-9 (the tests' orders have
  // fewer decimals; nlohmann's shortest-text printer is not always shortest for them).
  static std::optional<std::array<Fixed, 3>> OrderTriple(const nlohmann::json& v) {
    if (!v.is_array() || v.size() != 3) return std::nullopt;
    std::array<Fixed, 3> out{};
    for (int a = 0; a < 3; ++a) out[a] = std::llround(v[a].get<double>() * 1e9);
    return out;
  }

  // The plan's numbers, exactly as printed.
  std::optional<std::array<Fixed, 3>> Triple(const nlohmann::json& v, const std::string& at) {
    if (!v.is_array() || v.size() != 3) {
      Fail(at + ": not 3 numbers");
      return std::nullopt;
    }
    std::array<Fixed, 3> out{};
    for (int a = 0; a < 3; ++a) {
      auto f = ToFixed(v[a]);
      if (!f) {
        Fail(at + ": " + v[a].dump() + " is not a decimal with at most 9 places");
        return std::nullopt;
      }
      out[a] = *f;
    }
    return out;
  }

  void Check(const nlohmann::json& order, const nlohmann::json& plan) {
    auto order_bin = OrderTriple(order.at("bin").at("size"));
    std::map<std::string, std::array<Fixed, 3>> given;  // sku -> sorted size (one line per sku)
    std::map<std::string, std::int64_t> quantity, seen;
    for (const auto& item : order.at("items")) {
      auto size = OrderTriple(item.at("size"));
      if (!size) return Fail("order item: bad size");
      std::sort(size->begin(), size->end());
      given[item.at("sku")] = *size;
      quantity[item.at("sku")] += item.value("quantity", 1);
    }
    double min_support = 0.75;
    if (order.contains("options")) min_support = order["options"].value("min_support", 0.75);
    if (!order_bin) return;

    const auto& bins = plan.at("bins");
    for (std::size_t b = 0; b < bins.size(); ++b) {
      const std::string at = "/bins/" + std::to_string(b);
      auto bin = Triple(bins[b].at("size"), at + "/size");
      if (!bin) continue;
      for (int a = 0; a < 3; ++a) {
        if ((*bin)[a] > (*order_bin)[a]) Fail(at + "/size: larger than the order's bin");
      }
      std::vector<ExactBox> boxes;
      std::vector<double> claimed;
      const auto& ps = bins[b].at("placements");
      for (std::size_t k = 0; k < ps.size(); ++k) {
        const std::string pat = at + "/placements/" + std::to_string(k);
        auto pos = Triple(ps[k].at("position"), pat + "/position");
        auto size = Triple(ps[k].at("size"), pat + "/size");
        if (!pos || !size) continue;
        const std::string sku = ps[k].at("sku");
        ++seen[sku];
        std::array<Fixed, 3> sorted = *size;
        std::sort(sorted.begin(), sorted.end());
        auto it = given.find(sku);
        if (it == given.end()) {
          Fail(pat + ": unknown sku");
        } else {
          for (int a = 0; a < 3; ++a) {
            // The item's size, rounded up by less than 0.001 unit (README "Exact geometry").
            Fixed grow = sorted[a] - it->second[a];
            if (grow < 0 || grow >= 1'000'000) Fail(pat + "/size: not the item's size rounded up");
          }
        }
        ExactBox box;
        for (int a = 0; a < 3; ++a) {
          box.lo[a] = (*pos)[a];
          box.hi[a] = (*pos)[a] + (*size)[a];
          if (box.lo[a] < 0 || box.hi[a] > (*bin)[a]) Fail(pat + ": not inside the bin");
        }
        boxes.push_back(box);
        claimed.push_back(ps[k].at("support").get<double>());
      }
      CheckOverlapAndSupport(at, boxes, claimed, min_support);
    }
    for (const auto& u : plan.at("unpacked")) {
      seen[u.at("sku")] += u.at("quantity").get<std::int64_t>();
    }
    if (seen != quantity) Fail("placed + unpacked units do not match the order's quantities");
  }

  static Wide Overlap(Fixed lo1, Fixed hi1, Fixed lo2, Fixed hi2) {
    return std::max<Wide>(0, Wide(std::min(hi1, hi2)) - Wide(std::max(lo1, lo2)));
  }

  void CheckOverlapAndSupport(const std::string& at, const std::vector<ExactBox>& boxes,
                              const std::vector<double>& claimed, double min_support) {
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const ExactBox& p = boxes[i];
      Wide contact = 0;
      for (std::size_t j = 0; j < boxes.size(); ++j) {
        if (j == i) continue;
        const ExactBox& q = boxes[j];
        Wide x = Overlap(p.lo[0], p.hi[0], q.lo[0], q.hi[0]);
        Wide y = Overlap(p.lo[1], p.hi[1], q.lo[1], q.hi[1]);
        if (j > i && x > 0 && y > 0 && Overlap(p.lo[2], p.hi[2], q.lo[2], q.hi[2]) > 0) {
          Fail(at + ": placements " + std::to_string(i) + " and " + std::to_string(j) + " overlap");
        }
        if (q.hi[2] == p.lo[2]) contact += x * y;
      }
      const Wide base = Wide(p.hi[0] - p.lo[0]) * Wide(p.hi[1] - p.lo[1]);
      const double support =
          p.lo[2] == 0 ? 1.0 : static_cast<double>(contact) / static_cast<double>(base);
      const std::string who = at + "/placements/" + std::to_string(i);
      if (std::fabs(support - claimed[i]) > 1e-9) {
        Fail(who + ": claims support " + std::to_string(claimed[i]) + ", its own numbers give " +
             std::to_string(support));
      }
      if (support < min_support - 1e-12) Fail(who + ": support below min_support");
    }
  }

  std::vector<std::string> problems_;
};

// A random size in [lo, hi) with 5 decimals, from integer draws (portable: no
// std::uniform_real_distribution, whose results differ between standard libraries), read from
// its decimal text as a client's JSON would be.
inline nlohmann::json FiveDecimals(std::mt19937_64& rng, int lo, int hi) {
  const std::uint64_t steps = static_cast<std::uint64_t>(hi - lo) * 100000;
  const std::uint64_t n = static_cast<std::uint64_t>(lo) * 100000 + rng() % steps;
  std::string fraction = std::to_string(n % 100000);
  return nlohmann::json::parse(std::to_string(n / 100000) + "." +
                               std::string(5 - fraction.size(), '0') + fraction);
}

// Orders that stack boxes with 5-decimal heights: every stacking tests the contradiction.
inline nlohmann::json RandomFiveDecimalOrder(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  nlohmann::json items = nlohmann::json::array();
  const int lines = 2 + static_cast<int>(rng() % 4);
  const char* rotations[] = {"any", "upright", "none"};
  for (int i = 0; i < lines; ++i) {
    items.push_back(
        {{"sku", "S" + std::to_string(i)},
         {"size", {FiveDecimals(rng, 10, 40), FiveDecimals(rng, 10, 40), FiveDecimals(rng, 5, 30)}},
         {"quantity", 1 + static_cast<int>(rng() % 4)},
         {"rotation", rotations[rng() % 3]}});
  }
  const double supports[] = {0, 0.5, 0.75, 1};
  return {{"order_id", "R" + std::to_string(seed)},
          {"bin",
           {{"size",
             {FiveDecimals(rng, 40, 80), FiveDecimals(rng, 40, 80), FiveDecimals(rng, 40, 100)}}}},
          {"items", items},
          {"options", {{"min_support", supports[rng() % 4]}}}};
}

}  // namespace jp::testing_exact

// A biased random-key genetic algorithm (Gonçalves & Resende 2013, "A biased random key genetic
// algorithm for 2D and 3D bin packing problems"): a chromosome is a vector of keys in [0, 1); a
// problem-specific decoder turns it into a plan and its fitness (lower is better). Each
// generation keeps the elite, adds random mutants and fills the rest with biased crossovers (one
// elite and one non-elite parent, each key from the elite parent with probability
// elite_inheritance). Generic: nothing here knows what the keys mean.
//
// Deterministic for a seed and independent of the thread count: every chromosome is drawn on the
// calling thread before its generation is decoded (in parallel), and results are reduced in
// chromosome order. Anytime: `improved` sees each strictly better plan as it is found, and the
// run stops as soon as `take` refuses a decode (work budget, deadline, cancellation, a bound).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <optional>
#include <random>
#include <vector>

#include "core/parallel.h"

namespace jp::search {

using RandomKeys = std::vector<double>;

struct BrkgaParams {
  int population = 100;
  double elite_fraction = 0.1;     // p_e / p
  double mutant_fraction = 0.15;   // p_m / p
  double elite_inheritance = 0.7;  // rho_e: a child's key comes from its elite parent
  std::uint64_t seed = 1;
};

// A decoded chromosome: fitness (lower is better; +infinity for "no plan") and its plan.
template <class Plan>
struct Decoded {
  double fitness = std::numeric_limits<double>::infinity();
  Plan plan{};
};

template <class Plan>
struct BrkgaBest {
  double fitness = std::numeric_limits<double>::infinity();
  std::optional<Plan> plan;  // none when no chromosome was decoded
  RandomKeys keys;
  std::int64_t decodes = 0;
  int generations = 0;
};

template <class Plan>
class Brkga {
 public:
  // Called concurrently from the team's threads; must not throw.
  using Decoder = std::function<Decoded<Plan>(const RandomKeys&)>;
  // Asked on the calling thread before each decode, in chromosome order; false ends the run.
  using Take = std::function<bool()>;
  // Each strictly better decoded chromosome, on the calling thread, in the order found.
  using Improved = std::function<void(const BrkgaBest<Plan>&)>;
  // After each complete generation: the best fitness in the population (the elite's first).
  using GenerationBest = std::function<void(double)>;

  Brkga(int keys, const BrkgaParams& params, Decoder decode)
      : keys_(std::max(1, keys)), params_(params), decode_(std::move(decode)) {
    params_.population = std::max(4, params_.population);
    elite_ = std::clamp(static_cast<int>(std::ceil(params_.elite_fraction * params_.population)), 1,
                        params_.population - 2);
    mutants_ = std::clamp(static_cast<int>(params_.mutant_fraction * params_.population), 0,
                          params_.population - elite_ - 1);
  }

  int elite() const { return elite_; }
  int mutants() const { return mutants_; }

  // `seeds` (each of `keys` keys, at most the population; extra ones are ignored) start the
  // first generation, random chromosomes fill it.
  BrkgaBest<Plan> Run(const std::vector<RandomKeys>& seeds, ThreadTeam& team, int threads,
                      const Take& take, const Improved& improved = {},
                      const GenerationBest& generation_best = {}) {
    std::mt19937_64 rng(params_.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto random_keys = [&] {
      RandomKeys k(keys_);
      for (double& v : k) v = unit(rng);
      return k;
    };
    BrkgaBest<Plan> best;
    std::vector<Member> population;
    std::vector<RandomKeys> next;
    for (const RandomKeys& s : seeds) {
      if (static_cast<int>(next.size()) == params_.population) break;
      if (static_cast<int>(s.size()) == keys_) next.push_back(s);
    }
    while (static_cast<int>(next.size()) < params_.population) next.push_back(random_keys());

    for (;;) {
      const bool complete = Evaluate(next, population, best, team, threads, take, improved);
      if (!complete) return best;
      ++best.generations;
      // Best first; ties keep chromosome order (stable), so the ranking is reproducible.
      std::stable_sort(population.begin(), population.end(),
                       [](const Member& a, const Member& b) { return a.fitness < b.fitness; });
      if (generation_best) generation_best(population.front().fitness);
      next.clear();
      for (int k = 0; k < mutants_; ++k) next.push_back(random_keys());
      const int children = params_.population - elite_ - mutants_;
      std::uniform_int_distribution<int> pick_elite(0, elite_ - 1);
      std::uniform_int_distribution<int> pick_other(elite_, params_.population - 1);
      for (int k = 0; k < children; ++k) {
        const RandomKeys& a = population[pick_elite(rng)].keys;
        const RandomKeys& b = population[pick_other(rng)].keys;
        RandomKeys child(keys_);
        for (int g = 0; g < keys_; ++g)
          child[g] = unit(rng) < params_.elite_inheritance ? a[g] : b[g];
        next.push_back(std::move(child));
      }
      population.resize(elite_);  // the elite survives undecoded
    }
  }

 private:
  struct Member {
    double fitness;
    RandomKeys keys;
  };

  // Decodes `batch` in chunks of one chromosome per thread (a chunk in parallel), appending to
  // `population`; false when `take` refused a decode (the decoded part still counts).
  bool Evaluate(std::vector<RandomKeys>& batch, std::vector<Member>& population,
                BrkgaBest<Plan>& best, ThreadTeam& team, int threads, const Take& take,
                const Improved& improved) {
    const std::size_t chunk = static_cast<std::size_t>(std::max(1, threads));
    std::vector<Decoded<Plan>> decoded;
    for (std::size_t from = 0; from < batch.size(); from += chunk) {
      std::size_t granted = 0;
      const std::size_t want = std::min(chunk, batch.size() - from);
      while (granted < want && take()) ++granted;
      decoded.assign(granted, Decoded<Plan>{});
      team.Run(static_cast<int>(granted),
               [&](int k) { decoded[k] = decode_(batch[from + static_cast<std::size_t>(k)]); });
      for (std::size_t k = 0; k < granted; ++k) {
        ++best.decodes;
        if (decoded[k].fitness < best.fitness) {
          best.fitness = decoded[k].fitness;
          best.plan = std::move(decoded[k].plan);
          best.keys = batch[from + k];
          if (improved) improved(best);
        }
        population.push_back({decoded[k].fitness, std::move(batch[from + k])});
      }
      if (granted < want) return false;
    }
    return true;
  }

  int keys_;
  BrkgaParams params_;
  Decoder decode_;
  int elite_ = 1;
  int mutants_ = 0;
};

// Keys that decode, by ascending key, to positions 0..n-1 in the given order (for seeding a
// search with known good orders): the position's midpoint in [0, 1).
inline RandomKeys KeysOfOrder(const std::vector<int>& position_of, int keys) {
  RandomKeys out(std::max(keys, static_cast<int>(position_of.size())), 0.0);
  const double n = static_cast<double>(position_of.size());
  for (std::size_t i = 0; i < position_of.size(); ++i) out[i] = (position_of[i] + 0.5) / n;
  out.resize(keys);
  return out;
}

// The inverse: indices 0..n-1 sorted by their key (ties by index).
inline std::vector<int> OrderOfKeys(const RandomKeys& keys, int n) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return keys[a] < keys[b]; });
  return order;
}

}  // namespace jp::search

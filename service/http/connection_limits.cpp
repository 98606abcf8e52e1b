#include "service/http/connection_limits.h"

#include <sys/resource.h>

#include <algorithm>

namespace jp::service {

ConnectionLimits::Slot::Slot(Slot&& other) noexcept
    : limits_(other.limits_), client_(std::move(other.client_)) {
  other.limits_ = nullptr;
}

ConnectionLimits::Slot& ConnectionLimits::Slot::operator=(Slot&& other) noexcept {
  if (this != &other) {
    if (limits_) limits_->Release(client_);
    limits_ = other.limits_;
    client_ = std::move(other.client_);
    other.limits_ = nullptr;
  }
  return *this;
}

ConnectionLimits::Slot::~Slot() {
  if (limits_) limits_->Release(client_);
}

bool ConnectionLimits::Slot::ReleaseIfNearLimit() {
  if (!limits_) return false;
  std::lock_guard<std::mutex> lock(limits_->mu_);
  if (!limits_->NearLimitLocked()) return false;
  limits_->ReleaseLocked(client_);
  limits_ = nullptr;
  return true;
}

// The reserve: 1/16 of the total, 1 to 64 connections.
ConnectionLimits::ConnectionLimits(int max_total, int max_per_client)
    : max_total_(std::max(1, max_total)),
      max_per_client_(std::max(1, max_per_client)),
      reserve_(std::clamp(max_total_ / 16, 1, 64)) {}

ConnectionLimits::Admit ConnectionLimits::TryAdmit(const std::string& client, Slot* slot) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = per_client_.find(client);
  int mine = it == per_client_.end() ? 0 : it->second;
  if (mine >= max_per_client_) return Admit::kClientFull;
  // Past the total only a client with at most one connection may use the reserve (one: the
  // connection it just closed may not have been seen closed yet).
  int cap = mine <= 1 ? max_total_ + reserve_ : max_total_;
  if (total_ >= cap) return Admit::kServerFull;
  ++total_;
  if (it == per_client_.end()) {
    per_client_.emplace(client, 1);
  } else {
    ++it->second;
  }
  *slot = Slot(this, client);
  return Admit::kOk;
}

void ConnectionLimits::Release(const std::string& client) {
  std::lock_guard<std::mutex> lock(mu_);
  ReleaseLocked(client);
}

void ConnectionLimits::ReleaseLocked(const std::string& client) {
  --total_;
  auto it = per_client_.find(client);
  if (it != per_client_.end() && --it->second <= 0) per_client_.erase(it);
}

int ConnectionLimits::total() const {
  std::lock_guard<std::mutex> lock(mu_);
  return total_;
}

int ConnectionLimits::of_client(const std::string& client) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = per_client_.find(client);
  return it == per_client_.end() ? 0 : it->second;
}

bool ConnectionLimits::NearLimit() const {
  std::lock_guard<std::mutex> lock(mu_);
  return NearLimitLocked();
}

std::int64_t RaiseFileLimit() {
  rlimit lim{};
  if (getrlimit(RLIMIT_NOFILE, &lim) != 0) return -1;
  if (lim.rlim_cur < lim.rlim_max) {
    rlimit raised = lim;
    raised.rlim_cur = lim.rlim_max;
    if (setrlimit(RLIMIT_NOFILE, &raised) == 0) lim = raised;
  }
  return lim.rlim_cur == RLIM_INFINITY ? INT64_MAX : static_cast<std::int64_t>(lim.rlim_cur);
}

}  // namespace jp::service

// Counts open connections, in total and per client address, and decides whether another one may
// be admitted: --max-connections in total, --max-connections-per-client from one address, plus a
// small reserve beyond the total for clients that hold at most one connection (so a health check
// still gets through a server that is full). Thread-safe; internal to the server.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <unordered_map>

namespace jp::service {

class ConnectionLimits {
 public:
  enum class Admit { kOk, kServerFull, kClientFull };

  // One admitted connection; releases its slot when destroyed. Move-only.
  class Slot {
   public:
    Slot() = default;
    Slot(Slot&& other) noexcept;
    Slot& operator=(Slot&& other) noexcept;
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    ~Slot();
    bool held() const { return limits_ != nullptr; }
    // Releases the slot if the server is near its limit (see NearLimit), in one step, so that
    // connections shed at the same moment never take the count below the threshold.
    bool ReleaseIfNearLimit();

   private:
    friend class ConnectionLimits;
    Slot(ConnectionLimits* limits, std::string client)
        : limits_(limits), client_(std::move(client)) {}
    ConnectionLimits* limits_ = nullptr;
    std::string client_;
  };

  ConnectionLimits(int max_total, int max_per_client);

  // `client` is the peer address (any stable key). On kOk *slot holds the connection.
  Admit TryAdmit(const std::string& client, Slot* slot);

  int total() const;
  int of_client(const std::string& client) const;
  int reserve() const { return reserve_; }
  // Above 3/4 of max_total: connections that have not sent a complete request are shed early.
  bool NearLimit() const;

 private:
  void Release(const std::string& client);
  void ReleaseLocked(const std::string& client);
  bool NearLimitLocked() const { return 4LL * total_ > 3LL * max_total_; }

  const int max_total_;
  const int max_per_client_;
  const int reserve_;
  mutable std::mutex mu_;
  int total_ = 0;
  std::unordered_map<std::string, int> per_client_;
};

// Raises the soft RLIMIT_NOFILE to the hard limit; returns the resulting soft limit (-1 if it
// cannot be read).
std::int64_t RaiseFileLimit();

}  // namespace jp::service

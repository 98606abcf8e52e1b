#include "service/http/http_store_pool.h"

#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/thread_pool.hpp>

namespace jp::service {

struct StorePool::Impl {
  explicit Impl(int threads) : pool(static_cast<std::size_t>(threads < 1 ? 1 : threads)) {}
  boost::asio::thread_pool pool;
  bool stopped = false;
};

StorePool::StorePool(int threads) : impl_(std::make_unique<Impl>(threads)) {}

StorePool::~StorePool() { Stop(); }

void StorePool::Post(std::function<void()> task) {
  boost::asio::post(impl_->pool, std::move(task));
}

void StorePool::After(std::chrono::milliseconds delay, std::function<void()> task) {
  auto timer = std::make_shared<boost::asio::steady_timer>(impl_->pool, delay);
  timer->async_wait([timer, task = std::move(task)](const boost::system::error_code& ec) {
    if (!ec) task();
  });
}

void StorePool::Stop() {
  if (impl_->stopped) return;
  impl_->stopped = true;
  impl_->pool.stop();
  impl_->pool.join();
}

}  // namespace jp::service

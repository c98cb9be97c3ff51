#include "web/frame_hub.hpp"

#include <algorithm>

namespace sslrl::web {

FrameHub::Message FrameHub::Client::pop(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  ready_.wait_for(lock, timeout, [&] { return closed_ || !queue_.empty(); });
  if (closed_ || queue_.empty()) return nullptr;
  Message m = std::move(queue_.front());
  queue_.pop_front();
  return m;
}

void FrameHub::Client::push(const Message& m) {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    if (queue_.size() >= capacity_) {
      queue_.pop_front();
      ++dropped_;
    }
    queue_.push_back(m);
    ++received_;
  }
  ready_.notify_one();
}

void FrameHub::Client::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
    queue_.clear();
  }
  ready_.notify_all();
}

std::uint64_t FrameHub::Client::received() const {
  std::lock_guard lock(mutex_);
  return received_;
}
std::uint64_t FrameHub::Client::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}
std::size_t FrameHub::Client::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}
bool FrameHub::Client::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

std::shared_ptr<FrameHub::Client> FrameHub::subscribe() {
  std::lock_guard lock(mutex_);
  if (closed_ || clients_.size() >= max_clients_) return nullptr;
  auto c = std::make_shared<Client>(queue_capacity_);
  if (last_) c->push(last_);
  clients_.push_back(c);
  return c;
}

void FrameHub::unsubscribe(const std::shared_ptr<Client>& client) {
  if (!client) return;
  {
    std::lock_guard lock(mutex_);
    const auto it = std::find(clients_.begin(), clients_.end(), client);
    if (it == clients_.end()) return;
    clients_.erase(it);
    dropped_by_gone_clients_ += client->dropped();
  }
  client->close();
}

void FrameHub::publish(std::string message) {
  const Message m = std::make_shared<const std::string>(std::move(message));
  std::lock_guard lock(mutex_);
  ++published_;
  last_ = m;
  for (const auto& c : clients_) c->push(m);
}

void FrameHub::close() {
  std::vector<std::shared_ptr<Client>> clients;
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
    clients.swap(clients_);
  }
  for (const auto& c : clients) c->close();
}

std::size_t FrameHub::clients() const {
  std::lock_guard lock(mutex_);
  return clients_.size();
}

std::uint64_t FrameHub::dropped() const {
  std::lock_guard lock(mutex_);
  std::uint64_t n = dropped_by_gone_clients_;
  for (const auto& c : clients_) n += c->dropped();
  return n;
}

std::uint64_t FrameHub::published() const {
  std::lock_guard lock(mutex_);
  return published_;
}

}  // namespace sslrl::web

#pragma once
// Fan-out of the live frames to the viewer's clients. Each client has a bounded queue; the
// simulator's publish() only appends to the queues (dropping a client's oldest frame when its
// queue is full) and never waits for a client, so a slow or vanished client cannot stall the
// simulation. The HTTP thread of each client pops from its own queue and does the writing.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace sslrl::web {

class FrameHub {
 public:
  using Message = std::shared_ptr<const std::string>;

  class Client {
   public:
    explicit Client(std::size_t capacity) : capacity_(capacity) {}
    // Waits up to `timeout` for the next message; null if none came or the hub closed.
    Message pop(std::chrono::milliseconds timeout);
    std::uint64_t received() const;  // messages queued for this client so far
    std::uint64_t dropped() const;   // messages dropped because the queue was full
    std::size_t queued() const;
    bool closed() const;

   private:
    friend class FrameHub;
    void push(const Message& m);
    void close();

    mutable std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<Message> queue_;
    std::size_t capacity_;
    std::uint64_t received_ = 0;
    std::uint64_t dropped_ = 0;
    bool closed_ = false;
  };

  explicit FrameHub(std::size_t queue_capacity = 120, std::size_t max_clients = 32)
      : queue_capacity_(queue_capacity), max_clients_(max_clients) {}
  ~FrameHub() { close(); }

  // A new client, or null when max_clients are connected or the hub is closed. Its queue
  // starts with the last published message, so a new viewer sees the field at once.
  std::shared_ptr<Client> subscribe();
  void unsubscribe(const std::shared_ptr<Client>& client);
  // Queues `message` for every client; returns at once whatever the clients do.
  void publish(std::string message);
  // Wakes every waiting client with no message; later subscribe() calls fail.
  void close();

  std::size_t clients() const;
  std::uint64_t published() const;
  std::uint64_t dropped() const;  // messages dropped by full queues, over all clients so far
  std::size_t max_clients() const { return max_clients_; }

 private:
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<Client>> clients_;
  std::size_t queue_capacity_;
  std::size_t max_clients_;
  std::uint64_t published_ = 0;
  std::uint64_t dropped_by_gone_clients_ = 0;
  Message last_;
  bool closed_ = false;
};

}  // namespace sslrl::web

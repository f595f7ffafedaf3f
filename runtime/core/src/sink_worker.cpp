#include "insd/core/sink_worker.hpp"

#include <exception>
#include <string>

#include <spdlog/spdlog.h>

#include "insd/core/realtime.hpp"
#include "insd/time.hpp"

namespace insd::core {
namespace {

// Calls one of the sink's methods; an exception is logged once per sink and flags it failed.
class Guard {
 public:
  explicit Guard(SinkWorker& w) : w_(w) {}
  template <class Call>
  bool operator()(const char* where, Call&& call) {
    try {
      call();
      return true;
    } catch (const std::exception& e) {
      report(where, e.what());
    } catch (...) {
      report(where, "an exception that is not a std::exception");
    }
    return false;
  }

 private:
  void report(const char* where, const char* what) {
    if (errors_++ == 0)
      spdlog::error("sink {} threw in {}: {} (further errors only counted)", w_.channel->name, where, what);
    w_.channel->failed.store(true, std::memory_order_relaxed);
  }
  SinkWorker& w_;
  std::uint64_t errors_ = 0;
};

void run_sink_worker(SinkWorker& w) {
  SinkChannel& ch = *w.channel;
  name_current_thread(("sink:" + ch.name).c_str());
  if (w.priority > 0 || w.cpu >= 0) {
    const RealtimeOutcome rt = make_current_thread_realtime(w.priority, w.cpu);
    if (!rt.warning.empty()) spdlog::warn("sink {}: {}", ch.name, rt.warning);
  }
  Guard guard(w);
  bool ok = guard("start", [&] {
    if (const Status st = w.sink->start(); !st) {
      spdlog::error("sink {} failed to start: {}", ch.name, st.message());
      ch.failed.store(true, std::memory_order_relaxed);
    }
  });
  ok = ok && !ch.failed.load(std::memory_order_relaxed);
  OutputRecord rec;
  std::int64_t idle_since = 0;
  bool flushed = true;
  for (;;) {
    if (ch.try_pop(rec)) {
      if (ok) {
        ch.busy_since_ns.store(monotonic_ns(), std::memory_order_relaxed);
        guard("consume", [&] { w.sink->consume(rec); });
        ch.busy_since_ns.store(0, std::memory_order_relaxed);
      }
      flushed = false;
      idle_since = 0;
      continue;
    }
    if (w.upstream_done.load(std::memory_order_acquire) && ch.ring.size_approx() == 0) break;
    const std::int64_t now = monotonic_ns();
    if (idle_since == 0) idle_since = now;
    if (!flushed && now - idle_since > 100'000'000) {
      if (ok) guard("flush", [&] { w.sink->flush(); });
      flushed = true;
    }
    sleep_for_ns(w.lockstep ? 20'000 : 1'000'000);
  }
  if (ok) {
    guard("flush", [&] { w.sink->flush(); });
    guard("stop", [&] { w.sink->stop(); });
  }
  ch.finished.store(true, std::memory_order_release);
}

}  // namespace

Thread start_sink_worker(std::shared_ptr<SinkWorker> worker) {
  return start_thread(kWorkerStackBytes, [w = std::move(worker)] {
    run_sink_worker(*w);
    w->exited.store(true, std::memory_order_release);
  });
}

std::size_t stop_sink_workers(std::vector<std::shared_ptr<SinkWorker>>& workers,
                              std::vector<Thread>& threads, std::int64_t timeout_ns) {
  for (auto& w : workers) w->upstream_done.store(true, std::memory_order_release);
  const std::int64_t give_up = monotonic_ns() + timeout_ns;
  std::size_t abandoned = 0;
  for (std::size_t i = 0; i < workers.size() && i < threads.size(); ++i) {
    if (!threads[i].joinable()) continue;
    SinkWorker& w = *workers[i];
    while (!w.exited.load(std::memory_order_acquire) && monotonic_ns() < give_up) sleep_for_ns(1'000'000);
    if (w.exited.load(std::memory_order_acquire)) {
      threads[i].join();
      continue;
    }
    const std::uint64_t left = w.channel->ring.pushed() - w.channel->ring.popped();
    w.channel->abandoned.store(left, std::memory_order_relaxed);
    spdlog::error("sink {} did not stop within {:.1f} s (blocked in consume()); abandoning its thread "
                  "and the {} record(s) left in its ring",
                  w.channel->name, static_cast<double>(timeout_ns) * 1e-9, left);
    threads[i].detach();
    ++abandoned;
  }
  return abandoned;
}

}  // namespace insd::core

// One sink and its thread: drains the sink's ring into Sink::consume(), flushes when idle, and
// stops the sink once the estimator has finished and the ring is empty.
//
// Why a worker of its own, shared with its thread: a sink can block for ever inside consume()
// (a DDS writer that cannot deliver, a write to a dead disk). Its ring then fills and the
// estimator's pushes are dropped and counted; nothing else waits for it. At shutdown, the
// service waits for the sinks up to a bound and then gives up on a blocked one: its thread is
// detached and keeps the last reference to this worker (the sink, its ring, its name), so the
// thread never touches a destroyed Service, whenever - if ever - consume() returns.
//
// Exceptions from start(), consume(), flush() and stop() are contained here: the first is
// logged with the sink's name, the sink is flagged failed, and later ones are only counted.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "insd/core/channels.hpp"
#include "insd/core/thread.hpp"
#include "insd/loader/plugin_loader.hpp"

namespace insd::core {

struct SinkWorker {
  loader::PluginPtr<Sink> plugin;
  std::unique_ptr<Sink> owned;  // sinks added in code
  Sink* sink = nullptr;
  std::unique_ptr<SinkChannel> channel;
  int priority = 0;
  int cpu = -1;
  bool lockstep = false;
  std::atomic<bool> upstream_done{false};  // the estimator will push nothing more
  std::atomic<bool> exited{false};         // the thread is past its last use of the sink
};

// Starts the worker's thread (kWorkerStackBytes of stack); the thread holds its own reference to
// the worker.
Thread start_sink_worker(std::shared_ptr<SinkWorker> worker);

// Tells every worker that nothing more is coming and waits up to `timeout_ns` for their threads
// to finish draining. Threads that finished are joined; the rest are detached with an error
// naming the sink, and what was left in their rings is counted as dropped (abandoned). Returns
// how many were abandoned.
std::size_t stop_sink_workers(std::vector<std::shared_ptr<SinkWorker>>& workers,
                              std::vector<Thread>& threads, std::int64_t timeout_ns);

}  // namespace insd::core

// A sink that blocks for ever in consume() after `block_after` records, like a DDS writer that
// cannot deliver or a write to a dead disk: for the command-line shutdown test.
#include <time.h>

#include <cstdint>

#include "insd/plugin.hpp"

namespace {

constexpr insd::OptionSpec kOptions[] = {
    {.key = "block_after", .type = insd::OptionType::kInteger, .default_toml = "10", .meaning = "records taken before it blocks", .min = 0},
};

class BlockingSink final : public insd::Sink {
 public:
  insd::Status configure(const insd::PluginConfig& cfg) override {
    block_after_ = cfg.options["block_after"].value_or(std::int64_t{10});
    return insd::Status::ok();
  }
  std::uint32_t wanted_kinds() const override { return insd::kAllKinds; }
  insd::Status start() override { return insd::Status::ok(); }
  void consume(const insd::OutputRecord&) override {
    if (++taken_ <= block_after_) return;
    for (;;) {
      const timespec ts{3600, 0};
      nanosleep(&ts, nullptr);
    }
  }

 private:
  std::int64_t block_after_ = 10, taken_ = 0;
};

}  // namespace

INSD_REGISTER_PLUGIN(kSink, BlockingSink, "blocking_sink", "1.0", "reliability test sink that blocks for ever", kOptions)

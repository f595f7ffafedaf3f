// A trivial Sink for the loader and config tests.
#include "insd/plugin.hpp"

namespace {

constexpr insd::OptionSpec kOptions[] = {
    {.key = "path", .type = insd::OptionType::kString, .default_toml = "\"out.csv\"",
     .meaning = "output file"},
};

class TestSink final : public insd::Sink {
 public:
  insd::Status configure(const insd::PluginConfig&) override { return insd::Status::ok(); }
  std::uint32_t wanted_kinds() const override { return insd::kAllKinds; }
  insd::Status start() override { return insd::Status::ok(); }
  void consume(const insd::OutputRecord&) override {}
};

}  // namespace

INSD_REGISTER_PLUGIN(kSink, TestSink, "test_sink", "0.1", "test sink for the loader", kOptions)

// A replay source of `options` run to its end in lockstep (the test fails on an error), for the
// replay and recorder tests.
#pragma once

#include <toml++/toml.h>

#include <gtest/gtest.h>

#include "fake_source_context.hpp"
#include "insd/replay/replay_source.hpp"

namespace insd::test {

inline FakeSourceContext run_replay(const toml::table& options) {
  replay::ReplaySource src;
  const Status c = src.configure(PluginConfig{options, "source[0] replay", "", {}});
  EXPECT_TRUE(c.is_ok()) << c.message();
  FakeSourceContext ctx;
  const Status r = src.run(ctx);
  EXPECT_TRUE(r.is_ok()) << r.message();
  return ctx;
}

}  // namespace insd::test

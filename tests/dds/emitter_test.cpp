// insd-echo's output: the same calls give `ros2 topic echo`-style YAML and one-line JSON.
#include <cmath>

#include <gtest/gtest.h>

#include "emitter.hpp"

namespace {

void sample(insd::echo::Emitter& e) {
  e.begin("header");
  e.begin("stamp");
  e.field("sec", std::int64_t{12});
  e.field("nanosec", std::uint64_t{34});
  e.end();
  e.field("frame_id", "base_link");
  e.end();
  const double cov[3] = {1.5, std::nan(""), 0.0};
  e.array("covariance", cov, 3);
  e.begin_list("status");
  e.begin_item();
  e.field("level", std::uint64_t{1});
  e.field("name", "insd: \"estimator\"");
  e.end();
  e.end_list();
}

TEST(EchoEmitter, YamlNestsMapsAndListsLikeRos2TopicEcho) {
  insd::echo::Emitter e(false);
  sample(e);
  EXPECT_EQ(e.finish(),
            "header:\n"
            "  stamp:\n"
            "    sec: 12\n"
            "    nanosec: 34\n"
            "  frame_id: 'base_link'\n"
            "covariance: [1.5, .nan, 0.0]\n"
            "status:\n"
            "- level: 1\n"
            "  name: 'insd: \"estimator\"'\n"
            "---\n");
}

TEST(EchoEmitter, JsonIsOneValidLineWithNullForNan) {
  insd::echo::Emitter e(true);
  sample(e);
  EXPECT_EQ(e.finish(),
            R"({"header":{"stamp":{"sec":12,"nanosec":34},"frame_id":"base_link"},"covariance":[1.5, null, 0],)"
            R"("status":[{"level":1,"name":"insd: \"estimator\""}]})");
}

}  // namespace

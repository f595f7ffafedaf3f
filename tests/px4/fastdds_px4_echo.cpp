// px4-fastdds-echo: an independent subscriber to insd's PX4 topics, on eProsima Fast DDS (what
// PX4's uXRCE-DDS agent is built on), with types fastddsgen generated from
// interfaces/dds/px4_msgs.idl. It subscribes the way PX4's client asks the agent to
// (uxrce_dds_client/utilities.hpp create_data_reader: best effort, volatile, keep last), on the
// loopback interface only, and prints every sample it takes, one line each, floats in %a so the
// test compares bits:
//   matched <topic>
//   odom <timestamp> <timestamp_sample> <pose_frame> <position x3> <q x4> <velocity_frame>
//        <velocity x3> <angular_velocity x3> <position_variance x3> <orientation_variance x3>
//        <velocity_variance x3> <reset_counter> <quality>
//   agp <timestamp> <timestamp_sample> <id> <source> <lat> <lon> <alt> <eph> <epv> <lat_lon_reset_counter>
// With --receipt 1 (bench_px4_latency), instead of those lines, per sample taken:
//   recv odom|agp <CLOCK_REALTIME ns when the listener took it> <timestamp_sample>
// Usage: px4-fastdds-echo --domain N [--namespace NS] [--receipt 1]; stops on SIGINT/SIGTERM.
#include <time.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "px4_msgs.h"
#include "px4_msgsPubSubTypes.h"

namespace {

using namespace eprosima::fastdds::dds;
namespace px4 = px4_msgs::msg::dds_;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

std::mutex g_out;
bool g_receipt = false;

long long realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<long long>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

template <std::size_t N>
void put(const std::array<float, N>& a) {
  for (const float v : a) std::printf(" %a", static_cast<double>(v));
}

void print(const px4::VehicleOdometry_& m) {
  std::printf("odom %llu %llu %u", static_cast<unsigned long long>(m.timestamp()),
              static_cast<unsigned long long>(m.timestamp_sample()), static_cast<unsigned>(m.pose_frame()));
  put(m.position());
  put(m.q());
  std::printf(" %u", static_cast<unsigned>(m.velocity_frame()));
  put(m.velocity());
  put(m.angular_velocity());
  put(m.position_variance());
  put(m.orientation_variance());
  put(m.velocity_variance());
  std::printf(" %u %d\n", static_cast<unsigned>(m.reset_counter()), static_cast<int>(m.quality()));
}

void print(const px4::AuxGlobalPosition_& m) {
  std::printf("agp %llu %llu %u %u %a %a %a %a %a %u\n", static_cast<unsigned long long>(m.timestamp()),
              static_cast<unsigned long long>(m.timestamp_sample()), static_cast<unsigned>(m.id()),
              static_cast<unsigned>(m.source()), m.lat(), m.lon(), static_cast<double>(m.alt()),
              static_cast<double>(m.eph()), static_cast<double>(m.epv()),
              static_cast<unsigned>(m.lat_lon_reset_counter()));
}

template <typename Msg>
class Printer final : public DataReaderListener {
 public:
  Printer(std::string topic, const char* kind) : topic_(std::move(topic)), kind_(kind) {}
  void on_data_available(DataReader* reader) override {
    Msg msg;
    SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const long long taken_ns = realtime_ns();
      const std::lock_guard<std::mutex> lock(g_out);
      if (g_receipt) {
        std::printf("recv %s %lld %llu\n", kind_, taken_ns, static_cast<unsigned long long>(msg.timestamp_sample()));
      } else {
        print(msg);
      }
      std::fflush(stdout);
    }
  }
  void on_subscription_matched(DataReader*, const SubscriptionMatchedStatus& status) override {
    if (status.current_count_change <= 0) return;
    const std::lock_guard<std::mutex> lock(g_out);
    std::printf("matched %s\n", topic_.c_str());
    std::fflush(stdout);
  }

 private:
  std::string topic_;
  const char* kind_;
};

}  // namespace

// Under AddressSanitizer (make test-asan): Debian's libfastrtps 2.9 deletes its
// StatisticsReaderImpl (64 bytes) through RTPSReader's sized delete (56 bytes) when a reader is
// deleted, a new-delete size mismatch inside Fast DDS, not in this program. Only that check is off,
// only in this helper (Fast DDS stands for PX4's agent here, as uninstrumented as Cyclone).
extern "C" const char* __asan_default_options();
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }

int main(int argc, char** argv) {
  int domain = 0;
  std::string ns;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--domain") == 0) domain = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--namespace") == 0) ns = argv[i + 1];
    if (std::strcmp(argv[i], "--receipt") == 0) g_receipt = std::atoi(argv[i + 1]) != 0;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  // Loopback only, as insd's config/cyclonedds-loopback.xml: unicast discovery to 127.0.0.1 for
  // the participant indices Cyclone probes (0..20), no shared-memory transport.
  DomainParticipantQos pqos;
  pqos.name("px4-fastdds-echo");
  pqos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->maxInitialPeersRange = 21;
  pqos.transport().user_transports.push_back(udp);
  eprosima::fastrtps::rtps::Locator_t peer;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
  pqos.wire_protocol().builtin.initialPeersList.push_back(peer);

  DomainParticipant* participant =
      DomainParticipantFactory::get_instance()->create_participant(static_cast<DomainId_t>(domain), pqos);
  if (participant == nullptr) {
    std::fprintf(stderr, "px4-fastdds-echo: cannot create participant\n");
    return 1;
  }
  TypeSupport odom_type(new px4::VehicleOdometry_PubSubType());
  TypeSupport agp_type(new px4::AuxGlobalPosition_PubSubType());
  odom_type.register_type(participant);
  agp_type.register_type(participant);
  const std::string prefix = ns.empty() ? "rt/fmu/in/" : "rt/" + ns + "/fmu/in/";
  const std::string odom_name = prefix + "vehicle_visual_odometry";
  const std::string agp_name = prefix + "aux_global_position";
  Topic* odom_topic = participant->create_topic(odom_name, odom_type.get_type_name(), TOPIC_QOS_DEFAULT);
  Topic* agp_topic = participant->create_topic(agp_name, agp_type.get_type_name(), TOPIC_QOS_DEFAULT);
  Subscriber* subscriber = participant->create_subscriber(SUBSCRIBER_QOS_DEFAULT);

  DataReaderQos rqos = subscriber->get_default_datareader_qos();
  rqos.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
  rqos.durability().kind = VOLATILE_DURABILITY_QOS;
  rqos.history().kind = KEEP_LAST_HISTORY_QOS;
  rqos.history().depth = 100;  // PX4 asks for twice its uORB queue; the test reads every sample
  Printer<px4::VehicleOdometry_> odom_printer(odom_name, "odom");
  Printer<px4::AuxGlobalPosition_> agp_printer(agp_name, "agp");
  DataReader* odom_reader = subscriber->create_datareader(odom_topic, rqos, &odom_printer);
  DataReader* agp_reader = subscriber->create_datareader(agp_topic, rqos, &agp_printer);
  if (odom_reader == nullptr || agp_reader == nullptr) {
    std::fprintf(stderr, "px4-fastdds-echo: cannot create readers\n");
    return 1;
  }
  while (g_stop == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  participant->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant);
  return 0;
}

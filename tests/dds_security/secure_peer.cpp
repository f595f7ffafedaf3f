// secure_peer: the other side of the DDS Security tests, as a process of its own (Cyclone gives
// every participant of a domain in one process the same security settings, so each identity
// needs its own process). It tries what an intruder would: subscribe to insd's nav_state and
// publish forged samples on it, and reports each outcome as one JSON line on stdout.
//
//   secure_peer --domain D --cyclone-config FILE --namespace NS --seconds S
//               [--security-dir DIR --identity NAME [--permissions-ca F] [--governance F]]
//
// Lines: {"participant":"ok"|"<retcode>"}, {"reader":...}, {"writer":...}, then after S seconds of
// publishing (at 50 Hz, estimator "forged") {"written":N,"matched_readers":M}: M readers of other
// participants ever matched the writer.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <dds/dds.h>

#include "insd/dds/insd_messages.hpp"
#include "insd/dds/security.hpp"
#include "insd/dds/topics.hpp"
#include "insd/dds/utc_clock.hpp"

namespace {

void report(const char* what, dds_entity_t entity) {
  std::printf("{\"%s\":\"%s\"}\n", what, entity > 0 ? "ok" : dds_strretcode(entity));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int domain = 0;
  std::string cyclone_config, ns, security_dir, identity, permissions_ca, governance;
  double seconds = 1.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const char* v = argv[i + 1];
    if (k == "--domain") domain = std::atoi(v);
    else if (k == "--cyclone-config") cyclone_config = v;
    else if (k == "--namespace") ns = v;
    else if (k == "--seconds") seconds = std::atof(v);
    else if (k == "--security-dir") security_dir = v;
    else if (k == "--identity") identity = v;
    else if (k == "--permissions-ca") permissions_ca = v;
    else if (k == "--governance") governance = v;
    else {
      std::fprintf(stderr, "secure_peer: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  const dds_entity_t dom =
      dds_create_domain(static_cast<dds_domainid_t>(domain), ("file://" + cyclone_config).c_str());
  if (dom < 0) {
    std::fprintf(stderr, "secure_peer: cannot create domain: %s\n", dds_strretcode(dom));
    return 2;
  }
  dds_qos_t* pqos = dds_create_qos();
  if (!security_dir.empty()) {
    insd::dds::SecurityFiles files = insd::dds::security_files_in(security_dir, identity);
    if (!permissions_ca.empty()) files.permissions_ca = permissions_ca;
    if (!governance.empty()) files.governance = governance;
    if (const insd::Status st = insd::dds::resolve_security_files(files, ""); !st) {
      std::fprintf(stderr, "secure_peer: %s\n", st.message().c_str());
      return 2;
    }
    insd::dds::add_security_properties(pqos, files);
  }
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(domain), pqos, nullptr);
  dds_delete_qos(pqos);
  report("participant", participant);
  if (participant < 0) return 1;

  const auto& info = insd::dds::topic_info(insd::dds::TopicId::kNavState);
  dds_qos_t* qos = insd::dds::make_qos(insd::dds::default_qos(info.profile));
  const std::string name = insd::dds::dds_topic_name(ns, info.key);
  const dds_entity_t topic = dds_create_topic(participant, info.descriptor, name.c_str(), qos, nullptr);
  const dds_entity_t reader = topic > 0 ? dds_create_reader(participant, topic, qos, nullptr) : topic;
  report("reader", reader);
  // Gone before the writer exists, so the writer's matched readers are other participants' only.
  if (reader > 0) dds_delete(reader);
  const dds_entity_t writer = topic > 0 ? dds_create_writer(participant, topic, qos, nullptr) : topic;
  report("writer", writer);
  dds_delete_qos(qos);

  long written = 0;
  const std::int64_t end_ns = insd::dds::monotonic_now_ns() + static_cast<std::int64_t>(seconds * 1e9);
  insd_msg_NavState forged{};
  forged.q_nb[0] = 1.0;
  std::snprintf(forged.estimator, sizeof forged.estimator, "forged");
  while (insd::dds::monotonic_now_ns() < end_ns) {
    if (writer > 0) {
      forged.stamp.t_mono_ns = insd::dds::monotonic_now_ns();
      forged.stamp.utc_ns = insd::dds::realtime_now_ns();
      if (dds_write(writer, &forged) == DDS_RETCODE_OK) ++written;
    }
    dds_sleepfor(DDS_MSECS(20));
  }
  dds_publication_matched_status_t matched{};
  if (writer > 0) dds_get_publication_matched_status(writer, &matched);
  std::printf("{\"written\":%ld,\"matched_readers\":%u}\n", written, matched.total_count);
  std::fflush(stdout);
  dds_delete(dom);
  return 0;
}

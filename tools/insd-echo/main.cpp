// insd-echo: subscribe to a running insd's DDS topics and print them, like `ros2 topic echo`, or
// measure them (--stats). It is how a person checks a robot from another machine.
//
//   insd-echo [--topic NAME]... [--count N] [--json] [--domain D] [--namespace NS]
//             [--stats] [--duration S] [--timeout S] [--cyclone-config FILE]
//             [--reliable | --best-effort] [--list]
//             [--security-dir DIR [--identity NAME] [--identity-ca F] [--certificate F]
//              [--private-key F] [--permissions-ca F] [--governance F] [--permissions F]]
//
// DDS Security: --security-dir turns it on with the files of identity NAME (default
// "subscriber") laid out as deploy/dds-security/make-test-pki.sh writes them; the other options
// replace single files (relative to the current folder).
// --count N: stop once every subscribed topic has delivered N samples (--list: N topics).
// Exit status: 0 when --count samples arrived (or --duration/--stats ran out), 1 when --timeout
// passed first, 2 for a usage error.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <dds/dds.h>

#include "emitter.hpp"
#include "insd/dds/security.hpp"
#include "insd/dds/topics.hpp"
#include "insd/dds/utc_clock.hpp"
#include "printers.hpp"
#include "stats.hpp"

namespace {

using insd::dds::TopicId;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Args {
  std::vector<std::string> topics;
  long count = 0;  // 0 = forever
  bool json = false;
  int domain = 0;
  std::string ns = "insd";
  bool stats = false;
  bool list = false;
  double duration_s = 0.0;  // 0 = until --count or Ctrl-C
  double timeout_s = 0.0;
  std::string cyclone_config;
  std::optional<bool> reliable;
  std::string security_dir;
  std::string identity = "subscriber";
  std::vector<std::pair<std::string, std::string>> security_files;  // --option, path
};

// The options that replace one file of the identity in --security-dir.
std::string* security_file(insd::dds::SecurityFiles& f, const std::string& option) {
  if (option == "--identity-ca") return &f.identity_ca;
  if (option == "--certificate") return &f.identity_certificate;
  if (option == "--private-key") return &f.private_key;
  if (option == "--permissions-ca") return &f.permissions_ca;
  if (option == "--governance") return &f.governance;
  if (option == "--permissions") return &f.permissions;
  return nullptr;
}

void usage() {
  std::fprintf(stderr,
               "usage: insd-echo [--topic NAME]... [--count N] [--json] [--domain D] [--namespace NS]\n"
               "                 [--stats] [--duration S] [--timeout S] [--cyclone-config FILE]\n"
               "                 [--reliable|--best-effort] [--list]\n"
               "                 [--security-dir DIR [--identity NAME] [--identity-ca F] [--certificate F]\n"
               "                  [--private-key F] [--permissions-ca F] [--governance F] [--permissions F]]\n"
               "topics:");
  for (const auto& t : insd::dds::topic_catalogue()) std::fprintf(stderr, " %s", t.key);
  std::fprintf(stderr, "\n");
}

std::optional<Args> parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (k == "--json") a.json = true;
    else if (k == "--stats") a.stats = true;
    else if (k == "--list") a.list = true;
    else if (k == "--reliable") a.reliable = true;
    else if (k == "--best-effort") a.reliable = false;
    else if (k == "--help" || k == "-h") return std::nullopt;
    else if ((v = value()) == nullptr) return std::nullopt;
    else if (k == "--topic") a.topics.emplace_back(v);
    else if (k == "--count") a.count = std::strtol(v, nullptr, 10);
    else if (k == "--domain") a.domain = static_cast<int>(std::strtol(v, nullptr, 10));
    else if (k == "--namespace") a.ns = v;
    else if (k == "--duration") a.duration_s = std::strtod(v, nullptr);
    else if (k == "--timeout") a.timeout_s = std::strtod(v, nullptr);
    else if (k == "--cyclone-config") a.cyclone_config = v;
    else if (k == "--security-dir") a.security_dir = v;
    else if (k == "--identity") a.identity = v;
    else if (insd::dds::SecurityFiles probe; security_file(probe, k) != nullptr) a.security_files.emplace_back(k, v);
    else return std::nullopt;
  }
  return a;
}

// --list: every publication Cyclone discovers, with its topic and type name, once each.
int list_publications(dds_entity_t participant, const Args& a, const std::string& ns, std::int64_t deadline_ns) {
  const std::string prefix = insd::dds::dds_topic_name(ns, "");
  const dds_entity_t reader = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  std::map<std::string, std::string> seen;
  long printed = 0;
  while (g_stop == 0 && insd::dds::monotonic_now_ns() < deadline_ns && (a.count == 0 || printed < a.count)) {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      const std::string topic = ep->topic_name;
      if (topic.rfind(prefix, 0) != 0 || seen.count(topic) != 0) continue;  // only this namespace
      seen[topic] = ep->type_name;
      insd::echo::Emitter e(a.json);
      e.field("topic", topic);
      e.field("type", std::string_view(ep->type_name));
      std::fputs(e.finish().c_str(), stdout);
      if (a.json) std::fputc('\n', stdout);
      std::fflush(stdout);
      ++printed;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    dds_sleepfor(DDS_MSECS(50));
  }
  return a.count == 0 || printed >= a.count ? 0 : 1;
}

void print_stats(const std::string& name, const insd::echo::TopicStats& s, bool json) {
  const auto lat = s.latency();
  const auto age = s.stamp_age();
  if (json) {
    std::printf("{\"topic\":\"%s\",\"received\":%llu,\"rate_hz\":%.3f,\"latency_ms\":{\"p50\":%.4f,\"p99\":%.4f,"
                "\"max\":%.4f},\"stamp_age_ms\":{\"p50\":%.4f,\"p99\":%.4f,\"max\":%.4f},\"gaps\":%llu,"
                "\"max_interval_ms\":%.3f,\"stamps_increasing\":%s}\n",
                name.c_str(), static_cast<unsigned long long>(s.received()), s.rate_hz(), lat.p50_ms, lat.p99_ms,
                lat.max_ms, age.p50_ms, age.p99_ms, age.max_ms, static_cast<unsigned long long>(s.gaps()),
                s.max_interval_ms(), s.stamps_increasing() ? "true" : "false");
  } else {
    std::printf("%-28s %7llu samples %9.2f Hz  latency p50 %.3f p99 %.3f max %.3f ms  stamp age p50 %.3f p99 %.3f "
                "max %.3f ms  gaps %llu (longest %.1f ms)\n",
                name.c_str(), static_cast<unsigned long long>(s.received()), s.rate_hz(), lat.p50_ms, lat.p99_ms,
                lat.max_ms, age.p50_ms, age.p99_ms, age.max_ms, static_cast<unsigned long long>(s.gaps()),
                s.max_interval_ms());
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const auto args = parse(argc, argv);
  if (!args) {
    usage();
    return 2;
  }
  const Args& a = *args;
  const auto ns = insd::dds::normalise_namespace(a.ns);
  if (!ns) {
    std::fprintf(stderr, "insd-echo: '%s' is not a valid ROS 2 namespace\n", a.ns.c_str());
    return 2;
  }
  std::vector<TopicId> ids;
  if (a.topics.empty()) {
    for (const auto& t : insd::dds::topic_catalogue()) ids.push_back(t.id);
  }
  for (const auto& key : a.topics) {
    const auto id = insd::dds::topic_by_key(key);
    if (!id) {
      std::fprintf(stderr, "insd-echo: unknown topic '%s'\n", key.c_str());
      usage();
      return 2;
    }
    ids.push_back(*id);
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  dds_entity_t domain = 0;
  if (!a.cyclone_config.empty()) {
    const std::string uri = a.cyclone_config.rfind('<', 0) == 0 || a.cyclone_config.rfind("file://", 0) == 0
                                ? a.cyclone_config
                                : "file://" + a.cyclone_config;
    domain = dds_create_domain(static_cast<dds_domainid_t>(a.domain), uri.c_str());
    if (domain < 0) {
      std::fprintf(stderr, "insd-echo: cannot create domain from %s: %s\n", a.cyclone_config.c_str(),
                   dds_strretcode(domain));
      return 2;
    }
  }
  dds_qos_t* participant_qos = dds_create_qos();
  if (!a.security_dir.empty() || !a.security_files.empty()) {
    insd::dds::SecurityFiles files = insd::dds::security_files_in(a.security_dir, a.identity);
    for (const auto& [option, path] : a.security_files) *security_file(files, option) = path;
    if (const insd::Status st = insd::dds::resolve_security_files(files, ""); !st) {
      std::fprintf(stderr, "insd-echo: %s\n", st.message().c_str());
      return 2;
    }
    insd::dds::add_security_properties(participant_qos, files);
  }
  const dds_entity_t participant =
      dds_create_participant(static_cast<dds_domainid_t>(a.domain), participant_qos, nullptr);
  dds_delete_qos(participant_qos);
  if (participant < 0) {
    std::fprintf(stderr, "insd-echo: cannot create participant: %s\n", dds_strretcode(participant));
    return 2;
  }
  const std::int64_t start_ns = insd::dds::monotonic_now_ns();
  const double limit_s = a.duration_s > 0 ? a.duration_s : a.timeout_s;
  const std::int64_t deadline_ns = limit_s > 0 ? start_ns + static_cast<std::int64_t>(limit_s * 1e9) : INT64_MAX;

  int rc = 0;
  if (a.list) {
    rc = list_publications(participant, a, *ns, deadline_ns);
  } else {
    const dds_entity_t waitset = dds_create_waitset(participant);
    struct Sub {
      TopicId id;
      std::string name;
      dds_entity_t reader;
      insd::echo::TopicStats stats;
      long received = 0;
    };
    std::vector<Sub> subs;
    for (const TopicId id : ids) {
      const auto& info = insd::dds::topic_info(id);
      insd::dds::QosSettings q = insd::dds::default_qos(info.profile);
      if (a.reliable) q.reliable = *a.reliable;
      q.depth = std::max(q.depth, 100);  // a reader keeps more than the writer, to ride out bursts
      dds_qos_t* qos = insd::dds::make_qos(q);
      const std::string name = insd::dds::dds_topic_name(*ns, info.key);
      const dds_entity_t topic = dds_create_topic(participant, info.descriptor, name.c_str(), qos, nullptr);
      const dds_entity_t reader = topic > 0 ? dds_create_reader(participant, topic, qos, nullptr) : topic;
      dds_delete_qos(qos);
      if (reader < 0) {
        // With DDS Security, NOT_ALLOWED_BY_SECURITY: this identity's permissions do not grant it.
        std::fprintf(stderr, "insd-echo: cannot subscribe to %s: %s\n", name.c_str(), dds_strretcode(reader));
        dds_delete(domain > 0 ? domain : participant);
        return 2;
      }
      const dds_entity_t cond = dds_create_readcondition(reader, DDS_ANY_STATE);
      dds_waitset_attach(waitset, cond, static_cast<dds_attach_t>(subs.size()));
      subs.push_back({id, name, reader, {}});
    }
    std::int64_t next_report_ns = start_ns + 1'000'000'000;
    auto all_done = [&subs, &a] {
      if (a.count == 0) return false;
      for (const Sub& s : subs) {
        if (s.received < a.count) return false;
      }
      return true;
    };
    while (g_stop == 0 && !all_done()) {
      const std::int64_t now = insd::dds::monotonic_now_ns();
      if (now >= deadline_ns) {
        rc = a.duration_s > 0 || a.count == 0 ? 0 : 1;
        break;
      }
      dds_waitset_wait(waitset, nullptr, 0, DDS_MSECS(100));
      for (Sub& s : subs) {
        void* samples[32] = {};
        dds_sample_info_t infos[32];
        const dds_return_t n = dds_take(s.reader, samples, infos, 32, 32);
        const std::int64_t rx_ns = insd::dds::realtime_now_ns();
        for (dds_return_t i = 0; i < n && (a.count == 0 || s.received < a.count); ++i) {
          if (!infos[i].valid_data) continue;
          ++s.received;
          if (a.stats) {
            s.stats.add(infos[i].source_timestamp, insd::echo::sample_stamp_ns(s.id, samples[i]), rx_ns);
            continue;
          }
          insd::echo::Emitter e(a.json);
          if (a.json) {
            e.field("topic", s.name);
            e.field("type", std::string_view(insd::dds::topic_info(s.id).descriptor->m_typename));
            e.field("publication_ns", std::int64_t{infos[i].source_timestamp});
            e.field("reception_ns", rx_ns);
            e.begin("data");
          }
          insd::echo::print_sample(s.id, samples[i], e);
          if (a.json) e.end();
          std::fputs(e.finish().c_str(), stdout);
          if (a.json) std::fputc('\n', stdout);
        }
        if (n > 0) dds_return_loan(s.reader, samples, n);
      }
      std::fflush(stdout);
      if (a.stats && !a.json && insd::dds::monotonic_now_ns() >= next_report_ns) {
        next_report_ns += 1'000'000'000;
        for (const Sub& s : subs) {
          if (s.stats.received() > 0) print_stats(s.name, s.stats, false);
        }
      }
    }
    if (a.stats) {
      for (const Sub& s : subs) {
        if (s.stats.received() > 0 || a.json) print_stats(s.name, s.stats, a.json);
      }
    }
  }
  dds_delete(domain > 0 ? domain : participant);
  return rc;
}

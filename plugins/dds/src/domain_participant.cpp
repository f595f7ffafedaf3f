#include "insd/dds/domain_participant.hpp"

#include <cstddef>
#include <filesystem>
#include <system_error>
#include <vector>

#include <spdlog/spdlog.h>

namespace insd::dds {

Status resolve_cyclone_config(const std::string& value, std::string_view config_path, std::string_view who,
                              std::string& absolute) {
  absolute.clear();
  if (value.empty()) return Status::ok();
  std::error_code ec;
  std::filesystem::path p(value);
  if (p.is_relative() && !config_path.empty()) {
    p = std::filesystem::absolute(std::filesystem::path(config_path), ec).parent_path() / p;
  }
  if (!std::filesystem::is_regular_file(p, ec)) {
    return Status::error(std::string(who) + ": cyclone_config " + p.string() + " is not a readable file");
  }
  absolute = std::filesystem::absolute(p, ec).string();
  return Status::ok();
}

Status open_participant(int id, const std::string& cyclone_config, const dds_qos_t* qos, std::string_view who,
                        DomainParticipant& out, std::string_view participant_hint) {
  out = {};
  if (!cyclone_config.empty()) {
    const std::string uri = "file://" + cyclone_config;
    const dds_entity_t dom = dds_create_domain(static_cast<dds_domainid_t>(id), uri.c_str());
    if (dom > 0) {
      out.domain = dom;
    } else if (dom == DDS_RETCODE_PRECONDITION_NOT_MET) {
      // Another part of this process made the domain first: its configuration stands.
      spdlog::warn("{}: domain {} already exists in this process; {} not applied", who, id, cyclone_config);
    } else {
      return Status::error(std::string(who) + ": cannot create domain with " + cyclone_config + ": " +
                           dds_strretcode(dom));
    }
  }
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(id), qos, nullptr);
  if (participant < 0) {
    close_participant(out);
    return Status::error(std::string(who) + ": cannot create participant" + std::string(participant_hint) + ": " +
                         dds_strretcode(participant));
  }
  out.participant = participant;
  return Status::ok();
}

void close_participant(DomainParticipant& p) {
  if (p.domain > 0) {
    dds_delete(p.domain);
  } else if (p.participant > 0) {
    dds_delete(p.participant);
  }
  p = {};
}

dds_entity_t create_keyless_writer(dds_entity_t participant, const dds_topic_descriptor_t* descriptor,
                                   const char* name, const dds_qos_t* qos) {
  const dds_entity_t topic = dds_create_topic(participant, descriptor, name, qos, nullptr);
  if (topic < 0) return topic;
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, nullptr);
  if (writer < 0) return writer;
  // A keyless type's key is empty, so a zeroed sample names its one instance (only key fields are
  // read to find it). The registration's reference lasts until the writer is deleted.
  std::vector<std::max_align_t> zeroed(descriptor->m_size / sizeof(std::max_align_t) + 1);
  dds_instance_handle_t held = 0;
  const dds_return_t rc = dds_register_instance(writer, &held, zeroed.data());
  if (rc != DDS_RETCODE_OK) {
    dds_delete(writer);
    return rc;
  }
  return writer;
}

std::uint32_t matched_readers(dds_entity_t writer) {
  dds_publication_matched_status_t status{};
  if (writer <= 0 || dds_get_publication_matched_status(writer, &status) != DDS_RETCODE_OK) return 0;
  return status.current_count;
}

}  // namespace insd::dds

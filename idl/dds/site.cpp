#include "idl/dds/site.h"

#include "common/runtime/runtime.h"

namespace teleprog::dds {

EndpointOptions site_endpoint(const std::string& participant, const runtime::ProcessOptions& process,
                              transport::Direction outgoing) {
  const transport::Direction incoming = outgoing == transport::Direction::kUplink ? transport::Direction::kDownlink
                                                                                   : transport::Direction::kUplink;
  EndpointOptions o;
  o.domain_id = process.domain;
  o.participant_name = participant;
  o.profiles_file = runtime::find_project_file(process.dds_profile);
  o.publish = topics_of(outgoing);
  o.subscribe = topics_of(incoming);
  o.subscribe.push_back(transport::Topic::kLinkStatistics);
  if (!process.security_dir.empty()) o.security = security_files(process.security_dir, participant);
  return o;
}

}  // namespace teleprog::dds

#pragma once
// The DDS endpoint of one site as both executables open it (operator_station: domain A,
// publishing the uplink; remote_workcell: domain B, publishing the downlink): the process's
// domain and profiles file, the topics of its direction out, the other direction and the link's
// statistics in.

#include "common/runtime/process.h"
#include "idl/dds/dds_endpoint.h"

#include <string>

namespace teleprog::dds {

/// With `process.security_dir`, the participant's DDS Security credentials from there.
/// @throws std::runtime_error when the profiles file cannot be found (runtime::find_project_file)
/// or a credential file is missing (security_files).
EndpointOptions site_endpoint(const std::string& participant, const runtime::ProcessOptions& process,
                              transport::Direction outgoing);

}  // namespace teleprog::dds

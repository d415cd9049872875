#pragma once
// Internal to lineup_core: the Fast DDS QoS behind each preset. Exported (not installed) only so
// that test/bench/transport can give its raw Fast DDS baseline exactly the SDK's QoS.
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string>

#include "lineup/core/export.hpp"
#include "lineup/core/qos.hpp"

namespace lineup {

namespace msg {
struct TypeInfo;
}

// Data-sharing is automatic in `shm_dir` for bounded types (off with LINEUP_DATA_SHARING=off).
LINEUP_EXPORT eprosima::fastdds::dds::DataWriterQos writer_qos(QosPreset preset,
                                                               const msg::TypeInfo& type,
                                                               const std::string& shm_dir);
LINEUP_EXPORT eprosima::fastdds::dds::DataReaderQos reader_qos(QosPreset preset,
                                                               const msg::TypeInfo& type,
                                                               const std::string& shm_dir);

}  // namespace lineup

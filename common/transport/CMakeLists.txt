tp_library(tp_transport SOURCES messages.cpp detail/byte_codec.cpp command_codec.cpp compact_frame.cpp link_frame.cpp rtt_estimator.cpp reliable.cpp downlink_queue.cpp arrival_log.cpp)

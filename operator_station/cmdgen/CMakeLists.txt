# tp_cmdgen: automatic generation of symbolic slave commands (seed §8): task frames (§8.2),
# compliant and guarded motions (§8.3-8.4) from the contact history and the §7-filtered
# trajectory, and the text form of the uplinked streams. docs/command_generation.md.
tp_library(tp_cmdgen
  SOURCES contact.cpp task_frame.cpp commands.cpp command_generator.cpp command_writer.cpp
          detail/motion_rules.cpp detail/remote_state.cpp detail/stream_plan.cpp
          detail/stream_commands.cpp
  PUBLIC_DEPS tp_lang tp_world tp_trajectory tp_geometry)

# tp_session: the station's live session (seed §3.1, §4.3-§4.10, §8): the virtual copy of the
# remote site (World + arm guard + kinesthetic loop), the command generator, the supervisor, model
# updates and recovery, behind one step API that every operator client drives.
tp_library(tp_session
  SOURCES virtual_site.cpp arm_guard.cpp model_updates.cpp error_reports.cpp rollback_points.cpp command_changes.cpp station_session.cpp
    station_session_operator.cpp task_dialogue.cpp
  PUBLIC_DEPS tp_master tp_filter tp_world tp_cmdgen tp_supervisor tp_transport tp_robot
  PRIVATE_DEPS tp_slave tp_scenario tp_lang tp_log)

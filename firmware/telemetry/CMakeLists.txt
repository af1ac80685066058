# auv_telemetry: the firmware's telemetry CSV (application side: file I/O, never called from the loop thread).
# Shared by auv_fw and auv_offline so that a HIL run and an offline run can be compared byte for byte.
auv_glob_library(auv_telemetry
  SOURCE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/..
  PUBLIC_LIBS auv_app)

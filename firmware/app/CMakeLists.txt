# auv_app: the firmware application's OS-free part — the controller node (bus → decode → law → encode →
# bus), shared by auv_fw, the offline runner and the tests. OS-free like the core.
auv_glob_library(auv_app
  SOURCE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/..
  PUBLIC_LIBS auv_core auv_protocol auv_hal_headers
  PRIVATE_LIBS auv_embedded_flags)

# auv_protocol: the CAN codec shared by firmware and simulator. OS-free like the core (no heap, no exceptions).
auv_glob_library(auv_protocol
  SOURCE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/..
  PUBLIC_LIBS auv_hal_headers
  PRIVATE_LIBS auv_embedded_flags)

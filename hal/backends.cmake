# Backends, chosen by what a binary links: auv_hal_inproc (offline, OS-free) or auv_hal_linux (SocketCAN).
auv_glob_library(auv_hal_inproc
  SOURCE_DIRS ${CMAKE_CURRENT_LIST_DIR}/inproc
  INCLUDE ${CMAKE_CURRENT_LIST_DIR}/..
  PUBLIC_LIBS auv_hal_headers)
find_package(Threads REQUIRED)
auv_glob_library(auv_hal_linux
  SOURCE_DIRS ${CMAKE_CURRENT_LIST_DIR}/linux
  INCLUDE ${CMAKE_CURRENT_LIST_DIR}/..
  PUBLIC_LIBS auv_hal_headers Threads::Threads)

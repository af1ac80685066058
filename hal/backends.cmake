# Backends, chosen by what a binary links: auv_hal_inproc (offline; OS-free in its single-thread mode, a
# std::mutex in its shared mode) or auv_hal_linux (SocketCAN, clock, real-time and system tuning).
find_package(Threads REQUIRED)
auv_glob_library(auv_hal_inproc
  SOURCE_DIRS ${CMAKE_CURRENT_LIST_DIR}/inproc
  INCLUDE ${CMAKE_CURRENT_LIST_DIR}/..
  PUBLIC_LIBS auv_hal_headers Threads::Threads)
auv_glob_library(auv_hal_linux
  SOURCE_DIRS ${CMAKE_CURRENT_LIST_DIR}/linux
  INCLUDE ${CMAKE_CURRENT_LIST_DIR}/..
  PUBLIC_LIBS auv_hal_headers Threads::Threads)

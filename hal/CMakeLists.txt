# hal/: small interfaces (CanFrame, CanPort, clock) and their backends. Only hal/linux includes Linux headers.
# auv_hal_headers (interfaces only, OS-free) is declared at top level: the protocol codec uses it.
include(${CMAKE_CURRENT_SOURCE_DIR}/backends.cmake)

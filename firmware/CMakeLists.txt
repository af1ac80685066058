# firmware/: the OS-free control core, the OS-free CAN protocol codec, the application's OS-free controller
# node (app/), and the application side: the config loader, the telemetry CSV and auv_fw's OS-bound
# runtime (runtime/: SocketCAN, real-time thread, loop timing, main).
add_subdirectory(core)
add_subdirectory(protocol)
add_subdirectory(app)
if(NOT AUV_CORE_ONLY)
  add_subdirectory(config)
  add_subdirectory(telemetry)
  add_subdirectory(runtime)
endif()

# firmware/: the OS-free control core, the OS-free CAN protocol codec, the application's OS-free controller
# node (app/), and (start-up side) the config loader.
add_subdirectory(core)
add_subdirectory(protocol)
add_subdirectory(app)
if(NOT AUV_CORE_ONLY)
  add_subdirectory(config)
endif()

# firmware/: the OS-free control core, the OS-free CAN protocol codec, and (host side) the config loader.
add_subdirectory(core)
add_subdirectory(protocol)
if(NOT AUV_CORE_ONLY)
  add_subdirectory(config)
endif()

# Closed-loop tests of the offline runner and of auv_sim's loop (label closedloop): the paper comparison,
# the firmware flow (arming, fw/plant CSVs), determinism, bad scenarios, the simulator node's bus rules.
file(GLOB _offline_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(CMAKE_CROSSCOMPILING)
  list(FILTER _offline_tests EXCLUDE REGEX "FirmwareLoopInProcessTest")
endif()
foreach(src IN LISTS _offline_tests)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE auv_offline_lib auv_sim_can GTest::gtest GTest::gtest_main auv_warnings)
  target_compile_definitions(${name} PRIVATE AUV_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  if(name STREQUAL "FirmwareLoopInProcessTest")
    # The real 1 kHz free-running loop on the monotonic clock: it failed once beside the long closed-loop
    # runs (soak, vehicle tests) of a -j 2 ctest, and passed alone. It runs alone (4 s).
    gtest_discover_tests(${name} PROPERTIES LABELS closedloop RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS closedloop DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
# The real auv_fw loop (free-running, 1 kHz on the monotonic clock) against the simulator's loop over the
# in-process bus: it links the firmware runtime. Host only: under qemu-user a 1 kHz two-thread run is not
# real time.
if(TARGET FirmwareLoopInProcessTest)
  target_link_libraries(FirmwareLoopInProcessTest PRIVATE auv_fw_runtime auv_hal_inproc)
endif()

# The same results on every target: the digests of the shipped scenarios' offline runs against a committed
# list (cross_identity.cmake; docs/vehicle-computer.md). In a cross build auv_offline runs under qemu-user.
# The list depends on whether glibc's libm fuses multiply-adds: aarch64 always does, 32-bit ARM never, an
# x86-64 host does when its CPU has FMA and AVX2 (auto: cross_identity.cmake reads /proc/cpuinfo).
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
  set(auv_libm_kind fma)
elseif(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  set(auv_libm_kind nofma)
else()
  set(auv_libm_kind auto)
endif()
add_test(NAME CrossIdentity.OfflineRunsMatchTheCommittedDigests
  COMMAND ${CMAKE_COMMAND} -DOFFLINE=$<TARGET_FILE:auv_offline> -DSOURCE=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cross_identity "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
          -DLIBM=${auv_libm_kind} -P ${CMAKE_CURRENT_SOURCE_DIR}/cross_identity.cmake)
set_tests_properties(CrossIdentity.OfflineRunsMatchTheCommittedDigests PROPERTIES LABELS "closedloop;cross" TIMEOUT 1500)
# On an x86-64 host, the other list too: glibc told to ignore FMA (its FMA variants need FMA and AVX2) must
# give the bits armhf gives. Where the CPU has no FMA this is the same run as the test above.
if(NOT CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_test(NAME CrossIdentity.WithoutLibmFmaTheRunsMatchTheArmhfDigests
    COMMAND ${CMAKE_COMMAND} -DOFFLINE=$<TARGET_FILE:auv_offline> -DSOURCE=${PROJECT_SOURCE_DIR}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cross_identity_nofma -DLIBM=nofma
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cross_identity.cmake)
  set_tests_properties(CrossIdentity.WithoutLibmFmaTheRunsMatchTheArmhfDigests PROPERTIES
    LABELS "closedloop;cross" TIMEOUT 1500 ENVIRONMENT "GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA")
endif()

# A diverged run is a result with its own exit status (sim_host/offline/PlantEnvelope.hpp, README).
add_test(NAME OfflineCli.ADivergedRunExitsThree
  COMMAND ${CMAKE_COMMAND} -DOFFLINE=$<TARGET_FILE:auv_offline> -DSOURCE=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/diverged_exit "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/diverged_exit.cmake)
set_tests_properties(OfflineCli.ADivergedRunExitsThree PROPERTIES LABELS closedloop TIMEOUT 300)

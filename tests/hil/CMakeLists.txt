# Hardware-in-the-loop tests over vcan (docs/realtime-and-can.md §8). The tests/hal/linux/*Test.cpp programs
# are built here.
# Those that need SocketCAN (SocketCan*Test) run through vcan-run — directly where the host kernel has
# vcan, otherwise inside a User-Mode Linux guest — with all cases of one program in one boot, so CTest
# sees one test per program (label hil). The others (clock, real-time set-up) run on the host directly.
set(AUV_VCAN_RUN ${CMAKE_CURRENT_SOURCE_DIR}/vcan-run)
# sch_tbf: the queue tests put a token-bucket qdisc on vcan0 to get a transmit queue that can fill.
set(AUV_VCAN_RUN_ARGS --module sch_tbf --timeout 300)

file(GLOB hal_linux_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/hal/linux/*Test.cpp)
foreach(src IN LISTS hal_linux_tests)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE auv_hal_linux GTest::gtest GTest::gtest_main auv_warnings)
  target_compile_definitions(${name} PRIVATE
    AUV_TEST_DATA_DIR="${AUV_TEST_DATA_DIR}" AUV_CONFIG_DIR="${AUV_CONFIG_DIR}"
    AUV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(name MATCHES "^SocketCan")
    add_test(NAME hil.${name}
      COMMAND ${AUV_VCAN_RUN} ${AUV_VCAN_RUN_ARGS} -- $<TARGET_FILE:${name}> --gtest_color=no)
    # Above vcan-run's own bound (command timeout + boot), so vcan-run reports a hang itself.
    set_tests_properties(hil.${name} PROPERTIES LABELS hil TIMEOUT 420)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The runner itself: exit status, argument quoting, working directory, the interface and the options.
add_test(NAME hil.vcan-run.selftest
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan-run-selftest ${AUV_VCAN_RUN})
set_tests_properties(hil.vcan-run.selftest PROPERTIES LABELS hil TIMEOUT 300)

# ---------------------------------------------------------------------------------------------------------
# Acceptance over vcan (docs/realtime-and-can.md §8): the HIL test groups (tests/hil/hil_*.py, Python 3
# stdlib). Each script runs its host part (e.g. auv_offline), then its CAN part through vcan-run (one boot per
# group), then its checks.
# Work files (logs, CSVs, summaries) stay in <build>/tests/hil/work/<group> for inspection.
# Debian's interpreter first (the tests use the standard library only; a pyenv shim costs processes in UML).
find_program(AUV_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT AUV_PYTHON3)
  find_program(AUV_PYTHON3 NAMES python3 REQUIRED)
endif()
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/tools/alloc_count ${CMAKE_CURRENT_BINARY_DIR}/alloc_count)

# The decoder written from the DBC alone: its self-check (CRC check value, round trips, the README table).
add_test(NAME hil.dbc.selftest
  COMMAND ${AUV_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/dbc.py ${PROJECT_SOURCE_DIR}/config/can/auv.dbc)
set_tests_properties(hil.dbc.selftest PROPERTIES LABELS "hil;unit" TIMEOUT 60)

# The independent DroneCAN decoder (spec test vectors, round trips, anomaly counters, bus-load model).
add_test(NAME hil.dronecan_ref.selftest
  COMMAND ${AUV_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/dronecan_ref.py --selftest)
set_tests_properties(hil.dronecan_ref.selftest PROPERTIES LABELS "hil;unit" TIMEOUT 60)

# Positive control of the allocation counter (no CAN needed: runs on the host).
add_test(NAME hil.alloc_count.control
  COMMAND ${AUV_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/alloc_control.py
          $<TARGET_FILE:auv_alloc_count> $<TARGET_FILE:AllocCountControl>)
set_tests_properties(hil.alloc_count.control PROPERTIES LABELS "hil;unit" TIMEOUT 60)

# The groups. Each is one CTest test with one vcan-run boot; TIMEOUT is above the script's own bounds.
if(TARGET auv_fw AND TARGET auv_sim AND TARGET auv_offline)
  set(AUV_HIL_GROUPS
    lockstep   # a: lock-step HIL == auv_offline byte for byte; candump decoded from the DBC agrees
    busload    # b: bus load from candump + canbusload vs config/can/README.md; free-running loop rate
    replay     # c: canplayer replays a recorded navigation log into auv_fw alone
    badinput   # d: cangen flood, bad CRC / DLC / counter / out-of-range frames while tracking
    faults     # e: simulator killed, link down/up, e-stop and re-arm
    txqueue    # f: full TX queue (txqueuelen 1 + tbf qdisc) never blocks the loop
    noheap     # g: no heap allocation in the loop thread of the real auv_fw (LD_PRELOAD counter)
    ctl        # auv_ctl alone arms, e-stops and re-arms auv_fw; status agrees with the bus; its error exits
    dronecan   # i: DroneCAN ESCs (classic and FD): == auv_offline, independent decode = applied commands
    restart)   # a SIGKILLed auv_fw restarted under a standing Arm stays disarmed; sd_notify (docs/packaging.md)
  foreach(group IN LISTS AUV_HIL_GROUPS)
    add_test(NAME hil.${group}
      COMMAND ${AUV_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/hil_${group}.py
              --fw $<TARGET_FILE:auv_fw> --sim $<TARGET_FILE:auv_sim> --offline $<TARGET_FILE:auv_offline>
              --shim $<TARGET_FILE:auv_alloc_count> --ctl $<TARGET_FILE:auv_ctl> --source ${PROJECT_SOURCE_DIR}
              --work ${CMAKE_CURRENT_BINARY_DIR}/work/${group})
    # One group at a time (ctest -j): parallel UML guests on a 2-core machine stretch the lock-step and
    # fault timings the groups measure.
    set_tests_properties(hil.${group} PROPERTIES LABELS hil TIMEOUT 600 RESOURCE_LOCK auv_hil_uml)
  endforeach()
endif()

# The HIL soak (tests/hil/hil_soak.py): the offline soak's scenario (tests/soak/soak.cmake) in lock-step over
# vcan, every counter, telemetry row and weight checked, == auv_offline byte for byte. Off by default, because
# make test runs every registered test and CI's hour is full (tests/hil/README.md has the measured times):
# AUV_HIL_SOAK registers hil.soak (10 simulated minutes, `make hil-soak` runs the same script directly, in
# make check-all), AUV_HIL_SOAK_SHORT hil.soak.short (1 simulated minute). Both labelled hil;soak, so
# `ctest -L soak` runs them with the offline soak left out (label closedloop).
option(AUV_HIL_SOAK "HIL soak: 10 simulated minutes of lock-step over vcan (tests/hil/hil_soak.py)" OFF)
option(AUV_HIL_SOAK_SHORT "HIL soak, 1 simulated minute (tests/hil/hil_soak.py --duration-s 60)" OFF)
if(TARGET auv_fw AND TARGET auv_sim AND TARGET auv_offline)
  set(soak_runs)
  if(AUV_HIL_SOAK)
    list(APPEND soak_runs "soak|600|9000")  # name|simulated s|CTest TIMEOUT (above the script's own bounds)
  endif()
  if(AUV_HIL_SOAK_SHORT)
    list(APPEND soak_runs "soak.short|60|1800")
  endif()
  foreach(run IN LISTS soak_runs)
    string(REPLACE "|" ";" run ${run})
    list(GET run 0 name)
    list(GET run 1 duration)
    list(GET run 2 timeout)
    add_test(NAME hil.${name}
      COMMAND ${AUV_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/hil_soak.py --duration-s ${duration}
              --fw $<TARGET_FILE:auv_fw> --sim $<TARGET_FILE:auv_sim> --offline $<TARGET_FILE:auv_offline>
              --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
    set_tests_properties(hil.${name} PROPERTIES LABELS "hil;soak" TIMEOUT ${timeout} RESOURCE_LOCK auv_hil_uml)
  endforeach()
endif()

# Group h: the cross-built aarch64 auv_fw (the binary the arm64 package ships) under qemu-aarch64 inside the
# CAN part, lock-step against this build's auv_sim, compared byte for byte with this build's auv_offline
# (docs/vehicle-computer.md). Debian 12's qemu-user (7.2; 10.0 from bookworm-backports too) answers every
# SOL_CAN_RAW setsockopt (CAN_RAW_FILTER, CAN_RAW_FD_FRAMES, …) with ENOPROTOOPT instead of translating it, so
# the aarch64 build also builds tests/hil/qemu/SockoptShim.cpp, a library the test preloads into the emulated
# auv_fw: it hands exactly those calls, with the socket, to a native helper that makes them in the kernel.
# The Makefile's configure turns it on (make test builds the aarch64 preset before the host suite runs); a
# plain `cmake --preset release` leaves it off, for machines without the cross compilers. When on, a
# missing binary or shim is a failure that says how to build it, never a skip.
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
  add_library(auv_sockopt_shim SHARED ${CMAKE_CURRENT_SOURCE_DIR}/qemu/SockoptShim.cpp)
  target_link_libraries(auv_sockopt_shim PRIVATE auv_warnings ${CMAKE_DL_LIBS})
endif()
option(AUV_HIL_AARCH64 "HIL group h: the aarch64 auv_fw under qemu-aarch64 in the loop (needs build/aarch64)" OFF)
if(AUV_HIL_AARCH64 AND NOT CMAKE_CROSSCOMPILING AND TARGET auv_sim AND TARGET auv_offline)
  set(AUV_AARCH64_FW ${PROJECT_SOURCE_DIR}/build/aarch64/firmware/runtime/auv_fw
      CACHE FILEPATH "The cross-built aarch64 auv_fw that hil.aarch64 runs under qemu-aarch64")
  set(AUV_AARCH64_SOCKOPT_SHIM ${PROJECT_SOURCE_DIR}/build/aarch64/tests/hil/libauv_sockopt_shim.so
      CACHE FILEPATH "The aarch64 build's tests/hil/qemu/SockoptShim.cpp, preloaded into the emulated auv_fw")
  find_program(AUV_QEMU_AARCH64 NAMES qemu-aarch64 qemu-aarch64-static)
  if(NOT AUV_QEMU_AARCH64)
    set(AUV_QEMU_AARCH64 qemu-aarch64)  # the test then fails saying it cannot start it
  endif()
  add_test(NAME hil.aarch64
    COMMAND ${AUV_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/hil_aarch64.py
            --fw ${AUV_AARCH64_FW} "--fw-emulator=${AUV_QEMU_AARCH64} -L /usr/aarch64-linux-gnu"
            --fw-preload ${AUV_AARCH64_SOCKOPT_SHIM}
            --sim $<TARGET_FILE:auv_sim> --offline $<TARGET_FILE:auv_offline>
            --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/work/aarch64)
  set_tests_properties(hil.aarch64 PROPERTIES LABELS "hil;cross" TIMEOUT 600 RESOURCE_LOCK auv_hil_uml)
endif()

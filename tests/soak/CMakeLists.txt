# The soak (label closedloop): the vehicle scenario for one simulated hour in CI, checked window by window by
# check_soak.py (weights bounded, no error growth, memory flat, nothing non-finite, no reject); `make soak`
# runs the same checks over 6 hours. Host builds only: under qemu-user an hour of the loop takes tens of
# minutes, and the cross suites show the same arithmetic bit for bit through CrossIdentity.
if(NOT CMAKE_CROSSCOMPILING AND TARGET auv_offline)
  find_program(AUV_SOAK_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT AUV_SOAK_PYTHON3)
    find_program(AUV_SOAK_PYTHON3 NAMES python3 REQUIRED)
  endif()
  add_test(NAME Soak.OneHourOfTheVehicleScenarioHoldsEveryRule
    COMMAND ${CMAKE_COMMAND} -DOFFLINE=$<TARGET_FILE:auv_offline> -DPYTHON=${AUV_SOAK_PYTHON3}
            -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/soak_1h -DDURATION_S=3600
            -DWINDOW_S=600 -P ${CMAKE_CURRENT_SOURCE_DIR}/soak.cmake)
  set_tests_properties(Soak.OneHourOfTheVehicleScenarioHoldsEveryRule PROPERTIES LABELS closedloop TIMEOUT 900)
  # The checker itself must fail on a table that breaks a rule.
  add_test(NAME Soak.CheckerFailsOnGrowingWeightsAndMemory
    COMMAND ${AUV_SOAK_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_soak_selftest.py
            ${CMAKE_CURRENT_SOURCE_DIR}/check_soak.py)
  set_tests_properties(Soak.CheckerFailsOnGrowingWeightsAndMemory PROPERTIES LABELS unit)
endif()

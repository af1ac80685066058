# soak.cmake — run auv_offline on config/scenarios/npsauv_vehicle_current_noise.toml for DURATION_S with
# --window-s WINDOW_S (NN only, no CSV) and check its per-window table with check_soak.py.
cmake_minimum_required(VERSION 3.25)
foreach(v OFFLINE PYTHON SOURCE WORK DURATION_S WINDOW_S)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "soak.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${OFFLINE} -s ${SOURCE}/config/scenarios/npsauv_vehicle_current_noise.toml -o ${WORK}
                        -c nn --no-csv --duration-s ${DURATION_S} --window-s ${WINDOW_S}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "auv_offline (soak, ${DURATION_S} s) failed (${rc}): ${err}")
endif()
message(STATUS "${err}")
execute_process(COMMAND ${PYTHON} ${SOURCE}/tests/soak/check_soak.py ${WORK}/nn_windows.csv RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the soak broke a rule (above)")
endif()

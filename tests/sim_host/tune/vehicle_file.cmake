# vehicle_file.cmake — config/controller/npsauv_vehicle.toml is auv_tune's design, byte for byte: regenerate
# it with the command in its header and compare (a hand edit of the shipped file, or a change of the rule
# that is not carried into the file, fails here). Then `auv_tune check` must pass it.
cmake_minimum_required(VERSION 3.25)
foreach(v TUNE SOURCE WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "vehicle_file.cmake: -D${v}=... is required")
  endif()
endforeach()
file(MAKE_DIRECTORY ${WORK})
set(file ${SOURCE}/config/controller/npsauv_vehicle.toml)
execute_process(
  COMMAND ${EMULATOR} ${TUNE} --vehicle npsauv --thrusters config/vehicles/npsauv_thrusters.toml --lag-s 0.1
          --scenario config/scenarios/npsauv_vehicle_current_noise.toml --filter-cutoff-rad-s 40 --kappa 0.02
  WORKING_DIRECTORY ${SOURCE} RESULT_VARIABLE rc OUTPUT_VARIABLE printed ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "auv_tune failed (${rc}): ${err}")
endif()
file(READ ${file} committed)
if(NOT printed STREQUAL committed)
  file(WRITE ${WORK}/npsauv_vehicle.toml "${printed}")
  execute_process(COMMAND diff -u ${file} ${WORK}/npsauv_vehicle.toml OUTPUT_VARIABLE d)
  message(FATAL_ERROR "config/controller/npsauv_vehicle.toml is not auv_tune's output. Regenerate it with the "
                      "command in its header (from the repository root) and re-run the vehicle tests.\n${d}")
endif()
execute_process(
  COMMAND ${EMULATOR} ${TUNE} check --controller config/controller/npsauv_vehicle.toml --vehicle npsauv
          --thrusters config/vehicles/npsauv_thrusters.toml --lag-s 0.1
          --scenario config/scenarios/npsauv_vehicle_current_noise.toml
  WORKING_DIRECTORY ${SOURCE} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "auv_tune check refuses the shipped vehicle file (${rc}):\n${out}${err}")
endif()
message(STATUS "npsauv_vehicle.toml is auv_tune's design and passes its check")

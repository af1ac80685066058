# tune_cli.cmake — auv_tune's command line (docs/gain-design.md §4): a design prints a controller file and
# exits 0; a bad thruster file exits 2 naming file, key and reason; no safe design exits 3 naming the rule.
#   cmake -DTUNE=<auv_tune> -DSOURCE=<repo> -DWORK=<dir> [-DEMULATOR=...] -P tune_cli.cmake
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(nps --vehicle npsauv --thrusters ${SOURCE}/config/vehicles/npsauv_thrusters.toml --lag-s 0.1)

# 0: the NPS AUV at T = 0.1 s with the paper scenario's noise, written with -o.
execute_process(COMMAND ${EMULATOR} ${TUNE} ${nps} --scenario ${SOURCE}/config/scenarios/npsauv_paper_current_noise.toml
                        -o ${WORK}/nps.toml
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "auv_tune on the NPS AUV: expected exit 0, got ${rc}\n${err}")
endif()
file(READ ${WORK}/nps.toml text)
if(NOT text MATCHES "\ninertia_scale = \\[" OR NOT text MATCHES "φ_m = 4[5-9]")
  message(FATAL_ERROR "auv_tune -o: no controller file with a ≥ 45° margin:\n${text}")
endif()
if(NOT err MATCHES "ω_c lowered")
  message(FATAL_ERROR "auv_tune: stderr does not say why ω_c was lowered:\n${err}")
endif()

# 2: a thruster file with a negative thrust limit.
file(READ ${SOURCE}/config/vehicles/npsauv_thrusters.toml thrusters)
string(REPLACE "max_forward_thrust_n = 1800.0       # [N] sizing table above"
               "max_forward_thrust_n = -1800.0" thrusters "${thrusters}")
file(WRITE ${WORK}/bad_thrusters.toml "${thrusters}")
execute_process(COMMAND ${EMULATOR} ${TUNE} --vehicle npsauv --thrusters ${WORK}/bad_thrusters.toml --lag-s 0.1
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "auv_tune on a bad thruster file: expected exit 2, got ${rc}\n${err}")
endif()
if(NOT err MATCHES "bad_thrusters.toml: thruster\\[0\\]\\.max_forward_thrust_n: must be > 0")
  message(FATAL_ERROR "auv_tune: the error does not name file, key and reason:\n${err}")
endif()
if(NOT out STREQUAL "")
  message(FATAL_ERROR "auv_tune printed a design for a bad thruster file:\n${out}")
endif()

# 2: a missing file and a wrong option value.
execute_process(COMMAND ${EMULATOR} ${TUNE} --vehicle npsauv --thrusters ${WORK}/none.toml --lag-s 0.1
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "none.toml")
  message(FATAL_ERROR "auv_tune on a missing thruster file: expected exit 2 naming it, got ${rc}\n${err}")
endif()
execute_process(COMMAND ${EMULATOR} ${TUNE} ${nps} --eta-sigma 1 2 3 RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "auv_tune --eta-sigma with 3 values: expected exit 2, got ${rc}\n${err}")
endif()

# 3: navigation noise no crossover above the floor survives.
execute_process(COMMAND ${EMULATOR} ${TUNE} ${nps} --eta-sigma 0.05 0.05 0.05 0.05 0.05 0.05
                        --nu-sigma 0 0 0 0 0 0
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 3 OR NOT err MATCHES "no safe design.*noise rule 5")
  message(FATAL_ERROR "auv_tune with absurd noise: expected exit 3 naming rule 5, got ${rc}\n${err}")
endif()
message(STATUS "auv_tune: exit 0, 2, 2, 2, 3 as documented")

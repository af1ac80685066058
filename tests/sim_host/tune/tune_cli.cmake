# tune_cli.cmake — auv_tune's command line (docs/gain-design.md §5, §6): a design prints a controller file and
# exits 0; a bad thruster file exits 2 naming file, key and reason; no safe design exits 3 naming the rule;
# auv_tune check exits 3 on the paper's gains and on the vehicle file at a 45° budget, 0 at 35°, 2 on a bad
# controller file.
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
# check: the paper's gains at T = 0.1 s fail (docs/nn-controller.md §11.2).
set(check check --vehicle npsauv --thrusters ${SOURCE}/config/vehicles/npsauv_thrusters.toml --lag-s 0.1
    --scenario ${SOURCE}/config/scenarios/npsauv_vehicle_current_noise.toml)
execute_process(COMMAND ${EMULATOR} ${TUNE} ${check} --controller ${SOURCE}/config/controller/npsauv_paper_normalised.toml
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 3 OR NOT out MATCHES "FAIL  NN phase margin φ_m = -5[0-9]" OR NOT out MATCHES "result: FAIL")
  message(FATAL_ERROR "auv_tune check on the paper gains: expected exit 3 and a failed NN margin, got ${rc}\n${out}${err}")
endif()
# check: the first, hand-made vehicle design has 36.9° (NN) with its filter: fails 45°, passes 35°.
execute_process(COMMAND ${EMULATOR} ${TUNE} ${check} --controller ${SOURCE}/tests/data/tune/npsauv_vehicle_hand.toml
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 3 OR NOT out MATCHES "FAIL  NN phase margin φ_m = 36.9° \\(needs ≥ 45.0°\\); the filter takes 6.02°")
  message(FATAL_ERROR "auv_tune check on the vehicle file: expected exit 3 at 45°, got ${rc}\n${out}${err}")
endif()
execute_process(COMMAND ${EMULATOR} ${TUNE} ${check} --controller ${SOURCE}/tests/data/tune/npsauv_vehicle_hand.toml
                        --min-phase-margin-deg 35
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "result: PASS \\(40 checks\\)" OR out MATCHES "FAIL")
  message(FATAL_ERROR "auv_tune check on the vehicle file at 35°: expected exit 0, got ${rc}\n${out}${err}")
endif()
# check: a design written by the tool passes its own check (same noise: the paper scenario's).
execute_process(COMMAND ${EMULATOR} ${TUNE} check ${nps} --controller ${WORK}/nps.toml
                        --scenario ${SOURCE}/config/scenarios/npsauv_paper_current_noise.toml
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "auv_tune check on its own design: expected exit 0, got ${rc}\n${out}")
endif()
# check: a bad controller file exits 2 naming file and key.
file(READ ${SOURCE}/tests/data/tune/npsauv_vehicle_hand.toml controller)
string(REPLACE "f_gain = 10.9" "f_gain = -10.9" controller "${controller}")
file(WRITE ${WORK}/bad_controller.toml "${controller}")
execute_process(COMMAND ${EMULATOR} ${TUNE} ${check} --controller ${WORK}/bad_controller.toml
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "bad_controller.toml: tuning.f_gain" OR NOT out STREQUAL "")
  message(FATAL_ERROR "auv_tune check on a bad controller file: expected exit 2 naming file and key, got ${rc}\n${err}")
endif()
message(STATUS "auv_tune: exit 0, 2, 2, 2, 3; check 3, 3, 0, 0, 2 as documented")

# campaign_cli.cmake — auv_campaign end to end on a small campaign (3 draws of 10 s of
# config/scenarios/npsauv_paper_current_noise.toml; docs/campaign.md):
#  1. `local` twice with the same seed → byte-identical campaign.csv and summary.md;
#  2. one draw run alone with `run --draw 1` → the same header and the same row as in the local run;
# (10 s: the machine runs the loop at about 20× real time when shared, and CI's suite has a time budget.)
#  3. `summary` with plots → the two PNGs;
#  4. a scenario with a bad [mismatch] value → exit 1 naming file, key and reason.
# In a cross build (EMULATOR set) `local` cannot start the target binary from inside qemu-user, so the
# draws are run one by one with `run` and merged with `summary` instead.
#   cmake -DCAMPAIGN=<auv_campaign> -DSOURCE=<repo> -DWORK=<dir> [-DEMULATOR=...] -P campaign_cli.cmake
cmake_minimum_required(VERSION 3.25)
foreach(v CAMPAIGN SOURCE WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "campaign_cli.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(scenario ${SOURCE}/config/scenarios/npsauv_paper_current_noise.toml)
set(common --scenario ${scenario} --seed 5 --duration-s 10)

function(campaign expect_rc)
  execute_process(COMMAND ${EMULATOR} ${CAMPAIGN} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL expect_rc)
    message(FATAL_ERROR "auv_campaign ${ARGN}: exit ${rc}, expected ${expect_rc}\n${out}\n${err}")
  endif()
  set(last_err "${err}" PARENT_SCOPE)
endfunction()

# 1. Two campaigns, same arguments.
foreach(dir a b)
  if(EMULATOR)
    foreach(k 0 1 2)
      campaign(0 run ${common} --draw ${k} --out ${WORK}/${dir})
    endforeach()
    campaign(0 summary --out ${WORK}/${dir} --no-plots)
  else()
    campaign(0 local ${common} --draws 3 --jobs 2 --no-plots --out ${WORK}/${dir})
  endif()
endforeach()
foreach(f campaign.csv summary.md)
  file(SHA256 ${WORK}/a/${f} ha)
  file(SHA256 ${WORK}/b/${f} hb)
  if(NOT ha STREQUAL hb)
    message(FATAL_ERROR "${f} differs between two campaigns with the same seed")
  endif()
endforeach()
file(STRINGS ${WORK}/a/campaign.csv merged)
list(LENGTH merged n)
if(NOT n EQUAL 4)
  message(FATAL_ERROR "campaign.csv: ${n} lines, expected a header and 3 rows")
endif()

# 2. Draw 1 alone.
campaign(0 run ${common} --draw 1 --out ${WORK}/alone)
file(STRINGS ${WORK}/alone/draw_1.csv alone)
list(GET alone 0 header_alone)
list(GET alone 1 row_alone)
list(GET merged 0 header_merged)
list(GET merged 2 row_merged)
if(NOT header_alone STREQUAL header_merged OR NOT row_alone STREQUAL row_merged)
  message(FATAL_ERROR "draw 1 alone differs from its row of the local run:\n${row_alone}\n${row_merged}")
endif()
list(GET merged 1 row_0)
if(row_0 STREQUAL row_merged)
  message(FATAL_ERROR "draws 0 and 1 are the same draw")
endif()

# 3. The plots (not under qemu-user: the host's python3 is not the target's).
if(NOT EMULATOR)
  campaign(0 summary --out ${WORK}/a)
  foreach(png ratio_per_dof.png ratio_map.png)
    if(NOT EXISTS ${WORK}/a/${png})
      message(FATAL_ERROR "summary wrote no ${png}: ${last_err}")
    endif()
  endforeach()
endif()

# 4. A bad [mismatch] table.
file(READ ${scenario} text)
string(REPLACE "../" "${SOURCE}/config/" text "${text}")
file(WRITE ${WORK}/bad.toml "${text}\n[mismatch]\nzg_scale = 9.0\n")
campaign(1 run --scenario ${WORK}/bad.toml --draw 0 --out ${WORK}/bad)
foreach(part "${WORK}/bad.toml" "mismatch.zg_scale" "9")
  string(FIND "${last_err}" "${part}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the error does not name '${part}':\n${last_err}")
  endif()
endforeach()
message(STATUS "campaign_cli: reproducible, draw 1 alone equals its row, plots written, bad table refused")

# The validation study (benchmarks/study/run.sh, docs/validation.md) in its quick mode: every
# step on small inputs, then benchmarks/study/check.py on what it wrote (invariants that hold at
# any size: mass balance, solver agreement, the ordered arrays' pore merging and their
# Zick & Homsy band, the DEM step's divergence, refusal of an unstable coupled step, ...).
# About a minute in Release; the sanitizer suite skips it (its runs are the same code the unit
# and CLI tests already drive, at 10-50 x the cost).
if(NOT P2F_SANITIZE)
  # A fresh folder each time: the study reuses the packings and results it finds.
  add_test(NAME "study: quick"
           COMMAND bash -c "rm -rf \"$2\" && P2F=\"$1\" WORK=\"$2\" bash \"$3\" --quick" study
                   $<TARGET_FILE:pore2field> ${CMAKE_CURRENT_BINARY_DIR}/quick
                   ${PROJECT_SOURCE_DIR}/benchmarks/study/run.sh)
  set_tests_properties("study: quick" PROPERTIES TIMEOUT 900)
endif()
# check.py itself: a check over no rows, or over rows that failed, must fail.
add_test(NAME "study: check.py fails on empty selections and failed rows"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_selftest.py
                 ${PROJECT_SOURCE_DIR}/benchmarks/study/check.py)

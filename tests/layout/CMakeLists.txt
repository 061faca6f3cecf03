# The structure rules of docs/code_map.md (modules listed, functions of at most 120 lines in
# lib/, parameter headers only in lib/config), and the checker's own self-test on a made-up
# file (so that a checker that finds nothing cannot pass unnoticed). Python only: seconds.
foreach(_check modules functions config)
  add_test(NAME "layout: ${_check}"
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layout.py ${PROJECT_SOURCE_DIR} ${_check})
endforeach()
add_test(NAME "layout: checker self-test"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layout.py --self-test)

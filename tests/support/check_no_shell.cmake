# Issue 16: no shell between threefold and the tools it runs. Every external program starts through
# run_process (host/support/run_process.hpp) with an argument vector; a system() or popen() call
# would hand a command string, and the paths in it, to /bin/sh. Fails listing each such line.
file(GLOB_RECURSE sources
     ${ROOT}/host/*.cpp ${ROOT}/host/*.hpp ${ROOT}/host/*.c ${ROOT}/host/*.h
     ${ROOT}/model/*.cpp ${ROOT}/model/*.hpp ${ROOT}/model/*.c ${ROOT}/model/*.h
     ${ROOT}/testbench/*.cpp ${ROOT}/testbench/*.hpp ${ROOT}/testbench/*.c ${ROOT}/testbench/*.h)
set(found "")
foreach(source ${sources})
  file(STRINGS ${source} lines REGEX "(^|[^A-Za-z0-9_])(system|popen) *\\(")
  if(lines)
    file(RELATIVE_PATH relative ${ROOT} ${source})
    foreach(line IN LISTS lines)
      string(STRIP "${line}" line)
      if(line MATCHES "(system|popen) *\\(")
        string(APPEND found "\n  ${relative}: ${line}")
      endif()
    endforeach()
  endif()
endforeach()
if(found)
  message(FATAL_ERROR "a shell runs commands (use run_process with an argument vector):${found}")
endif()
list(LENGTH sources count)
message(STATUS "no system() or popen() in ${count} files")

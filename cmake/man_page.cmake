# Generates the man page conetrace.1 from the binary's own --help texts with help2man (run by the build with
# -DBINARY=... -DOUTPUT=... -DHELP2MAN=...): the top-level help, then one section per subcommand.
foreach(var BINARY OUTPUT HELP2MAN)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "man_page.cmake: ${var} is not set")
  endif()
endforeach()

string(CONCAT include_text "[DESCRIPTION]\nconetrace renders soft shadows and glossy reflections by cone tracing, after K. Brandt,\n"
    "\"Rendering Soft Shadows and Glossy Reflections with Cone Tracing\", beside a distributed ray tracer on Embree 3.\n"
    "Scene files are JSON; the installed example scenes are in share/conetrace/scenes, the documentation in\n"
    "share/doc/conetrace.\n\n[COMMANDS]\n")
foreach(cmd render compare cone-view bench)
  execute_process(COMMAND "${BINARY}" ${cmd} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "man_page.cmake: '${BINARY} ${cmd} --help' failed (${rc})")
  endif()
  # The usage line names the binary by the path it was run with; the page names it conetrace.
  string(REGEX REPLACE "Usage: [^ ]+conetrace" "Usage: conetrace" help "${help}")
  string(APPEND include_text ".SS ${cmd}\n.nf\n${help}.fi\n")
endforeach()
string(APPEND include_text "\n[EXIT STATUS]\n0 success, 1 runtime failure (I/O, an unreadable image), 2 bad input (scene, flags).\n")
file(WRITE "${OUTPUT}.h2m" "${include_text}")

execute_process(
  COMMAND "${HELP2MAN}" --no-info --no-discard-stderr --section 1
          --name "soft shadows and glossy reflections with cone tracing"
          --include "${OUTPUT}.h2m" --output "${OUTPUT}" "${BINARY}"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "man_page.cmake: help2man failed (${rc})")
endif()

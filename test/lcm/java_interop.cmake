# ctest driver of the Java interop test: C++ writes the samples, LCM's Java
# implementation decodes them (printing the same dump) and encodes them again,
# C++ decodes Java's bytes. Passes when the three dumps are equal and the bytes
# are identical. Arguments: -DCPP=lcm_java_interop -DJAVA=java -DCLASSPATH=...
# -DWORK_DIR=a scratch directory.
foreach(var CPP JAVA CLASSPATH WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "java_interop.cmake needs -D${var}=...")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

execute_process(COMMAND ${CPP} write ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE cpp_dump ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "C++ could not write the samples (${rc}): ${err}")
endif()
execute_process(COMMAND ${JAVA} -cp ${CLASSPATH} LcmInterop ${WORK_DIR}
  RESULT_VARIABLE rc OUTPUT_VARIABLE java_dump ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "Java could not decode C++'s messages (${rc}): ${err}")
endif()
execute_process(COMMAND ${CPP} check ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE back_dump ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "C++ could not decode Java's messages (${rc}): ${err}")
endif()

if(NOT java_dump STREQUAL cpp_dump)
  message(FATAL_ERROR "Java decoded other values than C++ wrote.\nC++:\n${cpp_dump}\nJava:\n${java_dump}")
endif()
if(NOT back_dump STREQUAL cpp_dump)
  message(FATAL_ERROR "C++ decoded other values from Java's bytes.\nC++:\n${cpp_dump}\nback:\n${back_dump}")
endif()
message(STATUS "Java and C++ agree on every field of every type:\n${java_dump}")

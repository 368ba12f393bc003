# Reference implementations kept only to check the shipped ones against (slow, simple, or the
# previous version of an algorithm whose results must stay identical). Never linked into a shipped
# library or program. Each tests/reference/<name>/ folder with a CMakeLists.txt defines one static
# library `throwkit_reference_<name>` that tests and benchmarks link.
file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child ${children})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()

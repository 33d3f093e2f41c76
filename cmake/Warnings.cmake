function(ugvwatch_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Wnon-virtual-dtor)
  # A unity build (CMAKE_UNITY_BUILD, README "Tests") #includes each source into a batch file,
  # so GCC takes a source's own anonymous-namespace types for a header's and warns that a class
  # holding one has internal linkage, which is what those classes are meant to have.
  if(CMAKE_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
  endif()
  if(UGVWATCH_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

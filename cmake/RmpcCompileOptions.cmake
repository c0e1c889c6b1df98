# rmpc::compile_options: warnings, -Werror and sanitizers for the project's own targets, linked
# PRIVATE by each of them, so nothing leaks into a user's project through CMAKE_CXX_FLAGS.
add_library(rmpc_compile_options INTERFACE)
add_library(rmpc::compile_options ALIAS rmpc_compile_options)
target_compile_features(rmpc_compile_options INTERFACE cxx_std_20)
target_compile_options(rmpc_compile_options INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>
  $<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-Wall -Wextra -Wpedantic>
  $<$<BOOL:${RMPC_WERROR}>:-Werror>)
if(RMPC_SANITIZERS)
  target_compile_options(rmpc_compile_options INTERFACE
    -fsanitize=${RMPC_SANITIZERS} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(rmpc_compile_options INTERFACE -fsanitize=${RMPC_SANITIZERS})
endif()

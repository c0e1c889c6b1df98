# rmpc-codegen: the solver-package generator's command line. It reads arm files, so it lives
# with the runtime and links rmpc::config; the generator it drives (rmpc::nlp) links nothing of
# the runtime.
add_executable(rmpc-codegen rmpc_codegen.cpp)
target_link_libraries(rmpc-codegen PRIVATE rmpc::nlp rmpc::config fmt::fmt rmpc::version
                                           rmpc::compile_options)

# Writes a C++ source that holds each kernel file as a string, so the binary never looks for
# kernels relative to the working directory. Run at build time by the custom command in
# CMakeLists.txt, with -DOUTPUT=<file.cpp> -DKERNEL_FILES=<a;b;c>.
set(content "// Generated from kernels/ by cmake/embed_kernels.cmake: do not edit.\n")
string(APPEND content "#include \"cl/kernel_sources.h\"\n\nnamespace phongcl {\n\n")
string(APPEND content "const std::vector<EmbeddedKernel>& embedded_kernels() {\n")
string(APPEND content "    static const std::vector<EmbeddedKernel> files = {\n")
foreach(file IN LISTS KERNEL_FILES)
    get_filename_component(name "${file}" NAME)
    file(READ "${file}" text)
    string(APPEND content "        {\"${name}\", R\"phongcl_kernel(${text})phongcl_kernel\"},\n")
endforeach()
string(APPEND content "    };\n    return files;\n}\n\n}  // namespace phongcl\n")
file(WRITE "${OUTPUT}.tmp" "${content}")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")

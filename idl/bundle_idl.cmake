# Concatenate IDL files into one C++ raw string, dropping preprocessor lines.
# (Read whole files: IDL is full of ';', which CMake lists would split on.)
set(text "")
foreach(f IN LISTS FILES)
  file(READ ${f} content)
  string(REGEX REPLACE "(^|\n)[ \t]*#[^\n]*" "\\1" content "${content}")
  string(APPEND text "${content}\n")
endforeach()
file(WRITE ${OUT} "#include \"usar_idl/bundle.h\"\nnamespace usar::idl {\nstd::string_view bundle() {\n  static const char kText[] = R\"usaridl(${text})usaridl\";\n  return {kText, sizeof(kText) - 1};\n}\n}  // namespace usar::idl\n")

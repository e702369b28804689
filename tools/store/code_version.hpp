#pragma once
// The code version recorded in every result (`git describe --always --dirty`), taken at build
// time (tools/code_version.cmake), so results stay traceable to the code that made them.
namespace sortlast::app {

const char* code_version();

} // namespace sortlast::app

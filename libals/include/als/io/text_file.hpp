#pragma once
// Whole-file output for the tools: the text lands complete or the call throws
// naming the file.

#include <string>

namespace als::io {

//! Writes text to path ("-": standard output); throws std::runtime_error
//! naming it when it cannot be opened or written completely.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace als::io

#include "common/lang/program_file.h"

#include <fstream>
#include <sstream>

namespace teleprog::lang {

Program load_program_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  ParseResult parsed = parse(text.str(), path);
  if (parsed.ok()) return std::move(parsed.program);
  std::string what;
  const std::size_t n = parsed.diagnostics.size();
  for (std::size_t i = 0; i < n && i < kMaxListedDiagnostics; ++i) {
    if (i > 0) what += "\n";
    what += format(parsed.diagnostics[i]);
  }
  if (n > kMaxListedDiagnostics) what += "\n" + path + ": " + std::to_string(n - kMaxListedDiagnostics) + " more errors";
  throw ProgramFileError(what, std::move(parsed.diagnostics));
}

}  // namespace teleprog::lang

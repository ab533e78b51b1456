#include "t3tune/deploy/c_code.hpp"

#include <filesystem>

#include "t3tune/core/atomic_file.hpp"

namespace t3tune {

bool IsCIdentifier(const std::string& s) {
  if (s.empty() || s.size() > 40 || s.compare(0, 2, "__") == 0) return false;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (!(alpha || (i > 0 && digit))) return false;
  }
  return true;
}

bool CCodeOptions::IsValid(std::string* why) const {
  if (IsCIdentifier(name)) return true;
  if (why != nullptr) {
    *why = "CCodeOptions::name = '" + name +
           "': must be a C identifier ([A-Za-z_][A-Za-z0-9_]*, at most 40 characters, not starting with __)";
  }
  return false;
}

std::string CCode::Source() const { return "#include \"" + HeaderFileName() + "\"\n" + implementation; }

std::string CCode::HeaderOnly() const {
  // The implementation comes after the header's own include guard, behind NAME_IMPLEMENTATION, once.
  return header + "\n#if defined(" + name + "_IMPLEMENTATION) && !defined(" + name + "_IMPLEMENTED)\n#define " +
         name + "_IMPLEMENTED\n" + implementation + "#endif /* " + name + "_IMPLEMENTATION */\n";
}

std::vector<std::string> WriteCCode(const std::string& dir, const CCode& code, bool header_only) {
  const std::filesystem::path d(dir);
  const std::string h = (d / code.HeaderFileName()).string();
  if (header_only) {
    WriteFileAtomic(h, code.HeaderOnly());
    return {h};
  }
  const std::string c = (d / code.SourceFileName()).string();
  WriteFileAtomic(h, code.header);
  WriteFileAtomic(c, code.Source());
  return {h, c};
}

}  // namespace t3tune

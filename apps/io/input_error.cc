#include "apps/io/input_error.h"

#include <sstream>


namespace quadsim {

void ThrowInputError(const std::string& file, const std::map<std::string, std::string>& overrides,
                     const std::string& key, const YAML::Node& node, const YAML::Node& parent,
                     const std::string& what) {
  std::ostringstream os;
  os << file;
  const std::string* set = nullptr;
  for (const auto& [path, text] : overrides) {
    if (key == path || key.rfind(path + ".", 0) == 0 || path.rfind(key + ".", 0) == 0) {
      set = &text;
      break;
    }
  }
  if (set != nullptr) {
    os << ": --set " << *set;
  } else {
    int line = -1;
    if (node.IsDefined() && node.Mark().line >= 0) {
      line = node.Mark().line;
    } else if (parent.IsDefined() && parent.Mark().line >= 0) {
      line = parent.Mark().line;
    }
    os << ":" << (line >= 0 ? line + 1 : 1);
  }
  os << ": key '" << key << "': " << what;
  throw InputError(os.str());
}

}  // namespace quadsim

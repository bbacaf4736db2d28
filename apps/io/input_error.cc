#include "apps/io/input_error.h"

#include <sstream>


namespace quadsim {

std::string EscapeControl(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  auto hex = [&out](unsigned char c) {
    static const char* kDigits = "0123456789abcdef";
    out += "\\x";
    out += kDigits[c >> 4];
    out += kDigits[c & 15];
  };
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) {
        hex(c);
      } else {
        out += static_cast<char>(c);
      }
      ++i;
      continue;
    }
    // A UTF-8 sequence: its length, and the smallest code point it may encode.
    std::size_t len = 0;
    unsigned cp = 0, min = 0;
    if ((c & 0xe0) == 0xc0) {
      len = 2, cp = c & 0x1f, min = 0x80;
    } else if ((c & 0xf0) == 0xe0) {
      len = 3, cp = c & 0x0f, min = 0x800;
    } else if ((c & 0xf8) == 0xf0) {
      len = 4, cp = c & 0x07, min = 0x10000;
    }
    bool ok = len > 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) {
      const unsigned char d = static_cast<unsigned char>(text[i + k]);
      ok = (d & 0xc0) == 0x80;
      cp = (cp << 6) | (d & 0x3f);
    }
    ok = ok && cp >= min && cp <= 0x10ffff && !(cp >= 0xd800 && cp <= 0xdfff);
    if (!ok) {
      hex(c);
      ++i;
    } else if (cp >= 0x80 && cp <= 0x9f) {  // C1 controls (e.g. U+009B, CSI)
      for (std::size_t k = 0; k < len; ++k) hex(static_cast<unsigned char>(text[i + k]));
      i += len;
    } else {
      out.append(text, i, len);
      i += len;
    }
  }
  return out;
}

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

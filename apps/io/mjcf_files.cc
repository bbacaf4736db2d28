#include "apps/io/mjcf_files.h"

#include <cctype>
#include <filesystem>
#include <set>
#include <vector>

#include "apps/io/input_reader.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxMjcfBytes = std::size_t{64} << 20;  // 64 MB per XML file
constexpr int kMaxIncludeDepth = 32;

// The value of attribute `name` in the tag text `tag` ("" if absent).
std::string Attribute(const std::string& tag, const std::string& name) {
  for (std::size_t at = tag.find(name); at != std::string::npos; at = tag.find(name, at + 1)) {
    const bool starts = at > 0 && (tag[at - 1] == ' ' || tag[at - 1] == '\t' ||
                                   tag[at - 1] == '\n' || tag[at - 1] == '\r');
    std::size_t i = at + name.size();
    while (i < tag.size() && (tag[i] == ' ' || tag[i] == '\t' || tag[i] == '\n')) ++i;
    if (!starts || i >= tag.size() || tag[i] != '=') continue;
    ++i;
    while (i < tag.size() && (tag[i] == ' ' || tag[i] == '\t' || tag[i] == '\n')) ++i;
    if (i >= tag.size() || (tag[i] != '"' && tag[i] != '\'')) continue;
    const char quote = tag[i];
    const std::size_t end = tag.find(quote, i + 1);
    if (end == std::string::npos) return "";
    return tag.substr(i + 1, end - i - 1);
  }
  return "";
}

struct Tag {
  std::string name;  // element name
  std::string text;  // the whole tag, "<name ... >"
};

// The start tags of an XML text, comments skipped.
std::vector<Tag> Tags(const std::string& xml) {
  std::vector<Tag> tags;
  std::size_t i = 0;
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      const std::size_t end = xml.find("-->", i + 4);
      if (end == std::string::npos) break;
      i = end + 3;
      continue;
    }
    const std::size_t end = xml.find('>', i);
    if (end == std::string::npos) break;
    std::size_t j = i + 1;
    while (j < end && (std::isalnum(static_cast<unsigned char>(xml[j])) || xml[j] == '_')) ++j;
    tags.push_back({xml.substr(i + 1, j - i - 1), xml.substr(i, end - i + 1)});
    i = end + 1;
  }
  return tags;
}

std::string Check(const fs::path& file, const fs::path& model_dir, int depth,
                  std::set<std::string>* seen) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return "file not found: " + file.string();
  if (!fs::is_regular_file(file, ec)) return "not a regular file: " + file.string();
  if (depth > kMaxIncludeDepth) return "includes nested deeper than " +
                                       std::to_string(kMaxIncludeDepth) + ": " + file.string();
  const std::string key = fs::weakly_canonical(file, ec).string();
  if (!seen->insert(key).second) return "";  // MuJoCo refuses repeated includes itself
  std::string xml;
  try {
    xml = ReadInputFile(file.string(), "model file", kMaxMjcfBytes);
  } catch (const InputError& e) {
    return e.what();
  }
  const std::vector<Tag> tags = Tags(xml);
  std::string meshdir, texturedir;
  for (const Tag& t : tags) {
    if (t.name != "compiler") continue;
    const std::string asset = Attribute(t.text, "assetdir");
    meshdir = Attribute(t.text, "meshdir");
    texturedir = Attribute(t.text, "texturedir");
    if (meshdir.empty()) meshdir = asset;
    if (texturedir.empty()) texturedir = asset;
  }
  for (const Tag& t : tags) {
    const std::string name = Attribute(t.text, "file");
    if (name.empty()) continue;
    const fs::path p(name);
    if (t.name == "include") {
      const fs::path inc = p.is_absolute() ? p : model_dir / p;
      const std::string err = Check(inc, model_dir, depth + 1, seen);
      if (!err.empty()) return "<include> in " + file.string() + ": " + err;
      continue;
    }
    std::vector<fs::path> candidates;
    if (p.is_absolute()) {
      candidates.push_back(p);
    } else {
      if (!meshdir.empty()) candidates.push_back(model_dir / meshdir / p);
      if (!texturedir.empty()) candidates.push_back(model_dir / texturedir / p);
      candidates.push_back(model_dir / p);
    }
    for (const fs::path& c : candidates) {
      if (fs::exists(c, ec) && !fs::is_regular_file(c, ec)) {
        return "<" + t.name + " file> in " + file.string() + ": not a regular file: " + c.string();
      }
    }
  }
  return "";
}

}  // namespace

std::string CheckMjcfFiles(const std::string& model_path) {
  std::set<std::string> seen;
  const fs::path file(model_path);
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  return Check(file, dir, 0, &seen);
}

}  // namespace quadsim

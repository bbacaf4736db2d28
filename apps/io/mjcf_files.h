// The files an MJCF model names (<include file>, and the mesh, texture, hfield and skin files
// its assets load), found with a light scan of the XML text: MuJoCo opens them while loading,
// and a named pipe among them would block mj_loadXML forever. quadsim checks them first.
#ifndef QUADSIM_APPS_MJCF_FILES_H_
#define QUADSIM_APPS_MJCF_FILES_H_

#include <string>

namespace quadsim {

// "" when `model_path` and every <include> it names (recursively) are regular files and every
// other file="..." that exists is a regular file; else the problem, naming the file.
std::string CheckMjcfFiles(const std::string& model_path);

}  // namespace quadsim

#endif  // QUADSIM_APPS_MJCF_FILES_H_

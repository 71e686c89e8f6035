// Properties of the source tree itself:
//  - The hardware-in-the-loop split holds in the code: no flight-software or common file
//    includes a plant header, no common file includes a flight-software header, and adcs_fsw
//    links adcs_common only (CMakeLists.txt). Flight software that could see the plant's
//    headers could use its truth. The split goes on through the node layer: no source of the
//    flight software's node and bridge libraries includes a plant header, directly or
//    through the project's headers, and the flight-software nodes' executables load no
//    library of the plant (ldd).
//  - The core knows no ROS, and each node file stays thin (NodeFilesAreThin).
//  - The repository stands alone: every document a file refers to exists in the tree, and
//    a reference to a section of docs/*.md names a heading that exists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const fs::path kRoot = ADCS_SOURCE_DIR;

std::string readFile(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Source, config, launch, script and doc files of the tree (not build output).
std::vector<fs::path> treeFiles() {
  std::vector<fs::path> out;
  const std::set<std::string> skip = {".git", "catkin_ws", "runs", "__pycache__"};
  // The catkin package directory is a farm of symlinks to the top-level entries.
  for (auto it =
           fs::recursive_directory_iterator(kRoot, fs::directory_options::follow_directory_symlink);
       it != fs::recursive_directory_iterator(); ++it) {
    if (it->is_directory() && skip.count(it->path().filename().string()) != 0) {
      it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file()) continue;
    const std::string ext = it->path().extension().string();
    if (ext == ".png" || ext == ".bag" || ext == ".pyc") continue;
    out.push_back(it->path());
  }
  return out;
}

std::vector<std::string> includesOf(const fs::path& p) {
  static const std::regex include(R"re(#include\s+"(cubesat_adcs/[^"]+)")re");
  std::vector<std::string> out;
  const std::string text = readFile(p);
  for (std::sregex_iterator m(text.begin(), text.end(), include), end; m != end; ++m) {
    out.push_back((*m)[1]);
  }
  return out;
}

void expectNoInclude(const std::vector<fs::path>& dirs, const std::string& forbidden) {
  int checked = 0;
  for (const fs::path& dir : dirs) {
    for (const auto& entry : fs::recursive_directory_iterator(kRoot / dir)) {
      if (!entry.is_regular_file()) continue;
      ++checked;
      for (const std::string& inc : includesOf(entry.path())) {
        EXPECT_EQ(inc.rfind(forbidden, 0), std::string::npos)
            << fs::relative(entry.path(), kRoot) << " includes " << inc;
      }
    }
  }
  EXPECT_GT(checked, 5) << "no files found under the checked directories";
}

TEST(Layering, FlightSoftwareIncludesNoPlantHeader) {
  expectNoInclude({"src/core/fsw", "include/cubesat_adcs/core/fsw"}, "cubesat_adcs/core/plant/");
  expectNoInclude({"src/core/fsw", "include/cubesat_adcs/core/fsw"}, "cubesat_adcs/core/mission/");
}

TEST(Layering, CommonIncludesNeitherSide) {
  for (const char* side :
       {"cubesat_adcs/core/plant/", "cubesat_adcs/core/fsw/", "cubesat_adcs/core/mission/"}) {
    expectNoInclude({"src/core/common", "include/cubesat_adcs/core/common"}, side);
  }
}

TEST(Layering, PlantIncludesNoFlightSoftwareHeader) {
  expectNoInclude({"src/core/plant", "include/cubesat_adcs/core/plant"}, "cubesat_adcs/core/fsw/");
}

/// Lines of a file.
long lineCount(const fs::path& p) {
  const std::string text = readFile(p);
  return static_cast<long>(std::count(text.begin(), text.end(), '\n'));
}

TEST(Layering, CoreKnowsNoRos) {
  // The core depends on Eigen and ERFA only: no ROS header, no generated message, nothing of
  // the bridge or the nodes.
  static const std::regex ros(R"re(#include\s+[<"](ros/|cubesat_adcs/[A-Z]|[a-z_]+_msgs/|tf2))re");
  int checked = 0;
  for (const char* dir : {"src/core", "include/cubesat_adcs/core"}) {
    for (const auto& entry : fs::recursive_directory_iterator(kRoot / dir)) {
      if (!entry.is_regular_file()) continue;
      ++checked;
      const std::string text = readFile(entry.path());
      EXPECT_FALSE(std::regex_search(text, ros))
          << fs::relative(entry.path(), kRoot) << " includes a ROS header";
    }
  }
  EXPECT_GT(checked, 40);
  expectNoInclude({"src/core", "include/cubesat_adcs/core"}, "cubesat_adcs/bridge/");
}

TEST(Layering, NodeFilesAreThin) {
  // A node file says only what is its own (inputs, one stage, outputs); what every node needs
  // is in node_base, conversions are in src/bridge, decisions are in the core. Each node file
  // stays under 220 lines, and the node layer (src/nodes) stays under 1,550 lines: it was
  // 2,306 before the conversions, the lockstep, the reports, the record plan and the
  // publisher table left it, 1,198 before the recorder joined the lockstep (its progress
  // input in the truth, subscribeFrom, the tf and diagnostics queues in the node base; the
  // bag's writing went to bridge/mission_bag, the configuration check to the bridge), 1,334
  // before the node base split into one per side (plant, flight software, ground).
  long total = 0;
  int nodes = 0;
  for (const auto& entry : fs::directory_iterator(kRoot / "src/nodes")) {
    const long n = lineCount(entry.path());
    total += n;
    const std::string name = entry.path().filename().string();
    if (name.size() > 9 && name.compare(name.size() - 9, 9, "_node.cpp") == 0) {
      ++nodes;
      EXPECT_LT(n, 220) << name;
    }
  }
  EXPECT_EQ(nodes, 8);
  EXPECT_LT(total, 1550);
}

TEST(Layering, FlightSoftwareLibraryLinksCommonOnly) {
  const std::string cmake = readFile(kRoot / "CMakeLists.txt");
  const std::regex link(R"re(target_link_libraries\(adcs_fsw([^)]*)\))re");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(cmake, m, link)) << "no target_link_libraries(adcs_fsw ...)";
  std::istringstream words(m[1].str());
  std::string w;
  while (words >> w) {
    if (w == "PUBLIC" || w == "PRIVATE" || w == "INTERFACE") continue;
    EXPECT_EQ(w, "adcs_common") << "adcs_fsw links " << w;
  }
}

TEST(Layering, GraphPlumbingIsRosFreeAndSideFree) {
  for (const char* other : {"cubesat_adcs/core/plant/", "cubesat_adcs/core/fsw/",
                            "cubesat_adcs/core/mission/", "cubesat_adcs/bridge/"}) {
    expectNoInclude({"src/graph", "include/cubesat_adcs/graph"}, other);
  }
  static const std::regex ros(R"re(#include\s+[<"](ros/|cubesat_adcs/[A-Z]|[a-z_]+_msgs/|tf2))re");
  for (const char* dir : {"src/graph", "include/cubesat_adcs/graph"}) {
    for (const auto& entry : fs::recursive_directory_iterator(kRoot / dir)) {
      EXPECT_FALSE(std::regex_search(readFile(entry.path()), ros))
          << fs::relative(entry.path(), kRoot) << " includes a ROS header";
    }
  }
}

/// The sources of add_library(`target` ...) in CMakeLists.txt.
std::vector<fs::path> librarySources(const std::string& target) {
  const std::string cmake = readFile(kRoot / "CMakeLists.txt");
  std::smatch m;
  EXPECT_TRUE(std::regex_search(cmake, m, std::regex("add_library\\(" + target + "\\s([^)]*)\\)")))
      << "no add_library(" << target << " ...) in CMakeLists.txt";
  std::vector<fs::path> out;
  std::istringstream words(m.empty() ? "" : m[1].str());
  for (std::string w; words >> w;) out.emplace_back(w);
  return out;
}

/// The project header a quoted include of `from` names: cubesat_adcs/... in include/, else
/// next to `from` (the node headers); empty for a generated message or a system header.
fs::path resolveInclude(const fs::path& from, const std::string& name) {
  if (name.rfind("cubesat_adcs/", 0) == 0) {
    const fs::path p = fs::path("include") / name;
    return fs::exists(kRoot / p) ? p : fs::path();  // cubesat_adcs/<Msg>.h is generated
  }
  const fs::path p = from.parent_path() / name;
  return fs::exists(kRoot / p) ? p : fs::path();
}

/// Every project file `root` includes, directly or through project headers, each with the
/// chain of includes that reaches it ("a.h -> b.h").
std::map<fs::path, std::string> includeClosure(const fs::path& root) {
  static const std::regex include(R"re(#include\s+"([^"]+)")re");
  std::map<fs::path, std::string> seen;
  std::vector<fs::path> todo = {root};
  seen[root] = root.string();
  while (!todo.empty()) {
    const fs::path f = todo.back();
    todo.pop_back();
    const std::string text = readFile(kRoot / f);
    for (std::sregex_iterator m(text.begin(), text.end(), include), end; m != end; ++m) {
      const fs::path inc = resolveInclude(f, (*m)[1]);
      if (inc.empty() || seen.count(inc) != 0) continue;
      seen[inc] = seen[f] + " -> " + inc.string();
      todo.push_back(inc);
    }
  }
  return seen;
}

/// True for a file of the plant's side: its core, the mission layer over both sides, its
/// bridge and node headers, and ground support's (which sees the plant).
bool plantFile(const fs::path& p) {
  const std::string s = p.generic_string();
  for (const char* prefix :
       {"include/cubesat_adcs/core/plant/", "include/cubesat_adcs/core/mission/",
        "include/cubesat_adcs/bridge/plant/", "include/cubesat_adcs/bridge/ground/",
        "src/core/plant/", "src/core/mission/", "src/bridge/plant/", "src/bridge/ground/"}) {
    if (s.rfind(prefix, 0) == 0) return true;
  }
  for (const char* file :
       {"src/nodes/plant_node_base.h", "src/nodes/ground_node_base.h", "src/nodes/pace_thread.h",
        "include/cubesat_adcs/bridge/mission_bag.h", "include/cubesat_adcs/bridge/record_plan.h"}) {
    if (s == file) return true;
  }
  return false;
}

TEST(Layering, FlightSoftwareNodesIncludeNoPlantHeader) {
  // Every source of the libraries a flight-software node's executable links (its node
  // library, the common node base, the bridge's flight-software and common parts), with the
  // headers they include, transitively.
  int checked = 0;
  for (const char* target :
       {"adcs_nodes_fsw", "adcs_nodes_common", "adcs_bridge_fsw", "adcs_bridge_common"}) {
    for (const fs::path& source : librarySources(target)) {
      ++checked;
      for (const auto& [file, chain] : includeClosure(source)) {
        EXPECT_FALSE(plantFile(file)) << target << ": " << chain << " (a plant header)";
      }
    }
  }
  EXPECT_GT(checked, 7) << "the flight software's node and bridge libraries have no sources";
  // The main of every node executable, with the flight-software nodes among them.
  for (const auto& [file, chain] : includeClosure("src/nodes/graph_main.cpp")) {
    EXPECT_FALSE(plantFile(file)) << chain << " (a plant header)";
  }
}

/// The shared libraries of the project that `executable` loads (ldd: the whole closure).
std::vector<std::string> projectLibraries(const fs::path& executable) {
  std::vector<std::string> out;
  FILE* pipe = popen(("ldd '" + executable.string() + "' 2>&1").c_str(), "r");
  if (pipe == nullptr) return out;
  static const std::regex lib(R"re((libadcs_\w+)\.so)re");
  char line[4096];
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    std::smatch m;
    const std::string l = line;
    if (std::regex_search(l, m, lib)) out.push_back(m[1]);
  }
  pclose(pipe);
  return out;
}

TEST(Layering, FlightSoftwareExecutablesLinkNothingOfThePlant) {
  const std::set<std::string> plant = {"libadcs_plant",        "libadcs_mission",
                                       "libadcs_bridge_plant", "libadcs_bridge_ground",
                                       "libadcs_nodes_plant",  "libadcs_nodes_ground"};
  for (const char* node : {"estimator_node", "mode_manager_node", "allocator_node"}) {
    const fs::path exe = fs::path(ADCS_TOOLS_DIR) / node;
    ASSERT_TRUE(fs::exists(exe)) << exe << " not built";
    const std::vector<std::string> libs = projectLibraries(exe);
    EXPECT_NE(std::find(libs.begin(), libs.end(), "libadcs_nodes_fsw"), libs.end())
        << node << " does not load libadcs_nodes_fsw (ldd found " << libs.size() << " of ours)";
    for (const std::string& l : libs) {
      EXPECT_EQ(plant.count(l), 0u) << node << " links " << l << ", a library of the plant";
    }
  }
}

TEST(Repository, EveryReferencedDocumentExists) {
  // Documents outside the tree that earlier versions referred to must not come back.
  const std::regex outside(R"re(\.\./shared|DECISIONS|ARCHITECTURE\.md|reference-report)re");
  const std::regex doc(R"re((docs/[A-Za-z0-9_./-]+\.(md|dot|png)))re");
  const std::regex section(R"re(docs/([a-z_]+)\.md[\s/#]*"([^"]+)")re");
  int references = 0;
  for (const fs::path& p : treeFiles()) {
    if (p.filename() == "test_repository.cpp") continue;
    const std::string text = readFile(p);
    const std::string where = fs::relative(p, kRoot).string();
    std::smatch m;
    if (std::regex_search(text, m, outside)) {
      ADD_FAILURE() << where << " refers to a document outside the repository: " << m[0];
    }
    for (std::sregex_iterator it(text.begin(), text.end(), doc), end; it != end; ++it) {
      ++references;
      EXPECT_TRUE(fs::exists(kRoot / (*it)[1].str())) << where << " refers to " << (*it)[1];
    }
    for (std::sregex_iterator it(text.begin(), text.end(), section), end; it != end; ++it) {
      const fs::path target = kRoot / "docs" / ((*it)[1].str() + ".md");
      if (!fs::exists(target)) continue;  // reported above
      // The section name may continue on the next comment line ("... \n// rest").
      std::string name =
          std::regex_replace((*it)[2].str(), std::regex(R"(\s*\n\s*(///|//|#)\s*)"), " ");
      // A section or a subsection ("## " or "### ").
      const std::string doc_text = readFile(target);
      EXPECT_TRUE(doc_text.find("\n## " + name + "\n") != std::string::npos ||
                  doc_text.find("\n### " + name + "\n") != std::string::npos)
          << where << " refers to section \"" << name << "\" of docs/" << (*it)[1]
          << ".md, which has no such heading";
    }
  }
  EXPECT_GT(references, 20);
}

}  // namespace

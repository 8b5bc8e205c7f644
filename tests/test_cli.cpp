// End-to-end: the zomefab binary on real and broken input, as a user runs it.
#include <gtest/gtest.h>

#include <functional>
#include <sys/wait.h>

#include <array>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include <unistd.h>

#include "zomefab/zome.hpp"
#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "zomefab/mesh.hpp"
#include "zomefab/printer.hpp"
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int code;
  std::string out;  // stdout and stderr together
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(ZOMEFAB_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("zomefab-cli-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const std::string kMeshes = ZOMEFAB_SHARED_DIR "/meshes/";
const std::string kSpot = ZOMEFAB_SOURCE_DIR "/data/spot.obj";

}  // namespace

TEST(Cli, FrameThenValidateOnTheBundledModel) {
  const fs::path d = temp_dir("spot");
  const std::string before = slurp(kSpot);
  const CliRun r = run("frame " + kSpot + " --height 400 -o " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("balls"), std::string::npos);
  for (const char* f : {"frame.vZome", "frame.vef", "frame.json", "bom.csv", "bom.json", "preview.ply", "model.stl", "report.json"})
    EXPECT_TRUE(fs::is_regular_file(d / "out" / f)) << f;
  const CliRun v = run("validate " + (d / "out").string());
  EXPECT_EQ(v.code, 0) << v.out;
  EXPECT_TRUE(slurp(kSpot) == before) << "the input was modified";

  // Same input, same options: byte-identical frame.
  const CliRun r2 = run("frame " + kSpot + " --height 400 --quiet -o " + (d / "again").string());
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_TRUE(r2.out.empty()) << r2.out;
  EXPECT_TRUE(slurp(d / "out" / "frame.json") == slurp(d / "again" / "frame.json")) << "same input, same seed, other frame";
  EXPECT_TRUE(slurp(d / "out" / "frame.vZome") == slurp(d / "again" / "frame.vZome"));

  // An existing folder is not replaced without --force, and is left as it was.
  const CliRun r3 = run("frame " + kSpot + " --height 300 -o " + (d / "out").string());
  EXPECT_EQ(r3.code, 2);
  EXPECT_NE(r3.out.find("--force"), std::string::npos);
  EXPECT_TRUE(slurp(d / "out" / "frame.json") == slurp(d / "again" / "frame.json")) << "the existing folder was changed";
  fs::remove_all(d);
}

TEST(Cli, BuildWritesPiecesThatValidate) {
  const fs::path d = temp_dir("build");
  const std::string before = slurp(kSpot);
  const CliRun r = run("build " + kSpot + " --height 250 --printer ultimaker3 -o " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("pieces:"), std::string::npos) << r.out;
  for (const char* f : {"frame.json", "pieces.json", "assembled.3mf", "report.json"}) EXPECT_TRUE(fs::is_regular_file(d / "out" / f)) << f;
  int stls = 0;
  for (const auto& e : fs::directory_iterator(d / "out" / "pieces")) stls += e.path().extension() == ".stl";
  EXPECT_GE(stls, 2);
  const CliRun v = run("validate " + (d / "out").string());
  EXPECT_EQ(v.code, 0) << v.out;
  EXPECT_TRUE(slurp(kSpot) == before) << "the input was modified";
  // The seams' figures: smoothed seams (spot's coarse triangles refined) stay close to 1.
  const auto report = nlohmann::json::parse(slurp((d / "out" / "report.json").string()));
  const auto& seams = report["build"]["seam_tortuosity"];
  EXPECT_GE(seams["median"].get<double>(), 1.0 - 1e-9);
  EXPECT_GE(seams["max"].get<double>(), seams["median"].get<double>());
  // Measured 1.09 before the partition split patches no single push puts on; with those splits
  // (shorter seams between smaller pieces) 1.28 at 250 mm.
  EXPECT_LT(seams["max"].get<double>(), 1.35);
  EXPECT_GT(report["build"]["seam_surface"]["triangles"].get<int>(), 5856);
  EXPECT_LE(report["build"]["seam_surface"]["largest_deviation_mm"].get<double>(), 0.05);
  // Pegs and the assembly: every peg parallel to its piece's direction, in a hole of its colour,
  // every piece in the order or declared unplaced, and assembly.md names every piece.
  const auto assembly = nlohmann::json::parse(slurp((d / "out" / "assembly.json").string()));
  EXPECT_EQ(assembly["format"], "zomefab-assembly");
  int pegs = 0;
  for (const auto& p : assembly["pieces"]) {
    for (const auto& g : p["pegs"]) {
      ++pegs;
      const zomefab::Hole& h = zomefab::hole(g["hole"].get<int>());
      EXPECT_EQ(g["color"].get<std::string>(), zomefab::color_name(h.color));
      EXPECT_EQ(g["hole"].get<int>(), p["direction_hole"].get<int>());
    }
  }
  EXPECT_GE(pegs, static_cast<int>(assembly["pieces"].size()));  // most pieces hold by two or more
  EXPECT_EQ(assembly["order"].size() + assembly["unplaced"].size(), assembly["pieces"].size());
  // The unplaced pieces again, in the steps they go on in after the order, each once.
  {
    std::multiset<std::string> stepped, unplaced;
    for (const auto& st : assembly["unplaced_steps"])
      for (const auto& n : st) stepped.insert(n.get<std::string>());
    for (const auto& n : assembly["unplaced"]) unplaced.insert(n.get<std::string>());
    EXPECT_EQ(stepped, unplaced);
  }
  EXPECT_EQ(report["build"]["connectors"]["pegs"].get<int>(), pegs);
  // Fabrication: plates holding every piece once (validate checked them) and estimates from the
  // real PrusaSlicer for the pieces, the solid print and the 20 % one, every slice done.
  {
    const auto estimates = nlohmann::json::parse(slurp((d / "out" / "estimates.json").string()));
    EXPECT_TRUE(estimates["complete"].get<bool>()) << estimates["errors"].dump();
    EXPECT_EQ(estimates["zomefab"]["pieces"].size(), assembly["pieces"].size());
    const double ours = estimates["zomefab"]["filament_g"].get<double>(), solid = estimates["solid"]["filament_g"].get<double>(),
                 sparse = estimates["infill20"]["filament_g"].get<double>();
    EXPECT_GT(ours, 0);
    EXPECT_LT(ours, solid);
    EXPECT_LT(sparse, solid);
    EXPECT_GT(estimates["solid"]["hours"].get<double>(), estimates["infill20"]["hours"].get<double>());
    // The baseline's parts are the whole model: their volumes sum to model.stl's.
    const auto& cut = estimates["solid"]["cut"];
    EXPECT_NEAR(cut["parts_volume_mm3"].get<double>(), cut["model_volume_mm3"].get<double>(), 1e-6 * cut["model_volume_mm3"].get<double>());
    const auto plates = nlohmann::json::parse(slurp((d / "out" / "plates.json").string()));
    ASSERT_GE(plates["plates"].size(), 1u);
    EXPECT_EQ(estimates["plates"].size(), plates["plates"].size());
    for (const auto& p : estimates["plates"]) EXPECT_GT(p["hours"].get<double>(), 0) << p.dump();
    EXPECT_NE(r.out.find("saved against solid"), std::string::npos) << r.out;
    // Where the stage's time went: every kind of slice ran and took time.
    const auto fab = nlohmann::json::parse(slurp((d / "out" / "report.json").string()))["fabrication"];
    for (const char* kind : {"pieces", "solid", "infill20", "plates"}) EXPECT_GT(fab["slice_task_s"][kind].get<double>(), 0) << kind;
  }
  // Neighbours: spot is one part, so every piece has some, each other piece's, both ways.
  {
    std::map<std::string, std::set<std::string>> nb;
    for (const auto& p : assembly["pieces"])
      for (const auto& n : p["neighbours"]) nb[p["name"].get<std::string>()].insert(n.get<std::string>());
    EXPECT_EQ(nb.size(), assembly["pieces"].size());
    for (const auto& [name, set] : nb) {
      EXPECT_FALSE(set.count(name)) << name;
      for (const std::string& m : set) EXPECT_TRUE(nb[m].count(name)) << m << " does not list " << name;
    }
  }
  const std::string md = slurp((d / "out" / "assembly.md").string());
  EXPECT_EQ(md.find("glue it to its neighbours."), std::string::npos) << "a glued piece's neighbours are named";
  for (const auto& p : assembly["pieces"]) {
    const std::string name = p["name"].get<std::string>();
    EXPECT_NE(md.find(name), std::string::npos);
    // Its picture, shown in assembly.md.
    EXPECT_NE(md.find("(views/" + name + ".svg)"), std::string::npos);
    EXPECT_NE(slurp((d / "out" / "views" / (name + ".svg")).string()).find("<svg"), std::string::npos);
  }
  // The order search places most of spot's pieces at 250 mm (measured 18 of 18 after joining two
  // interlocked pairs, 17 of 20 without; 3 before it ran on exact sweeps), glued pieces
  // included; the rest are declared.
  EXPECT_GE(assembly["order"].size() * 4, assembly["pieces"].size() * 3);
  EXPECT_EQ(assembly["complete"].get<bool>(), assembly["unplaced"].empty());
  // The order is checked, not assumed: reversed, pieces run into each other and validate says so.
  ASSERT_GT(report["build"]["connectors"]["blocking_pairs"].get<int>(), 0);
  {
    auto reversed = assembly;
    std::reverse(reversed["order"].begin(), reversed["order"].end());
    fs::copy(d / "out", d / "reversed", fs::copy_options::recursive);
    std::ofstream(d / "reversed" / "assembly.json") << reversed.dump(1);
    const CliRun bad = run("validate " + (d / "reversed").string());
    EXPECT_EQ(bad.code, 1) << bad.out;
    EXPECT_NE(bad.out.find("on its way in"), std::string::npos) << bad.out;
  }
  // The plates are checked against the pieces' STLs as read (the validator reads each STL once):
  // two STLs swapped, each plate's object is no longer its piece's solid.
  {
    const auto pieces_json = nlohmann::json::parse(slurp((d / "out" / "pieces.json").string()));
    ASSERT_GE(pieces_json["pieces"].size(), 2u);
    const std::string a = pieces_json["pieces"][0]["file"], b = pieces_json["pieces"][1]["file"];
    fs::copy(d / "out", d / "swapped", fs::copy_options::recursive);
    fs::rename(d / "swapped" / a, d / "swapped" / "tmp.stl");
    fs::rename(d / "swapped" / b, d / "swapped" / a);
    fs::rename(d / "swapped" / "tmp.stl", d / "swapped" / b);
    const CliRun bad = run("validate " + (d / "swapped").string());
    EXPECT_EQ(bad.code, 1) << bad.out;
    for (const std::string name : {pieces_json["pieces"][0]["name"], pieces_json["pieces"][1]["name"]})
      EXPECT_NE(bad.out.find(name + " is not the piece's solid"), std::string::npos) << bad.out;
  }
  // Same input, options and seed: the same files, byte for byte (the 3MF and the views
  // included: both differed before lib3mf's UUIDs were numbered and the pieces' vertices
  // renumbered by their triangles). report.json and frame-report.json hold timings.
  {
    const CliRun again = run("build " + kSpot + " --height 250 --printer ultimaker3 -q -o " + (d / "again").string());
    ASSERT_EQ(again.code, 0) << again.out;
    int compared = 0;
    const auto timed = [](const fs::path& p) { return p.filename() == "report.json" || p.filename() == "frame-report.json"; };
    // PrusaSlicer's own figures repeat only to about 0.2 % (measured: a piece's 2.050 h against
    // 2.046 h; its slicing is multi-threaded): the files holding them are compared number by
    // number within 1 %, and the page that prints them only for being there.
    const auto sliced = [](const fs::path& p) { return p.filename() == "estimates.json" || p.filename() == "plates.json"; };
    std::function<void(const nlohmann::json&, const nlohmann::json&, const std::string&)> close;
    close = [&](const nlohmann::json& a, const nlohmann::json& b, const std::string& where) {
      if (a.is_number() && b.is_number()) {
        EXPECT_NEAR(a.get<double>(), b.get<double>(), 1e-2 * std::max(1.0, std::abs(a.get<double>()))) << where;
      } else if (a.is_structured() && b.is_structured() && a.size() == b.size() && a.type() == b.type()) {
        if (a.is_object()) {
          for (auto it = a.begin(); it != a.end(); ++it) close(it.value(), b.contains(it.key()) ? b[it.key()] : nlohmann::json(), where + "." + it.key());
        } else {
          for (std::size_t i = 0; i < a.size(); ++i) close(a[i], b[i], where + "[" + std::to_string(i) + "]");
        }
      } else {
        EXPECT_EQ(a, b) << where;
      }
    };
    for (const auto& e : fs::recursive_directory_iterator(d / "out")) {
      if (!e.is_regular_file() || timed(e.path())) continue;
      const fs::path rel = fs::relative(e.path(), d / "out");
      ASSERT_TRUE(fs::is_regular_file(d / "again" / rel)) << rel;
      if (sliced(rel)) close(nlohmann::json::parse(slurp(e.path())), nlohmann::json::parse(slurp(d / "again" / rel)), rel.string());
      else if (rel != "report.html")
        EXPECT_TRUE(slurp(e.path()) == slurp(d / "again" / rel)) << rel << " differs between two identical builds";
      ++compared;
    }
    int files = 0;
    for (const auto& e : fs::recursive_directory_iterator(d / "again")) files += e.is_regular_file() && !timed(e.path());
    EXPECT_EQ(files, compared);
    EXPECT_GT(compared, 10);
  }
  // The estimates again with other settings: less infill, less filament; the folder still valid.
  {
    const auto before_e = nlohmann::json::parse(slurp((d / "again" / "estimates.json").string()));
    const CliRun e = run("estimate " + (d / "again").string() + " --infill 5 -q");
    ASSERT_EQ(e.code, 0) << e.out;
    const auto after_e = nlohmann::json::parse(slurp((d / "again" / "estimates.json").string()));
    EXPECT_DOUBLE_EQ(after_e["zomefab"]["infill"].get<double>(), 0.05);
    EXPECT_LT(after_e["zomefab"]["filament_g"].get<double>(), before_e["zomefab"]["filament_g"].get<double>());
    EXPECT_DOUBLE_EQ(after_e["solid"]["filament_g"].get<double>(), before_e["solid"]["filament_g"].get<double>());
    EXPECT_EQ(run("validate -q " + (d / "again").string()).code, 0);
    // No slicer: a warning, and everything else written.
    const CliRun none = run("estimate " + (d / "again").string() + " --slicer zomefab-no-such-slicer");
    EXPECT_EQ(none.code, 0) << none.out;
    EXPECT_NE(none.out.find("was not found"), std::string::npos) << none.out;
    EXPECT_FALSE(fs::exists(d / "again" / "estimates.json"));
    EXPECT_TRUE(fs::exists(d / "again" / "plates.json"));
    EXPECT_TRUE(fs::exists(d / "again" / "pieces.json"));
    // A slicer path that is not there: refused before any work.
    EXPECT_EQ(run("estimate " + (d / "again").string() + " --slicer /nonexistent/prusa-slicer").code, 2);
    EXPECT_EQ(run("estimate " + (d / "nothing-here").string()).code, 2);
  }
  // A printer nothing fits: a clear message, no folder.
  const CliRun small = run("build " + kSpot + " --height 250 --printer custom:8x8x8 -q -o " + (d / "small").string());
  EXPECT_NE(small.code, 0);
  EXPECT_FALSE(fs::exists(d / "small"));
  EXPECT_FALSE(small.out.empty());
  fs::remove_all(d);
}

TEST(Cli, ValidateRejectsATamperedFolder) {
  const fs::path d = temp_dir("tamper");
  ASSERT_EQ(run("frame " + kSpot + " --height 400 -q -o " + (d / "out").string()).code, 0);
  {
    std::ofstream bom(d / "out" / "bom.csv", std::ios::app);
    bom << "B2,blue,2,5,4.9,24.5,121.1\n";
  }
  const CliRun v = run("validate " + (d / "out").string());
  EXPECT_EQ(v.code, 1) << v.out;
  EXPECT_NE(v.out.find("bom.csv does not match"), std::string::npos) << v.out;
  const CliRun missing = run("validate " + (d / "nothing").string());
  EXPECT_EQ(missing.code, 2);
  fs::remove_all(d);
}

TEST(Cli, BrokenSharedModelsAreRefusedClearlyWithRepairNone) {
  const fs::path d = temp_dir("broken");
  struct Case {
    std::string file, expect;
  };
  for (const Case& c : {Case{"cow.obj", "non-manifold"}, Case{"stanford-bunny_original.obj", "open"},
                        Case{"teapot_newell.obj", "open"}}) {
    const CliRun r = run("frame " + kMeshes + c.file + " --height 400 --repair none -o " + (d / c.file).string());
    EXPECT_EQ(r.code, 2) << c.file << ": " << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.file << ": " << r.out;
    EXPECT_FALSE(fs::exists(d / c.file)) << "a refused run left an output folder";
    const CliRun info = run("info " + kMeshes + c.file);
    EXPECT_EQ(info.code, 2) << info.out;
    EXPECT_NE(info.out.find("usable: no"), std::string::npos) << info.out;
  }
  fs::remove_all(d);
}

TEST(Cli, BadInputGetsAOneLineReason) {
  const fs::path d = temp_dir("bad");
  { std::ofstream(d / "empty.obj"); }
  {
    std::ofstream g(d / "garbage.stl", std::ios::binary);
    for (int i = 0; i < 1000; ++i) g.put(static_cast<char>((i * 7919) % 251));
  }
  {
    std::ofstream n(d / "nan.obj");
    n << "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
  }
  {
    std::ofstream flat(d / "flat.obj");
    flat << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 2\n";
  }
  {
    // The unit cube with corner (1, 1, 1) pushed through its bottom: the repair cannot fix it.
    std::ofstream pierced(d / "pierced.obj");
    pierced << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 0.6 0.7 -0.5\n"
               "f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n";
  }
  // --repair none: auto would wrap flat.obj and pierced.obj (test_repair.cpp, test_mesh.cpp).
  for (const std::string f : {"missing.obj", "empty.obj", "garbage.stl", "nan.obj", "flat.obj", "pierced.obj"}) {
    const CliRun r = run("frame " + (d / f).string() + " --height 400 --repair none -o " + (d / ("out-" + f)).string());
    EXPECT_EQ(r.code, 2) << f << ": " << r.out;
    EXPECT_EQ(r.out.rfind("zomefab: ", 0), 0u) << f << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << f << ": " << r.out;
    EXPECT_FALSE(fs::exists(d / ("out-" + f)));
  }
  const CliRun pierced = run("frame " + (d / "pierced.obj").string() + " --height 400 --repair none -o " + (d / "x").string());
  EXPECT_NE(pierced.out.find("pierced.obj: self-intersections: 3 triangle pairs"), std::string::npos) << pierced.out;
  EXPECT_EQ(run("frame " + kSpot + " -o " + (d / "x").string()).code, 2);                // no size
  EXPECT_EQ(run("frame " + kSpot + " --height -5 -o " + (d / "x").string()).code, 2);    // negative
  EXPECT_EQ(run("frame " + kSpot + " --height 400 --cube R1 -o " + (d / "x").string()).code, 2);
  EXPECT_EQ(run("nonsense").code, 2);
  // Values the issue found slipping through: each refused with a one-line reason, nothing written.
  { std::ofstream(d / "inv.csv") << "part,count\nball,12abc\n"; }
  for (const std::string& bad : std::vector<std::string>{"--t-end 0", "--t-init 0", "--t-end -1", "--weights 1,2,3,4,5", "--weights 1,2,3", "--weights 1,nan,1,1",
                                "--inventory " + (d / "inv.csv").string()}) {
    const CliRun r = run("frame " + kSpot + " --height 400 -q " + bad + " -o " + (d / "x").string());
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
    EXPECT_EQ(r.out.rfind("zomefab: ", 0), 0u) << bad << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << bad << ": " << r.out;
    EXPECT_FALSE(fs::exists(d / "x")) << bad;
  }
  fs::remove_all(d);
}

TEST(Cli, AnInterruptedBuildLeavesTheOldFolderAndNoPartialOne) {
  // SIGINT while the staged folder is being written or validated (`build --force` over an
  // existing folder): the process ends by the signal, no staging folder stays, the old folder is
  // untouched.
  const fs::path d = temp_dir("interrupt");
  fs::create_directories(d / "out");
  { std::ofstream(d / "out" / "mine.txt") << "keep me"; }
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string out = (d / "out").string();
    ::freopen("/dev/null", "w", stdout);
    // Under nohup (or a shell's background job) SIGINT is ignored and exec keeps it so; the build
    // then rightly keeps ignoring it (output_folder.cpp) and this test would see it finish.
    ::signal(SIGINT, SIG_DFL);
    ::execl(ZOMEFAB_BINARY, ZOMEFAB_BINARY, "build", kSpot.c_str(), "--height", "250", "--force", "-q", "-o", out.c_str(), nullptr);
    ::_exit(127);
  }
  const fs::path staging = d / (".out.partial-" + std::to_string(child));
  bool seen = false;
  int status = 0;
  for (int k = 0; k < 600 * 200 && !seen; ++k) {  // up to 10 minutes
    if (::waitpid(child, &status, WNOHANG) == child) break;
    seen = fs::exists(staging);
    if (!seen) ::usleep(5000);
  }
  ASSERT_TRUE(seen) << "the build ended before its staging folder appeared";
  ::usleep(20000);
  ::kill(child, SIGINT);
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << status;
  EXPECT_FALSE(fs::exists(staging));
  for (const auto& e : fs::directory_iterator(d)) EXPECT_EQ(e.path().filename().string().find(".out."), std::string::npos) << e.path();
  EXPECT_EQ(slurp(d / "out" / "mine.txt"), "keep me");
  fs::remove_all(d);
}

TEST(Cli, AModelTooBigForTheMemoryIsRefusedBeforeAnyWork) {
  // Spot at 400 mm: about 1.4e7 band voxels of 0.5 mm (1.4 GB at 100 bytes each); with 500 MB
  // the cut cannot hold it, so build refuses at once with the voxel that fits, and no folder.
  // That is for a voxel size given; by default (voxel 0) the cut would coarsen to fit (not run
  // here: a whole build), unless the rest of the build (1,000 bytes a mm² of surface, 0.32 GB
  // here) does not fit whatever the voxel: 100 MB.
  const fs::path d = temp_dir("memory");
  const CliRun r = run("build " + kSpot + " --height 400 --voxel 0.5 --max-memory 500 -o " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("use --voxel"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--max-memory"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out"));
  const CliRun none = run("build " + kSpot + " --height 400 --max-memory 100 -o " + (d / "out").string());
  EXPECT_EQ(none.code, 2) << none.out;
  EXPECT_NE(none.out.find("whatever the voxel"), std::string::npos) << none.out;
  EXPECT_NE(none.out.find("a smaller size or more memory"), std::string::npos) << none.out;
  EXPECT_FALSE(fs::exists(d / "out"));
  // 450 MB: the surface's 0.32 GB fits, and leaves 1.3e6 band voxels, fewer than the 1.6e6 of the
  // coarsest voxel (1.25 mm, half the shell).
  const CliRun coarsest = run("build " + kSpot + " --height 400 --max-memory 450 -o " + (d / "out").string());
  EXPECT_EQ(coarsest.code, 2) << coarsest.out;
  EXPECT_NE(coarsest.out.find("not even 1.25 mm voxels"), std::string::npos) << coarsest.out;
  EXPECT_FALSE(fs::exists(d / "out"));
  fs::remove_all(d);
}

TEST(Cli, EachSeparatePartOfTheModelGetsItsOwnFrame) {
  // Two spots side by side, 0.28 of a spot's width apart (two figures on one file): the paper's
  // one connected frame filled one and left the other's pieces without a peg. Each gets a frame.
  const fs::path d = temp_dir("two-parts");
  std::ifstream in(kSpot);
  std::vector<std::string> verts, faces;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) == 0) verts.push_back(line);
    if (line.rfind("f ", 0) == 0) faces.push_back(line);
  }
  ASSERT_EQ(verts.size(), 2930u);
  {
    std::ofstream out(d / "two.obj");
    for (double dx : {0.0, 1.226})  // spot is 0.943 wide
      for (const std::string& v : verts) {
        std::istringstream is(v.substr(2));
        double x = 0, y = 0, z = 0;
        is >> x >> y >> z;
        out << "v " << x + dx << ' ' << y << ' ' << z << '\n';
      }
    for (std::size_t copy = 0; copy < 2; ++copy)
      for (const std::string& f : faces) {
        std::istringstream is(f.substr(2));
        out << 'f';
        for (std::string w; is >> w;) out << ' ' << std::stoi(w.substr(0, w.find('/'))) + static_cast<int>(copy * verts.size());
        out << '\n';
      }
  }
  const CliRun r = run("frame " + (d / "two.obj").string() + " --height 300 -q -o " + (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream rep(d / "out" / "frame-report.json");
  const auto report = nlohmann::json::parse(rep);
  const auto& placement = report["placement"];
  EXPECT_EQ(placement["model_parts"].get<int>(), 2) << placement.dump();
  EXPECT_EQ(placement["frame_pieces"].get<int>(), 2) << placement.dump();
  const CliRun v = run("validate " + (d / "out").string() + " -q");
  EXPECT_EQ(v.code, 0) << v.out;
  fs::remove_all(d);
}

TEST(Cli, TooSmallSaysTheSmallestSizeThatWorks) {
  const fs::path d = temp_dir("small");
  const CliRun r = run("frame " + kSpot + " --height 80 -o " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("smallest height"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out"));
  fs::remove_all(d);
}

TEST(Cli, InfoReportsTheMesh) {
  const CliRun r = run("info " + kMeshes + "horse.ply");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("triangles: 96966"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("inward"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("self-intersections: 4 triangle pairs (e.g. triangles 70670 and 70686 at ("), std::string::npos) << r.out;
  const CliRun clean = run("info " + kSpot);
  EXPECT_EQ(clean.code, 0) << clean.out;
  EXPECT_NE(clean.out.find("self-intersections: none\n"), std::string::npos) << clean.out;
}

TEST(Cli, CouponWritesOneStlAndItsLayout) {
  const fs::path d = temp_dir("coupon");
  const CliRun r = run("coupon --quiet -o " + (d / "c").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(r.out.empty()) << r.out;
  ASSERT_TRUE(fs::is_regular_file(d / "c" / "coupon.stl"));
  const auto layout = nlohmann::json::parse(slurp(d / "c" / "coupon.json"));
  ASSERT_EQ(layout["clearances_mm"].size(), 6u);
  EXPECT_DOUBLE_EQ(layout["clearances_mm"][2].get<double>(), 0.15);
  ASSERT_EQ(layout["pegs"].size(), 18u);
  EXPECT_EQ(layout["pegs"][0]["color"], "blue");
  EXPECT_EQ(layout["pegs"][0]["label"], "05");
  EXPECT_EQ(layout["pegs"][17]["color"], "red");
  EXPECT_EQ(layout["pegs"][17]["label"], "30");
  // The blue nub at 0.15 mm: the 3.38 x 2.09 hole less 0.3 mm each way.
  EXPECT_NEAR(layout["pegs"][2]["nub_size_mm"][0].get<double>(), 3.08, 1e-9);
  EXPECT_NEAR(layout["pegs"][2]["nub_size_mm"][1].get<double>(), 1.79, 1e-9);

  auto mesh = zomefab::read_mesh(d / "c" / "coupon.stl");
  ASSERT_TRUE(mesh.ok()) << mesh.error().message;
  const zomefab::MeshReport rep = zomefab::analyze_mesh(*mesh);
  EXPECT_TRUE(rep.closed());
  EXPECT_TRUE(rep.manifold());
  EXPECT_TRUE(rep.consistently_oriented());
  EXPECT_TRUE(rep.outward());
  if (layout["stl"]["one_solid"].get<bool>()) EXPECT_EQ(rep.components, 1u);
  EXPECT_NEAR(rep.bbox.min().z(), 0, 1e-4);
  for (const auto& p : zomefab::printers()) {
    EXPECT_LT(rep.bbox.sizes().x(), p.build_mm.x()) << p.name;
    EXPECT_LT(rep.bbox.sizes().y(), p.build_mm.y()) << p.name;
  }
  // Every peg's tip is the highest point above its axis, and the tips of one colour are level.
  for (const auto& peg : layout["pegs"]) EXPECT_NEAR(peg["tip_z_mm"].get<double>(), layout["pegs"][0]["tip_z_mm"].get<double>(), 0.2);

  // Same options, same bytes; an existing folder needs --force.
  ASSERT_EQ(run("coupon --quiet -o " + (d / "again").string()).code, 0);
  EXPECT_TRUE(slurp(d / "c" / "coupon.stl") == slurp(d / "again" / "coupon.stl"));
  EXPECT_TRUE(slurp(d / "c" / "coupon.json") == slurp(d / "again" / "coupon.json"));
  const CliRun exists = run("coupon -o " + (d / "c").string());
  EXPECT_EQ(exists.code, 2) << exists.out;
  EXPECT_NE(exists.out.find("--force"), std::string::npos);
  const CliRun three = run("coupon --force --clearances 0.10,0.20,0.35 -o " + (d / "c").string());
  ASSERT_EQ(three.code, 0) << three.out;
  EXPECT_NE(three.out.find("9 pegs"), std::string::npos) << three.out;
  EXPECT_EQ(nlohmann::json::parse(slurp(d / "c" / "coupon.json"))["pegs"][8]["label"], "35");
  fs::remove_all(d);
}

TEST(Cli, CouponRefusesBadClearances) {
  const fs::path d = temp_dir("coupon-bad");
  for (const char* bad : {"0.05,abc", "0.9", "-0.1", "0.05,0.05", "0.125", "", "0.1,,0.2", "0,0.05,0.1,0.15,0.2,0.25,0.3,0.35,0.4"}) {
    const CliRun r = run(std::string("coupon --clearances '") + bad + "' -o " + (d / "c").string());
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("--clearances"), std::string::npos) << bad << ": " << r.out;
    EXPECT_FALSE(fs::exists(d / "c")) << bad;
  }
  const CliRun help = run("coupon --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("calibration"), std::string::npos) << help.out;
  EXPECT_EQ(run("coupon").code, 2) << "-o is required";
  fs::remove_all(d);
}

TEST(Cli, CouponSlicesInPrusaSlicer) {
  // scripts/setup.sh installs PrusaSlicer: without it this test fails rather than passing unsliced.
  ASSERT_EQ(std::system("command -v prusa-slicer >/dev/null 2>&1"), 0) << "prusa-slicer is not installed (run scripts/setup.sh)";
  const fs::path d = temp_dir("coupon-slice");
  ASSERT_EQ(run("coupon --quiet -o " + (d / "c").string()).code, 0);
  const fs::path gcode = d / "coupon.gcode";
  const std::string cmd = "prusa-slicer --export-gcode --layer-height 0.2 --output " + gcode.string() + " " +
                          (d / "c" / "coupon.stl").string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  EXPECT_EQ(out.find("rror"), std::string::npos) << out;
  const std::string g = slurp(gcode);
  EXPECT_NE(g.find("; estimated printing time"), std::string::npos);
  EXPECT_NE(g.find("; filament used [mm]"), std::string::npos);
  fs::remove_all(d);
}

TEST(Cli, BuildRefusesAPegClearanceThatLeavesNoNub) {
  // Within --peg-clearance's range, but 0.45 + the 0.4 mm chamfer leave no blue or yellow tip:
  // refused before any work (peg_mesh would throw), as a bad option.
  const fs::path d = temp_dir("peg-clearance");
  const CliRun r = run("build " + kSpot + " --height 250 --peg-clearance 0.45 -o " + (d / "out").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--peg-clearance"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out"));
  fs::remove_all(d);
}

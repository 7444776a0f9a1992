// The otvec command line, run as a user would run it.
#include "cli_run.h"
#include "image_helpers.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/wait.h>

#include <random>

using namespace otvec::test;
namespace fs = std::filesystem;

namespace {

std::string drawing(const TempDir& dir, const std::string& name = "drawing.png") {
  cv::Mat img(120, 160, CV_8UC1, cv::Scalar(255));
  cv::rectangle(img, {20, 20}, {130, 95}, cv::Scalar(0), 3);
  cv::line(img, {20, 20}, {130, 95}, cv::Scalar(0), 3);
  return write_image(dir, name, img);
}

std::string point_set(const TempDir& dir) {
  const std::string p = dir.path("square.xy");
  std::ofstream out(p);
  // A square outline, slightly noisy (CGAL's package stalls on exactly collinear points).
  for (int i = 0; i < 100; ++i) {
    const double t = i / 100.0, e = 0.01 * std::sin(37.0 * i);
    out << 10 * t << ' ' << e << '\n' << 10 + e << ' ' << 10 * t << '\n' << 10 - 10 * t << ' ' << 10 + e << '\n'
        << e << ' ' << 10 - 10 * t << '\n';
  }
  return p;
}

size_t count_lines(const std::string& file) {
  std::ifstream in(file);
  size_t n = 0;
  std::string line;
  while (std::getline(in, line)) n += !line.empty();
  return n;
}

size_t count_in_file(const std::string& file, const std::string& what) {
  std::ifstream in(file);
  const std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

} // namespace

// The command line reads PNG itself and other formats through OpenCV's codecs, which it loads
// only then: a drawing saved losslessly in four formats gives the same result from each.
TEST(Cli, ReadsEveryLosslessFormatAlike) {
  TempDir dir;
  std::string first;
  for (const char* name : {"drawing.png", "drawing.bmp", "drawing.tiff", "drawing.pgm"}) {
    const std::string in = drawing(dir, name), svg = dir.path(std::string(name) + ".svg");
    const Outcome r = run(in + " -q -o " + svg + " --stats " + dir.path("stats.json"));
    ASSERT_EQ(r.code, 0) << name << ": " << r.out;
    const nlohmann::json st = nlohmann::json::parse(std::ifstream(dir.path("stats.json")));
    const std::string got = st["edges"].dump() + " " + st["cost"].dump() + " " + st["total_mass"].dump();
    if (first.empty()) first = got;
    EXPECT_EQ(got, first) << name;
  }
}

// Every output format, from an image and from a point set; the stats match the outputs.
TEST(Cli, WritesEveryFormatAndStats) {
  TempDir dir;
  for (const std::string& in : {drawing(dir), point_set(dir)}) {
    std::string args = in;
    for (const char* ext : {"svg", "pdf", "ps", "eps", "png", "txt", "json", "dxf"}) args += " -o " + dir.path(std::string("out.") + ext);
    args += " --stats " + dir.path("stats.json") + (in.ends_with(".xy") ? " -n 4" : "");
    const Outcome r = run(args);
    ASSERT_EQ(r.code, 0) << r.out;
    for (const char* ext : {"svg", "pdf", "ps", "eps", "png", "txt", "json", "dxf"})
      EXPECT_GT(fs::file_size(dir.path(std::string("out.") + ext)), 0u) << ext;
    const nlohmann::json st = nlohmann::json::parse(std::ifstream(dir.path("stats.json")));
    for (const char* key : {"input", "points", "total_mass", "vertices", "edges", "isolated_vertices", "polylines", "cost",
                            "normal_cost", "tangential_cost", "seconds", "engine", "options"})
      EXPECT_TRUE(st.contains(key)) << key;
    for (const char* key : {"load", "triangulate", "simplify", "extract", "reconstruct", "tidy", "curves", "export", "total"})
      EXPECT_TRUE(st["seconds"].contains(key)) << key;
    // The five stages follow each other: they make the total.
    const nlohmann::json& sec = st["seconds"];
    EXPECT_NEAR(sec["load"].get<double>() + sec["reconstruct"].get<double>() + sec["tidy"].get<double>() +
                    sec["curves"].get<double>() + sec["export"].get<double>(), sec["total"].get<double>(), 1e-6);
    EXPECT_LE(sec["simplify"].get<double>(), sec["reconstruct"].get<double>());
    EXPECT_EQ(st["edges"].get<size_t>(), count_lines(dir.path("out.txt")));
    EXPECT_EQ(st["paths"].get<size_t>(), count_in_file(dir.path("out.svg"), "<path"));
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir.path("out.json")));
    EXPECT_EQ(j["edges"].size(), st["edges"].get<size_t>());
    EXPECT_EQ(j["vertices"].size(), st["vertices"].get<size_t>());
    if (in.ends_with(".xy")) {
      EXPECT_EQ(st["vertices"].get<size_t>(), 4u);
    }
  }
}

// The default: `otvec drawing.png` writes drawing.svg beside it, with no option at all.
TEST(Cli, DefaultsJustWork) {
  TempDir dir;
  const std::string in = drawing(dir);
  const Outcome r = run(in + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir.path("drawing.svg")));
  EXPECT_GE(count_in_file(dir.path("drawing.svg"), "<path"), 1u);
}

// --levels writes one file per level, with decreasing vertex counts.
TEST(Cli, LevelsWriteOneFilePerLevel) {
  TempDir dir;
  const Outcome r = run(point_set(dir) + " -n 4 --levels 40,12 -o " + dir.path("sq.json") + " --stats " + dir.path("s.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  size_t last = 1u << 30;
  for (const char* f : {"sq-40.json", "sq-12.json", "sq.json"}) {
    ASSERT_TRUE(fs::exists(dir.path(f))) << f;
    const size_t nv = nlohmann::json::parse(std::ifstream(dir.path(f)))["vertices"].size();
    EXPECT_LT(nv, last) << f;
    last = nv;
  }
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir.path("sq-40.json")))["vertices"].size(), 40u);
}

// Several inputs with -O and -j 2: one output per input.
TEST(Cli, SeveralInputsInParallel) {
  TempDir dir;
  fs::create_directory(dir.path("out"));
  const std::string a = drawing(dir, "a.png"), b = drawing(dir, "b.png"), c = point_set(dir);
  const Outcome r = run(a + " " + b + " " + c + " -O " + dir.path("out") + " -f svg -f json -j 2 -q --stats " + dir.path("s.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"a.svg", "a.json", "b.svg", "b.json", "square.svg", "square.json"})
    EXPECT_TRUE(fs::exists(dir.path(std::string("out/") + f))) << f;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir.path("s.json"))).size(), 3u);
}

// --engine cgal runs CGAL's package and reports the same statistics.
TEST(Cli, CgalEngineRuns) {
  TempDir dir;
  const Outcome r = run(point_set(dir) + " --engine cgal -n 4 -o " + dir.path("c.svg") + " --stats " + dir.path("s.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json st = nlohmann::json::parse(std::ifstream(dir.path("s.json")));
  EXPECT_EQ(st["engine"], "cgal");
  EXPECT_EQ(st["vertices"].get<size_t>(), 4u);
  EXPECT_GT(st["cost"].get<double>(), 0);
}

// Standard input and standard output.
TEST(Cli, StdinAndStdout) {
  TempDir dir;
  const Outcome r = run("- -n 4 -o - < " + point_set(dir));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("<svg"), std::string::npos);
  EXPECT_NE(r.out.find("</svg>"), std::string::npos);
}

// Each bad input or option: its exit code, a message naming the problem, no output file.
TEST(Cli, ErrorsHaveCodesAndLeaveNoFile) {
  TempDir dir;
  const std::string out = dir.path("out.svg");
  struct Case {
    std::string args;
    int code;
    std::string message;
  };
  { std::ofstream(dir.path("notimage.png")) << "hello"; }
  { std::ofstream(dir.path("bad.xy")) << "1 2\n3 x\n"; }
  { std::ofstream(dir.path("empty.xy")); }
  const std::string img = drawing(dir);
  fs::create_directory(dir.path("folder.svg"));
  cv::Mat faint(40, 40, CV_8UC1, cv::Scalar(255));
  cv::line(faint, {5, 5}, {35, 30}, cv::Scalar(200), 3);
  const std::string faint_png = write_image(dir, "faint.png", faint);
  const std::vector<Case> cases = {
      {dir.path("missing.png") + " -o " + out, 2, "missing.png': no such file"},
      {dir.path("notimage.png") + " -o " + out, 2, "not an image"},
      {dir.path("bad.xy") + " -o " + out, 2, "line 2"},
      {dir.path("empty.xy") + " -o " + out, 2, "no points"},
      {img + " --threshold 2 -o " + out, 1, "--threshold"},
      {faint_png + " --threshold 0.5 -o " + out, 2, "lower --threshold"},
      {img + " --no-such-option -o " + out, 1, "no-such-option"},
      {img + " -o " + dir.path("out.xyz"), 1, "unknown extension"},
      {img + " --mode sideways -o " + out, 1, "mode"},
      {img + " --crop 1,2,3 -o " + out, 1, "--crop"},
      {img + " --color red -o " + out, 1, "#rrggbb"},
      {img + " -o " + dir.path("nowhere/out.svg"), 3, "nowhere/out.svg"},
      {img + " -o " + dir.path("folder.svg"), 3, "folder"},
      {"", 1, "INPUT"},
  };
  for (const Case& c : cases) {
    const Outcome r = run(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.args;
    EXPECT_FALSE(fs::exists(dir.path("out.xyz")));
  }
  // --help lists options with defaults, --version prints it.
  const Outcome help = run("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--tolerance"), std::string::npos);
  EXPECT_NE(help.out.find("--stroke-width"), std::string::npos);
  EXPECT_NE(help.out.find("Examples:"), std::string::npos);
  EXPECT_NE(help.out.find("Exit codes:"), std::string::npos);
  for (const std::string& h : {help.out, run("compare --help").out}) {
    std::istringstream lines(h);
    for (std::string l; std::getline(lines, l);) EXPECT_LE(l.size(), 80u) << l;
  }
  // The man page names every option the help does.
  std::ifstream man_file(std::string(OTVEC_SOURCE_DIR) + "/docs/otvec.1");
  const std::string man((std::istreambuf_iterator<char>(man_file)), {});
  ASSERT_FALSE(man.empty());
  size_t named = 0;
  for (size_t at = help.out.find("--"); at != std::string::npos; at = help.out.find("--", at + 2)) {
    size_t end = at + 2;
    while (end < help.out.size() && (std::isalnum(static_cast<unsigned char>(help.out[end])) || help.out[end] == '-')) ++end;
    std::string name = help.out.substr(at + 2, end - at - 2);
    if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) continue;
    std::string troff = "\\-\\-";
    for (char c : name) troff += c == '-' ? std::string("\\-") : std::string(1, c);
    EXPECT_NE(man.find(troff), std::string::npos) << "--" << name << " is not in docs/otvec.1";
    ++named;
  }
  EXPECT_GT(named, 40u);
  // Every format goes to standard output as itself.
  EXPECT_EQ(run(img + " -q -f pdf -o - > " + dir.path("o.pdf")).code, 0);
  std::ifstream pdf(dir.path("o.pdf"), std::ios::binary);
  std::string magic(4, '\0');
  pdf.read(magic.data(), 4);
  EXPECT_EQ(magic, "%PDF");
  const Outcome version = run("--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_NE(version.out.find("otvec"), std::string::npos);
}

// Hostile and degenerate inputs, each with a defined outcome.
TEST(Cli, HostileInputs) {
  TempDir dir;
  // A negative target is a usage error; a 1x1 image is one isolated vertex; an empty stdin says so.
  EXPECT_EQ(run(point_set(dir) + " -n -5 -o " + dir.path("a.svg")).code, 1);
  write_image(dir, "one.png", cv::Mat(1, 1, CV_8UC1, cv::Scalar(0)));
  const Outcome one = run(dir.path("one.png") + " -o " + dir.path("one.json") + " --flatten 0 --no-invert");
  EXPECT_EQ(one.code, 0) << one.out;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir.path("one.json")))["isolated_vertices"].size(), 1u);
  // With the page estimated from the image itself, a 1x1 image is all page: no ink, said so.
  const Outcome page = run(dir.path("one.png") + " -o " + dir.path("one.svg"));
  EXPECT_EQ(page.code, 2);
  EXPECT_NE(page.out.find("no ink"), std::string::npos) << page.out;
  const Outcome empty = run("- -o " + dir.path("e.svg") + " < /dev/null");
  EXPECT_EQ(empty.code, 2);
  EXPECT_NE(empty.out.find("stdin': no points"), std::string::npos) << empty.out;
  EXPECT_FALSE(fs::exists(dir.path("e.svg")));
  // A PNG whose header claims 30000 x 30000 pixels: refused before decoding, with the limit.
  {
    std::vector<uint8_t> png;
    cv::imencode(".png", cv::Mat(8, 8, CV_8UC1, cv::Scalar(0)), png);
    const uint32_t big = 30000;
    for (int k = 0; k < 4; ++k) png[16 + k] = png[20 + k] = static_cast<uint8_t>(big >> (24 - 8 * k));
    std::ofstream(dir.path("bomb.png"), std::ios::binary).write(reinterpret_cast<const char*>(png.data()), png.size());
  }
  const Outcome bomb = run(dir.path("bomb.png") + " -o " + dir.path("b.svg"));
  EXPECT_EQ(bomb.code, 2);
  EXPECT_NE(bomb.out.find("30000 x 30000"), std::string::npos) << bomb.out;
  EXPECT_NE(bomb.out.find("--max-pixels"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path("b.svg")));
  // A large point file with --max-points: a streamed, seeded subset of that size.
  {
    std::ofstream big(dir.path("big.xy"));
    for (int i = 0; i < 200000; ++i) big << (i % 1000) * 0.01 << ' ' << (i / 1000) * 0.01 << '\n';
  }
  const Outcome capped = run(dir.path("big.xy") + " --max-points 500 -n 20 -o " + dir.path("c.svg") + " --stats " + dir.path("c.json"));
  ASSERT_EQ(capped.code, 0) << capped.out;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir.path("c.json")))["points"].get<size_t>(), 500u);
  // Writing to a device writes through it and leaves it a device.
  ASSERT_EQ(run(point_set(dir) + " -n 4 -f txt -o /dev/null").code, 0);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  // Too little memory for the input: a clear refusal instead of being killed.
  const Outcome mem = run(dir.path("big.xy") + " --max-memory 1 -n 20 -o " + dir.path("m.svg"));
  EXPECT_EQ(mem.code, 2);
  EXPECT_NE(mem.out.find("--max-memory"), std::string::npos) << mem.out;
  EXPECT_FALSE(fs::exists(dir.path("m.svg")));
}

// Ctrl-C during a long run leaves no output file, partial or temporary.
TEST(Cli, InterruptLeavesNoFile) {
  TempDir dir;
  {
    std::ofstream big(dir.path("long.xy"));
    std::mt19937_64 rng(4);
    std::normal_distribution<double> g(0, 0.3);
    for (int i = 0; i < 300000; ++i) big << std::cos(i * 1e-4) * 100 + g(rng) << ' ' << std::sin(i * 2e-4) * 100 + g(rng) << '\n';
  }
  fs::create_directory(dir.path("out"));
  const std::string cmd = std::string(OTVEC_BINARY) + " " + dir.path("long.xy") + " -n 10 -q -o " + dir.path("out/r.svg") +
                          " -o " + dir.path("out/r.png") + " & pid=$!; sleep 1.5; kill -INT $pid; wait $pid; echo $?";
  FILE* p = popen(cmd.c_str(), "r");
  char buf[64] = {0};
  const size_t n = fread(buf, 1, sizeof buf - 1, p);
  pclose(p);
  buf[n] = 0;
  EXPECT_EQ(std::atoi(buf), 130) << "the run was not interrupted (did it finish in 1.5 s?)";
  EXPECT_TRUE(fs::is_empty(dir.path("out")));
}

// `otvec compare`: a row per result, potrace run when installed and skipped with a note when not.
TEST(Cli, CompareRunsTheToolsAndWritesItsFigures) {
  TempDir dir;
  const std::string img = drawing(dir);
  const Outcome r = run("compare " + img + " --run otvec --run potrace --json " + dir.path("c.json") + " --overlay " +
                        dir.path("ov.png") + " --keep " + dir.path("runs"));
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(std::ifstream(dir.path("c.json")));
  const bool have_potrace = std::system("command -v potrace > /dev/null 2>&1") == 0;
  ASSERT_EQ(j["results"].size(), have_potrace ? 2u : 1u) << r.out;
  EXPECT_EQ(j["results"][0]["name"], "otvec");
  EXPECT_GT(j["results"][0]["f"].get<double>(), 0.95) << r.out;
  EXPECT_GT(j["results"][0]["seconds"].get<double>(), 0);
  EXPECT_GT(j["results"][0]["transport_cost"].get<double>(), 0);
  EXPECT_TRUE(fs::exists(dir.path("runs/drawing.otvec.svg")));
  if (have_potrace) {
    EXPECT_EQ(j["results"][1]["name"], "potrace");
    EXPECT_GT(j["results"][1]["f"].get<double>(), 0.95) << r.out;
    EXPECT_GT(j["results"][1]["controls"].get<size_t>(), 0u);  // potrace draws curves
  }
  const cv::Mat ov = cv::imread(dir.path("ov.png"));
  EXPECT_EQ(ov.cols, 160);
  EXPECT_EQ(ov.rows, 120);
  EXPECT_NE(r.out.find("F@2px"), std::string::npos) << r.out;

  // Without potrace on the PATH: a note, and the other rows.
  const std::string svg = dir.path("runs/drawing.otvec.svg");
  const Outcome skip = run("compare " + img + " " + svg + " --run potrace --time drawing.otvec=1.5 --json -");
  const Outcome no_path = run("compare " + img + " " + svg + " --run potrace", "PATH=/nonexistent");
  EXPECT_EQ(no_path.code, 0) << no_path.out;
  EXPECT_NE(no_path.out.find("potrace is not installed; skipped"), std::string::npos) << no_path.out;
  EXPECT_NE(no_path.out.find("drawing.otvec.svg"), std::string::npos) << no_path.out;
  ASSERT_EQ(skip.code, 0) << skip.out;
  EXPECT_NE(skip.out.find("\"seconds\": 1.5"), std::string::npos) << skip.out;

  // Bad input and usage.
  EXPECT_EQ(run("compare " + dir.path("missing.png") + " --run otvec").code, 2);
  std::ofstream(dir.path("bad.svg")) << "not svg";
  const Outcome bad = run("compare " + img + " " + dir.path("bad.svg") + " --run none");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("bad.svg"), std::string::npos) << bad.out;
  EXPECT_EQ(run("compare " + img + " --run inkscape").code, 1);
  EXPECT_EQ(run("compare " + img + " --run none").code, 1);
  EXPECT_EQ(run("compare " + img + " " + svg + " --run none --overlay " + dir.path("ov.jpg")).code, 1);
  EXPECT_FALSE(fs::exists(dir.path("ov.jpg")));
}

// The default tolerance follows the page: 1 px, and 0.6 px when specks hold much of the ink.
TEST(Cli, SpeckledPagesGetATighterTolerance) {
  TempDir dir;
  cv::Mat img(200, 200, CV_8UC1, cv::Scalar(255));
  cv::line(img, {20, 100}, {180, 100}, cv::Scalar(0), 4);
  const std::string clean = write_image(dir, "clean.png", img);
  for (int y = 6; y < 195; y += 14)
    for (int x = 6; x < 195; x += 14)
      if (std::abs(y - 100) > 8) cv::rectangle(img, {x, y}, {x + 1, y + 1}, cv::Scalar(0), cv::FILLED);
  const std::string speckled = write_image(dir, "speckled.png", img);
  for (const auto& [path, tol] : {std::pair{clean, 1.0}, std::pair{speckled, 0.6}}) {
    const Outcome r = run(path + " -o " + dir.path("o.svg") + " -q --stats " + dir.path("s.json"));
    ASSERT_EQ(r.code, 0) << r.out;
    const auto j = nlohmann::json::parse(std::ifstream(dir.path("s.json")));
    EXPECT_EQ(j["options"]["tolerance"].get<double>(), tol) << path << " speck fraction " << j["speck_fraction"];
  }
}

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// An SVG's drawing: all but its title and metadata (which name the input).
std::string drawing_of(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind("<title>", 0) != 0 && line.rfind("<metadata>", 0) != 0) out += line + "\n";
  return out;
}

// What an image is comes from its bytes, not its name: from a pipe, or named like a point set.
TEST(Cli, ImagesAreKnownByTheirBytes) {
  TempDir dir;
  const std::string img = drawing(dir);
  ASSERT_EQ(run(img + " -q -o " + dir.path("file.svg")).code, 0);
  const Outcome piped = run("- -q -o " + dir.path("pipe.svg") + " < " + img);
  ASSERT_EQ(piped.code, 0) << piped.out;
  EXPECT_EQ(drawing_of(dir.path("pipe.svg")), drawing_of(dir.path("file.svg")));
  EXPECT_NE(slurp(dir.path("pipe.svg")).find("<title>stdin</title>"), std::string::npos);
  fs::copy_file(img, dir.path("drawing.txt"));
  const Outcome named = run(dir.path("drawing.txt") + " -q -o " + dir.path("named.svg"));
  ASSERT_EQ(named.code, 0) << named.out;
  EXPECT_EQ(drawing_of(dir.path("named.svg")), drawing_of(dir.path("file.svg")));
  // A point set from a pipe still reads as one.
  const Outcome points = run("- -q -o " + dir.path("points.json") + " < " + point_set(dir));
  ASSERT_EQ(points.code, 0) << points.out;
  EXPECT_GT(nlohmann::json::parse(std::ifstream(dir.path("points.json")))["edges"].size(), 0u);
}

TEST(Cli, OutputFolderIsMadeAndStemsMustDiffer) {
  TempDir dir;
  const std::string img = drawing(dir);
  const Outcome made = run(img + " -q -O " + dir.path("a/b/c"));
  ASSERT_EQ(made.code, 0) << made.out;
  EXPECT_TRUE(fs::exists(dir.path("a/b/c/drawing.svg")));
  fs::create_directory(dir.path("other"));
  const std::string twin = drawing(dir, "other/drawing.png");
  const Outcome same_stem = run(img + " " + twin + " -q -O " + dir.path("out"));
  EXPECT_EQ(same_stem.code, 1);
  EXPECT_NE(same_stem.out.find("would both write"), std::string::npos) << same_stem.out;
  EXPECT_FALSE(fs::exists(dir.path("out")));  // refused before any work
  std::ofstream(dir.path("plain")) << "x";
  EXPECT_EQ(run(img + " -q -O " + dir.path("plain")).code, 3);
}

TEST(Cli, AMisspelledOptionGetsASuggestion) {
  TempDir dir;
  const Outcome r = run(drawing(dir) + " --tolerence 2");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("did you mean --tolerance?"), std::string::npos) << r.out;
  EXPECT_EQ(run(drawing(dir) + " --zzzzzzzzzz").out.find("did you mean"), std::string::npos);
}

// Each line in its ink's colour with --color keep, in the SVG and as DXF true colours.
TEST(Cli, ColorKeepDrawsEachLineInItsInk) {
  TempDir dir;
  cv::Mat img(160, 240, CV_8UC3, cv::Scalar(235, 240, 245));
  cv::line(img, {20, 40}, {220, 40}, cv::Scalar(30, 40, 220), 3);      // red (BGR)
  cv::circle(img, {120, 105}, 35, cv::Scalar(200, 60, 20), 3);         // blue
  const std::string path = write_image(dir, "two.png", img);
  ASSERT_EQ(run(path + " -q --color keep -o " + dir.path("k.svg") + " -o " + dir.path("k.dxf")).code, 0);
  const std::string svg = slurp(dir.path("k.svg"));
  std::set<std::string> colors;
  for (size_t at = svg.find("<path id="); at != std::string::npos; at = svg.find("<path id=", at + 1)) {
    const size_t c = svg.find("stroke=\"#", at);
    ASSERT_LT(c, svg.find("/>", at)) << "a path with no colour of its own";
    colors.insert(svg.substr(c + 8, 7));
  }
  auto near = [&](int r, int g, int b) {
    for (const std::string& c : colors)
      if (std::abs(std::stoi(c.substr(1, 2), nullptr, 16) - r) < 40 && std::abs(std::stoi(c.substr(3, 2), nullptr, 16) - g) < 40 &&
          std::abs(std::stoi(c.substr(5, 2), nullptr, 16) - b) < 40)
        return true;
    return false;
  };
  EXPECT_TRUE(near(220, 40, 30)) << svg;
  EXPECT_TRUE(near(20, 60, 200)) << svg;
  EXPECT_NE(slurp(dir.path("k.dxf")).find("\n420\n"), std::string::npos);
  ASSERT_EQ(run(path + " -q -o " + dir.path("b.svg")).code, 0);
  EXPECT_EQ(slurp(dir.path("b.svg")).find("<path id=\"p1\" stroke="), std::string::npos);  // without keep: the layer's black
}

// Ink left out of every line is said, on stderr and in --stats; a clean drawing says nothing.
TEST(Cli, LeftOutInkIsSaid) {
  TempDir dir;
  const Outcome clean = run(drawing(dir) + " -o " + dir.path("c.svg") + " --stats " + dir.path("c.json"));
  ASSERT_EQ(clean.code, 0) << clean.out;
  EXPECT_LT(nlohmann::json::parse(std::ifstream(dir.path("c.json")))["ink_left_out"].get<double>(), 0.01);
  EXPECT_EQ(clean.out.find("warning"), std::string::npos) << clean.out;
  cv::RNG rng(5);
  // Salt and pepper: most of the ink is specks, left out, and said.
  cv::Mat salt(200, 300, CV_8UC1, cv::Scalar(255));
  cv::line(salt, {20, 100}, {280, 100}, cv::Scalar(0), 3);
  for (int k = 0; k < 1500; ++k) cv::circle(salt, {static_cast<int>(rng.uniform(0, 300)), static_cast<int>(rng.uniform(0, 200))}, 1, cv::Scalar(0), -1);
  const Outcome specks = run(write_image(dir, "salt.png", salt) + " -o " + dir.path("s.svg") + " --stats " + dir.path("s.json"));
  ASSERT_EQ(specks.code, 0) << specks.out;
  const double left = nlohmann::json::parse(std::ifstream(dir.path("s.json")))["ink_left_out"].get<double>();
  EXPECT_GT(left, 0.25);
  EXPECT_NE(specks.out.find("of the ink is in no line"), std::string::npos) << specks.out;
}

} // namespace

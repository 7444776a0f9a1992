// Hostile inputs and faults, each found by a review or a fuzzer: the input, the exit code, the
// message, and no file left behind. A new finding adds a row (or a test beside the table).
#include "cli_run.h"
#include "image_helpers.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <iterator>

using namespace otvec::test;
namespace fs = std::filesystem;

namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

std::string drawing(const TempDir& dir, const std::string& name = "drawing.png") {
  cv::Mat img(120, 160, CV_8UC1, cv::Scalar(255));
  cv::rectangle(img, {20, 20}, {130, 95}, cv::Scalar(0), 3);
  return write_image(dir, name, img);
}

// A PNG whose header says w x h (the pixels are 8 x 8; the header is read first).
std::vector<uint8_t> png_claiming(uint32_t w, uint32_t h) {
  std::vector<uint8_t> png;
  cv::imencode(".png", cv::Mat(8, 8, CV_8UC1, cv::Scalar(0)), png);
  for (int k = 0; k < 4; ++k) {
    png[16 + k] = static_cast<uint8_t>(w >> (24 - 8 * k));
    png[20 + k] = static_cast<uint8_t>(h >> (24 - 8 * k));
  }
  return png;
}

// A little-endian classic TIFF whose one IFD holds the given 12-byte entries.
std::vector<uint8_t> tiff_with(const std::vector<std::array<uint8_t, 12>>& entries) {
  std::vector<uint8_t> b = {'I', 'I', 42, 0, 8, 0, 0, 0, static_cast<uint8_t>(entries.size()), 0};
  for (const auto& e : entries) b.insert(b.end(), e.begin(), e.end());
  return b;
}
std::array<uint8_t, 12> tiff_entry(uint16_t tag, uint16_t type, uint32_t value) {
  return {static_cast<uint8_t>(tag), static_cast<uint8_t>(tag >> 8), static_cast<uint8_t>(type), static_cast<uint8_t>(type >> 8),
          1, 0, 0, 0, static_cast<uint8_t>(value), static_cast<uint8_t>(value >> 8), static_cast<uint8_t>(value >> 16),
          static_cast<uint8_t>(value >> 24)};
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;  // shadow memory: resident sizes say nothing of otvec's own
#else
constexpr bool kSanitized = false;
#endif

} // namespace

// The table: each input refused with its code and message, and no output file written.
TEST(Hostile, EachInputHasItsCodeAndMessageAndLeavesNoFile) {
  TempDir dir;
  const std::string img = drawing(dir);
  const std::string out = dir.path("out.svg");
  write_bytes(dir.path("bomb20k.png"), png_claiming(20000, 20000));
  write_bytes(dir.path("bomb4k.png"), png_claiming(4000, 4000));
  // Signed size tags (SLONG 30000) and a LONG8 entry (BigTIFF's type) as a classic TIFF's last
  // entry, whose 8 bytes would run past the file.
  write_bytes(dir.path("signed.tiff"), tiff_with({tiff_entry(256, 9, 30000), tiff_entry(257, 9, 30000)}));
  write_bytes(dir.path("long8.tiff"), tiff_with({tiff_entry(256, 3, 10), tiff_entry(257, 16, 10)}));
  { std::ofstream(dir.path("huge_mass.xy")) << "1 2 1e308\n3 4 1e308\n5 1 1e308\n"; }
  { std::ofstream(dir.path("tiny_mass.xy")) << "1 2 1e-320\n3 4 1e-320\n5 1 1\n"; }
  { std::ofstream(dir.path("tiny_span.xy")) << "1e-320 2e-320\n3e-320 4e-320\n5e-320 1e-320\n"; }
  {
    std::ofstream f(dir.path("long_token.xy"));
    f << "1 2\n\x01\x1b[2J" << std::string(1 << 20, '7') << " 5\n";
  }
  struct Case {
    std::string args;
    int code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {img + " --crop 2147483647,0,10,10", 2, "is not inside the 160 x 120 image"},
      {img + " --crop 0,2147483647,10,10", 2, "is not inside"},
      {dir.path("bomb20k.png"), 2, "20000 x 20000 pixels, over the limit"},
      {dir.path("bomb4k.png") + " --max-memory 50", 2, "over the memory limit of 50 MB"},
      {"/dev/zero", 2, "not an image"},
      {dir.path("signed.tiff"), 2, "30000 x 30000 pixels"},
      {dir.path("long8.tiff"), 2, "no valid size"},
      {dir.path("huge_mass.xy"), 2, "masses add up to over 1e100"},
      {dir.path("tiny_mass.xy"), 2, "mass is below 1e-100"},
      {dir.path("tiny_span.xy"), 2, "span less than 1e-100"},
      {dir.path("long_token.xy"), 2, "line 2: x '\\x01\\x1b[2J77777777777777777777777777777777777... (1048581 bytes)' is not a number"},
      {img + " --scale 2", 1, "--scale must be in (0, 1]"},
      {img + " --scale 0", 1, "--scale"},
      {img + " --blur -1", 1, "--blur must be"},
      {img + " --flatten nan", 1, "--flatten must be"},
      {img + " --threads 100000", 1, "--threads must be at most"},
      {img + " --tolerance nan", 1, "--tolerance must be"},
      {img + " --tolerance -1", 1, "--tolerance must be"},
      {img + " --merge-cell -1", 1, "--merge-cell must be"},
      {img + " --relevance -2", 1, "--relevance must be"},
      {img + " --component-relevance nan", 1, "--component-relevance must be"},
      {img + " --stroke-width nan", 1, "--stroke-width 'nan'"},
      {img + " --invert --no-invert", 1, "excludes"},
      {img + " --dpi 0", 1, "--dpi must be"},
      {img + " --color red", 1, "--color 'red': expected #rrggbb"},
      {img + " --background '#12345'", 1, "--background"},
      {img + " -f pdf -o /dev/full", 3, "cannot write '/dev/full': No space left on device"},
      {img + " --stats /dev/full -o " + dir.path("stats-out.svg"), 3, "cannot write '/dev/full'"},
  };
  for (const Case& c : cases) {
    const Outcome r = run(c.args + (c.args.find(" -o ") == std::string::npos ? " -o " + out : ""));
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_LT(r.out.size(), 2000u) << c.args;
    EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << c.args << ": a raw control byte reached the terminal";
    EXPECT_FALSE(fs::exists(out)) << c.args;
    for (const auto& e : fs::directory_iterator(dir.dir()))
      EXPECT_EQ(e.path().filename().string().find(".otvec-"), std::string::npos) << c.args << ": " << e.path();
  }
}

// A decompression bomb and /dev/zero are refused at once, in little memory.
TEST(Hostile, BombsAreRefusedBeforeTheyCostMemory) {
  TempDir dir;
  write_bytes(dir.path("bomb.png"), png_claiming(20000, 20000));
  for (const std::string& input : {dir.path("bomb.png"), std::string("/dev/zero")}) {
    const Outcome r = run(input + " -o " + dir.path("x.svg"));
    EXPECT_EQ(r.code, 2) << r.out;
  }
  if (!kSanitized) {
    EXPECT_LT(peak_child_megabytes(), 100);
  }
}

// The result is never written over the input.
TEST(Hostile, TheInputIsNeverOverwritten) {
  TempDir dir;
  const std::string img = drawing(dir, "page.png");
  const std::string before = read_all(img);
  const Outcome r = run(img + " -f png");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("is the input"), std::string::npos) << r.out;
  EXPECT_EQ(read_all(img), before);
  { std::ofstream(dir.path("pts.txt")) << "0 0\n10 0\n10 10\n0 10\n"; }
  const std::string pts = read_all(dir.path("pts.txt"));
  EXPECT_EQ(run(dir.path("pts.txt") + " -f txt").code, 1);
  EXPECT_EQ(read_all(dir.path("pts.txt")), pts);
}

// Standard output: every format goes there, and a failing one is an error.
TEST(Hostile, StandardOutputIsCheckedAndTakesEveryFormat) {
  TempDir dir;
  const std::string img = drawing(dir);
  const Outcome pdf = run(img + " -f pdf -o - -q 2>/dev/null | head -c 5");
  EXPECT_EQ(pdf.out, "%PDF-");
  // (stderr to the test, stdout to the full device)
  const std::string cmd = std::string(OTVEC_BINARY) + " " + img + " -q -o - 2>" + dir.path("err.txt") + " >/dev/full";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 3);
  EXPECT_NE(read_all(dir.path("err.txt")).find("cannot write to standard output"), std::string::npos);
}

// A JPEG cut short is read, with one warning naming it, and none of the decoder's own lines.
TEST(Hostile, ATruncatedJpegIsReadWithAWarning) {
  TempDir dir;
  cv::Mat img(200, 200, CV_8UC1, cv::Scalar(255));
  cv::line(img, {10, 10}, {190, 190}, cv::Scalar(0), 5);
  std::vector<uint8_t> jpg;
  cv::imencode(".jpg", img, jpg);
  jpg.resize(jpg.size() * 2 / 3);
  write_bytes(dir.path("cut.jpg"), jpg);
  const Outcome r = run(dir.path("cut.jpg") + " -q -o " + dir.path("cut.svg"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("otvec: warning: " + dir.path("cut.jpg") + ": the JPEG is corrupt or cut short"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("Corrupt JPEG"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("Premature end"), std::string::npos) << r.out;
}

// Links planted where a writer might put its temporary file are never followed: the file they
// point to keeps its content, for the main output, --stats and compare's --json and --overlay.
TEST(Hostile, PlantedLinksAreNotFollowed) {
  TempDir dir;
  const std::string img = drawing(dir);
  const std::string victim = dir.path("victim.txt");
  { std::ofstream(victim) << "precious"; }
  fs::create_directory(dir.path("out"));
  // compare's old fixed names, and a thousand of the main writer's old names.
  for (const std::string name : {"c.json.otvec-tmp.json", "c.png.otvec-tmp.png"})
    fs::create_symlink(victim, dir.path("out/" + name));
  for (int k = 0; k < 1000; ++k)
    fs::create_symlink(victim, dir.path("out/.r.svg.otvec-" + std::to_string(k) + ".tmp"));
  const Outcome v = run(img + " -q -o " + dir.path("out/r.svg") + " --stats " + dir.path("out/s.json"));
  ASSERT_EQ(v.code, 0) << v.out;
  const Outcome c = run("compare " + img + " " + dir.path("out/r.svg") + " --run none --json " + dir.path("out/c.json") +
                        " --overlay " + dir.path("out/c.png"));
  ASSERT_EQ(c.code, 0) << c.out;
  EXPECT_EQ(read_all(victim), "precious");
  for (const std::string name : {"r.svg", "s.json", "c.json", "c.png"}) {
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir.path("out/" + name)))) << name;
    EXPECT_GT(fs::file_size(dir.path("out/" + name)), 0u) << name;
  }
}

// Overwriting a file keeps its mode and its hard links; a new file gets 0666 less the umask.
TEST(Hostile, OverwritingKeepsModeAndHardLinks) {
  TempDir dir;
  const std::string img = drawing(dir);
  const std::string out = dir.path("r.svg"), link = dir.path("link.svg");
  { std::ofstream(out) << "old"; }
  ASSERT_EQ(chmod(out.c_str(), 0640), 0);
  ASSERT_EQ(::link(out.c_str(), link.c_str()), 0);
  ASSERT_EQ(run(img + " -q -o " + out).code, 0);
  struct stat st {};
  ASSERT_EQ(stat(out.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  EXPECT_EQ(st.st_nlink, 2u);
  EXPECT_EQ(read_all(link), read_all(out));
  EXPECT_NE(read_all(out).find("<svg"), std::string::npos);
  ASSERT_EQ(run(img + " -q -o " + dir.path("new.svg"), "umask 022;").code, 0);
  ASSERT_EQ(stat(dir.path("new.svg").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

// compare renders an untrusted SVG without reading any file it references.
TEST(Hostile, CompareReadsNoFileTheSvgNames) {
  TempDir dir;
  const std::string img = drawing(dir);
  // A black picture the size of the page, and a text file: drawn, they would cover it in ink.
  write_image(dir, "black.png", cv::Mat(120, 160, CV_8UC1, cv::Scalar(0)));
  { std::ofstream(dir.path("secret.txt")) << std::string(2000, '#'); }
  {
    std::ofstream(dir.path("leak.svg"))
        << "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
           "xmlns:xi=\"http://www.w3.org/2001/XInclude\" width=\"160\" height=\"120\">"
           "<image href=\"black.png\" x=\"0\" y=\"0\" width=\"160\" height=\"120\"/>"
           "<image xlink:href=\"" << dir.path("black.png") << "\" x=\"0\" y=\"0\" width=\"160\" height=\"120\"/>"
           "<text x=\"0\" y=\"60\" font-size=\"80\"><xi:include href=\"secret.txt\" parse=\"text\"/></text></svg>";
  }
  const Outcome r = run("compare " + img + " " + dir.path("leak.svg") + " --run none --json -");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"result_pixels\": 0"), std::string::npos) << r.out;
}

// compare: a coordinate out of range is an error naming the file; its scratch folder goes on
// every way out, a parse error included.
TEST(Hostile, CompareRefusesHugeNumbersAndLeavesNoScratch) {
  TempDir dir;
  const std::string img = drawing(dir);
  { std::ofstream(dir.path("inf.svg")) << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"160\" height=\"120\"><path d=\"M 1 1 L 1e400 5\" stroke=\"black\"/></svg>"; }
  const Outcome inf = run("compare " + img + " " + dir.path("inf.svg") + " --run none");
  EXPECT_EQ(inf.code, 2) << inf.out;
  EXPECT_NE(inf.out.find("inf.svg': a coordinate is out of range"), std::string::npos) << inf.out;
  fs::create_directory(dir.path("tmp"));
  { std::ofstream(dir.path("bad.svg")) << "<svg"; }
  const Outcome bad = run("compare " + img + " " + dir.path("bad.svg") + " --run otvec", "TMPDIR=" + dir.path("tmp"));
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_TRUE(fs::is_empty(dir.path("tmp")));
}

// compare's transport cost of a drawing is O(n log n) in the points of one segment: a two-node
// line in the corner of a wide page (every ink point goes to it) is scored in well under the
// 40 s it once took (ctest's TIMEOUT for this test is the bound).
TEST(Hostile, CompareOfOneSegmentAgainstAPageIsFast) {
  TempDir dir;
  cv::Mat page(489, 1500, CV_8UC1, cv::Scalar(255));
  for (int y = 10; y < 480; y += 12) cv::line(page, {5, y}, {1495, y}, cv::Scalar(0), 3);
  const std::string img = write_image(dir, "page.png", page);
  { std::ofstream(dir.path("corner.svg")) << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"1500\" height=\"489\"><path d=\"M 1 1 L 3 3\" stroke=\"black\"/></svg>"; }
  const Outcome r = run("compare " + img + " " + dir.path("corner.svg") + " --run none");
  EXPECT_EQ(r.code, 0) << r.out;
}

// Under an address-space limit the run refuses with a message or completes: never bad_alloc.
TEST(Hostile, LittleMemoryIsAMessageNotACrash) {
  if (kSanitized) GTEST_SKIP() << "the sanitizers reserve terabytes of address space";
  TempDir dir;
  {
    std::ofstream big(dir.path("big.xy"));
    for (int i = 0; i < 400000; ++i) big << (i % 1000) * 0.01 << ' ' << (i / 1000) * 0.01 << '\n';
  }
  const Outcome r = run(dir.path("big.xy") + " -n 20 -q -o " + dir.path("m.svg"), "ulimit -v 250000;");
  EXPECT_TRUE(r.code == 0 || r.code == 2) << r.out;
  EXPECT_EQ(r.out.find("bad_alloc"), std::string::npos) << r.out;
  if (r.code == 2) {
    EXPECT_NE(r.out.find("memory"), std::string::npos) << r.out;
  }
}
